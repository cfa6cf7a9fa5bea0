//! Bad input gives a typed error naming the chart, the field and the rule;
//! the embedded font really draws the title.

use axlebox::report::{
    self, Channel, ColourScale, Frame, Grid, HeatmapChart, LinesChart, Series, SpectrumChart,
    Stroke, SweepChart, WaveformChart,
};

fn message<T: std::fmt::Debug>(r: Result<T, report::ReportError>) -> String {
    r.unwrap_err().to_string()
}

fn lines_chart(title: &str) -> Vec<u8> {
    let x = [0.0, 1.0, 2.0, 3.0];
    let y = [1.0, 3.0, 2.0, 4.0];
    let params = LinesChart {
        frame: Frame::new(title, "time, s", "speed, rpm").with_size(500, 300),
        ..LinesChart::default()
    };
    report::lines(
        &params,
        &[Series {
            name: "",
            x: &x,
            y: &y,
            stroke: Stroke::Solid,
        }],
    )
    .unwrap()
}

/// Non-white pixels in rows `0..rows` of a PNG.
fn ink_in_top_rows(png: &[u8], rows: u32) -> usize {
    let img = image::load_from_memory(png).unwrap().to_rgb8();
    img.enumerate_pixels()
        .filter(|(_, y, p)| *y < rows && p.0 != [255, 255, 255])
        .count()
}

#[test]
fn title_text_is_drawn_by_the_embedded_font() {
    // Without a title the top margin (12 px) is blank; with one, glyphs
    // from the embedded DejaVu Sans ink it. plotters is built without its
    // `ttf` feature, so no system font can be involved.
    const TITLE_BAND_PX: u32 = 10;
    assert_eq!(ink_in_top_rows(&lines_chart(""), TITLE_BAND_PX), 0);
    let titled = ink_in_top_rows(&lines_chart("Shaft speed, rpm"), TITLE_BAND_PX);
    assert!(titled > 100, "title band has only {titled} inked pixels");
    assert_ne!(lines_chart("Speed A"), lines_chart("Speed B"));
}

#[test]
fn waveform_names_the_bad_sample() {
    let good = [0.0; 10];
    let mut bad = [0.0; 10];
    bad[5] = f64::NAN;
    let params = WaveformChart {
        frame: Frame::new("w", "time, s", "a, m/s²"),
        start_s: 0.0,
        fs_hz: 100.0,
    };
    let channels = [
        Channel {
            name: "a",
            samples: &good,
        },
        Channel {
            name: "b",
            samples: &bad,
        },
    ];
    let m = message(report::waveform(&params, &channels));
    assert_eq!(
        m,
        "waveform: channels[1].samples[5]: must be finite, got NaN"
    );
    let m = message(report::waveform(
        &WaveformChart {
            fs_hz: 0.0,
            ..params.clone()
        },
        &channels[..1],
    ));
    assert!(m.contains("fs_hz"), "{m}");
    let short = [
        Channel {
            name: "a",
            samples: &good[..4],
        },
        channels[0],
    ];
    assert!(message(report::waveform(&params, &short)).contains("channels[1].samples"));
}

#[test]
fn sizes_outside_the_limits_are_refused() {
    let x = [0.0, 1.0];
    let params = LinesChart {
        frame: Frame::new("t", "x", "y").with_size(100, 50),
        ..LinesChart::default()
    };
    let series = [Series {
        name: "",
        x: &x,
        y: &x,
        stroke: Stroke::Solid,
    }];
    let m = message(report::lines(&params, &series));
    assert!(m.starts_with("lines: size: 100 × 50 px is outside"), "{m}");
    let huge = LinesChart {
        frame: params.frame.clone().with_size(100_000, 400),
        ..params
    };
    assert!(message(report::lines(&huge, &series)).contains("size"));
}

#[test]
fn mismatched_and_unordered_data_are_refused() {
    let params = LinesChart::default();
    let m = message(report::lines(
        &params,
        &[Series {
            name: "est",
            x: &[0.0, 1.0],
            y: &[1.0],
            stroke: Stroke::Solid,
        }],
    ));
    assert_eq!(m, "lines: series[0] (est): x has 2 values, y has 1");

    let m = message(report::order_spectrum(
        &SpectrumChart::default(),
        &[1.0, 0.5, 2.0],
        &[0.0; 3],
        &[],
    ));
    assert_eq!(
        m,
        "order spectrum: orders[1]: orders must be strictly increasing"
    );

    let heat = HeatmapChart {
        x_range: (0.0, 1.0),
        y_range: (0.0, 1.0),
        scale: ColourScale::Decibel { range_db: -3.0 },
        ..HeatmapChart::default()
    };
    let m = message(report::heatmap(
        &heat,
        Grid {
            values: &[1.0; 5],
            columns: 2,
            rows: 3,
        },
    ));
    assert_eq!(m, "heatmap: grid: 5 values for 3 rows × 2 columns");
    let m = message(report::heatmap(
        &heat,
        Grid {
            values: &[1.0; 6],
            columns: 2,
            rows: 3,
        },
    ));
    assert!(m.contains("range_db"), "{m}");

    let m = message(report::sweep(&SweepChart::default(), &[], &[]));
    assert_eq!(m, "sweep: series: at least one series is needed");
}

#[test]
fn a_nan_ordinate_is_a_gap_and_an_infinity_is_refused() {
    let x = [0.0, 1.0, 2.0, 3.0, 4.0];
    let params = LinesChart {
        frame: Frame::new("", "time, s", "speed, rpm").with_size(500, 300),
        ..LinesChart::default()
    };
    let draw = |y: &[f64]| {
        report::lines(
            &params,
            &[Series {
                name: "",
                x: &x,
                y,
                stroke: Stroke::Solid,
            }],
        )
    };
    let joined = draw(&[1.0, 2.0, 3.0, 2.0, 1.0]).unwrap();
    let gapped = draw(&[1.0, 2.0, f64::NAN, 2.0, 1.0]).unwrap();
    // The gap removes the strokes into and out of the missing row.
    assert_ne!(joined, gapped);
    let m = message(draw(&[1.0, f64::INFINITY, 3.0, 2.0, 1.0]));
    assert_eq!(
        m,
        "lines: series[0].y[1]: must be finite or NaN (a gap), got inf"
    );
}
