//! PNG of an envelope order spectrum with the theoretical fault orders
//! marked. Self-contained (fonts embedded) so it renders on machines with
//! no fonts installed; meant to move into `report` later.

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

use crate::bearing::CharacteristicOrders;

use super::OrderAnalysis;

/// Figure size, pixels.
const WIDTH_PX: u32 = 1200;
const HEIGHT_PX: u32 = 600;

/// The font family name the figure asks for; registered from the
/// embedded DejaVu Sans.
const FONT: &str = "sans-serif";

/// Why a figure could not be written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Creating the directory, drawing or moving the file into place.
    #[error("{path}: cannot write figure: {reason}")]
    Write { path: PathBuf, reason: String },
}

static FONTS: Once = Once::new();

fn register_fonts() {
    FONTS.call_once(|| {
        // The embedded fonts are valid OpenType: registration cannot fail
        // for them; a failure would only leave text undrawn.
        let _ = register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
        let _ = register_font(FONT, FontStyle::Bold, dejavu::sans::bold());
    });
}

/// Draws `analysis.spectrum` with k × (BPFO, BPFI, BSF), k = 1..3, marked,
/// and `verdict` (the verdict's name) in the title, into `path` (written to
/// a temporary file, then renamed).
pub fn order_spectrum_png(
    path: &Path,
    analysis: &OrderAnalysis,
    verdict: &str,
    orders: &CharacteristicOrders,
) -> Result<(), PlotError> {
    register_fonts();
    let err = |reason: String| PlotError::Write {
        path: path.to_path_buf(),
        reason,
    };
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| err(e.to_string()))?;
    let name = path
        .file_name()
        .map_or("figure.png".into(), |n| n.to_string_lossy().into_owned());
    let temp = dir.join(format!(".{name}.tmp-{}.png", std::process::id()));
    let result = draw(&temp, analysis, verdict, orders).map_err(err);
    if result.is_ok() {
        std::fs::rename(&temp, path).map_err(|e| err(e.to_string()))?;
    } else {
        let _ = std::fs::remove_file(&temp);
    }
    result
}

fn draw(
    file: &Path,
    a: &OrderAnalysis,
    verdict: &str,
    orders: &CharacteristicOrders,
) -> Result<(), String> {
    let s = &a.spectrum;
    let max_order = a.max_order;
    let y_max = s
        .order
        .iter()
        .zip(&s.amplitude)
        .filter(|(o, _)| **o >= 0.5 && **o <= max_order)
        .map(|(_, &v)| v)
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE)
        * 1.15;
    let root = BitMapBackend::new(file, (WIDTH_PX, HEIGHT_PX)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let method = s.method.name();
    let title = format!(
        "Envelope order spectrum ({method}), band {:.0}–{:.0} Hz — verdict: {}",
        a.band_hz.0, a.band_hz.1, verdict
    );
    let mut chart = ChartBuilder::on(&root)
        .caption(title, (FONT, 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..max_order, 0.0..y_max)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("order (multiples of shaft speed)")
        .y_desc("amplitude (z-scored squared envelope)")
        .label_style((FONT, 14))
        .draw()
        .map_err(|e| e.to_string())?;
    let marks = [
        ("BPFO", orders.bpfo, RGBColor(200, 30, 30)),
        ("BPFI", orders.bpfi, RGBColor(30, 120, 30)),
        ("BSF", orders.bsf, RGBColor(30, 60, 200)),
    ];
    for (label, o, colour) in marks {
        for k in 1..=3 {
            let x = k as f64 * o;
            if x > max_order {
                continue;
            }
            let style = colour.mix(0.5).stroke_width(1);
            let series = chart
                .draw_series(LineSeries::new([(x, 0.0), (x, y_max)], style))
                .map_err(|e| e.to_string())?;
            if k == 1 {
                series
                    .label(format!("{label} × 1, 2, 3"))
                    .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], colour));
            }
        }
    }
    chart
        .draw_series(LineSeries::new(
            s.order
                .iter()
                .zip(&s.amplitude)
                .filter(|(o, _)| **o <= max_order)
                .map(|(&o, &v)| (o, v)),
            BLACK.stroke_width(1),
        ))
        .map_err(|e| e.to_string())?;
    chart
        .configure_series_labels()
        .label_font((FONT, 14))
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())?;
    Ok(())
}
