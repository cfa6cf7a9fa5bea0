//! Plot of an estimated speed curve: speed (with the fit and a reference
//! curve when given) over confidence, as a PNG.

use std::path::Path;
use std::sync::Once;

use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

use super::{SpeedTrack, TrackerError};

/// Picture size, pixels.
const WIDTH_PX: u32 = 1200;
const HEIGHT_PX: u32 = 800;
/// Font family name under which DejaVu Sans is registered.
const FONT: &str = "sans-serif";

static FONT_ONCE: Once = Once::new();

fn register_dejavu() {
    FONT_ONCE.call_once(|| {
        // The bundled font is valid TrueType; a failure would leave plotters
        // without text, which `draw` then reports as an error.
        let _ = register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
    });
}

/// Draws `track` (and `reference`: (time_s, speed_rpm) points, e.g. the
/// truth or a tacho, labelled `reference_label`) into the PNG `path`. The
/// file is drawn beside its destination and renamed into place.
pub fn plot_track(
    track: &SpeedTrack,
    reference: Option<(&[(f64, f64)], &str)>,
    path: &Path,
) -> Result<(), TrackerError> {
    register_dejavu();
    let err = |message: String| TrackerError::Plot {
        path: path.to_path_buf(),
        message,
    };
    let file_name = path
        .file_name()
        .ok_or_else(|| err("not a file name".into()))?
        .to_string_lossy()
        .into_owned();
    let tmp = path.with_file_name(format!(".{file_name}.tmp.png"));
    draw(track, reference, &tmp).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        err(e)
    })?;
    std::fs::rename(&tmp, path).map_err(|e| err(e.to_string()))
}

fn draw(
    track: &SpeedTrack,
    reference: Option<(&[(f64, f64)], &str)>,
    path: &Path,
) -> Result<(), String> {
    let e = |x: &dyn std::fmt::Display| x.to_string();
    let root = BitMapBackend::new(path, (WIDTH_PX, HEIGHT_PX)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let (top, bottom) = root.split_vertically(HEIGHT_PX * 7 / 10);
    let t_end = track.time_s.last().copied().unwrap_or(1.0).max(1e-3);
    // f64::max skips the NaN of rows without an estimate.
    let mut top_rpm = track.speed_rpm.iter().copied().fold(0.0, f64::max);
    if let Some((pts, _)) = reference {
        top_rpm = pts.iter().map(|p| p.1).fold(top_rpm, f64::max);
    }
    let top_rpm = (1.1 * top_rpm).max(1.0);
    let mut chart = ChartBuilder::on(&top)
        .caption("Estimated shaft speed", (FONT, 24))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..t_end, 0.0..top_rpm)
        .map_err(|x| e(&x))?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc("speed (rpm)")
        .label_style((FONT, 16))
        .draw()
        .map_err(|x| e(&x))?;
    if let Some((pts, label)) = reference {
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), BLACK.stroke_width(2)))
            .map_err(|x| e(&x))?
            .label(label.to_string())
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLACK));
    }
    // One line per stretch of rows with an estimate: a gap (NaN rows) and
    // a speed jump are not joined up.
    let mut stretches: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    let mut next_jump = track.jumps.iter().map(|j| j.time_s).peekable();
    for (&t, &v) in track.time_s.iter().zip(&track.speed_rpm) {
        let crossed = next_jump.next_if(|&tj| tj <= t).is_some();
        let last = stretches.last_mut().expect("one stretch at least");
        if (crossed || !v.is_finite()) && !last.is_empty() {
            stretches.push(Vec::new());
        }
        if v.is_finite() {
            stretches.last_mut().expect("pushed").push((t, v));
        }
    }
    for (k, s) in stretches.into_iter().filter(|s| !s.is_empty()).enumerate() {
        let series = chart
            .draw_series(LineSeries::new(s, BLUE.stroke_width(1)))
            .map_err(|x| e(&x))?;
        if k == 0 {
            series
                .label("estimate")
                .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLUE));
        }
    }
    for (k, j) in track.jumps.iter().enumerate() {
        let series = chart
            .draw_series(LineSeries::new(
                [(j.time_s, 0.0), (j.time_s, top_rpm)],
                MAGENTA.stroke_width(1),
            ))
            .map_err(|x| e(&x))?;
        if k == 0 {
            series
                .label("speed jump")
                .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], MAGENTA));
        }
    }
    if let Some(fit) = &track.fit {
        let curve = track.time_s.iter().map(|&t| (t, fit.eval(t)));
        chart
            .draw_series(LineSeries::new(curve, RED.stroke_width(1)))
            .map_err(|x| e(&x))?
            .label(fit.formula())
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], RED));
    }
    chart
        .configure_series_labels()
        .label_font((FONT, 14))
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|x| e(&x))?;

    let mut conf = ChartBuilder::on(&bottom)
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..t_end, 0.0..1.05)
        .map_err(|x| e(&x))?;
    conf.configure_mesh()
        .x_desc("time (s)")
        .y_desc("confidence")
        .label_style((FONT, 16))
        .draw()
        .map_err(|x| e(&x))?;
    let c = track
        .time_s
        .iter()
        .copied()
        .zip(track.confidence.iter().copied());
    conf.draw_series(LineSeries::new(c, GREEN.stroke_width(1)))
        .map_err(|x| e(&x))?;
    root.present().map_err(|x| e(&x))?;
    Ok(())
}
