//! `axlebox orders`: characteristic orders of a bearing.

use std::process::ExitCode;

use axlebox::bearing::resolve_bearing;

use crate::cli::OrdersArgs;

pub fn run(args: &OrdersArgs) -> Result<ExitCode, axlebox::Error> {
    let bearing = resolve_bearing(&args.bearing)?;
    let o = bearing.geometry.orders();
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&o).expect("orders serialise")
        );
    } else {
        let g = &bearing.geometry;
        println!(
            "{}: {} rollers, d = {:.3} mm, D = {:.3} mm, alpha = {:.2} deg",
            bearing.name,
            g.rollers,
            g.roller_diameter_m * 1e3,
            g.pitch_diameter_m * 1e3,
            g.contact_angle_rad.to_degrees()
        );
        println!("orders per shaft revolution (stationary outer ring):");
        println!("  FTF  (cage)                 {:>9.4}", o.ftf);
        println!("  BPFO (outer race, Eq. 22)   {:>9.4}", o.bpfo);
        println!("  BPFI (inner race, Eq. 23)   {:>9.4}", o.bpfi);
        println!(
            "  BSF  (roller spin, Eq. 24)  {:>9.4}   (2 x BSF = {:.4})",
            o.bsf,
            2.0 * o.bsf
        );
    }
    Ok(ExitCode::SUCCESS)
}
