//! Every chart renders to a decodable PNG of the requested size that is not
//! blank, on synthetic data shaped like what the reports will plot.
//!
//! Set `AXLEBOX_REPORT_GALLERY=/some/dir` to also write each chart there, to
//! look at them.

use axlebox::report::{
    self, Channel, ColourScale, Frame, Grid, HeatmapChart, LegendPosition, LinesChart, Marker,
    OrderFamily, Peak, Series, Span, SpectrumChart, Stroke, SweepChart, SweepSeries, WaveformChart,
};
use std::f64::consts::PI;

/// Decodes PNG bytes and checks their size; returns the RGB pixels.
fn decode(png: &[u8], width_px: u32, height_px: u32) -> image::RgbImage {
    let img = image::load_from_memory_with_format(png, image::ImageFormat::Png)
        .expect("valid PNG")
        .to_rgb8();
    assert_eq!(img.dimensions(), (width_px, height_px));
    img
}

/// Pixels that differ from the white background.
fn inked(img: &image::RgbImage) -> usize {
    img.pixels().filter(|p| p.0 != [255, 255, 255]).count()
}

/// Pixels of a given colour (exact match).
fn count_colour(img: &image::RgbImage, rgb: [u8; 3]) -> usize {
    img.pixels().filter(|p| p.0 == rgb).count()
}

fn gallery(name: &str, png: &[u8]) {
    if let Some(dir) = std::env::var_os("AXLEBOX_REPORT_GALLERY") {
        let path = std::path::Path::new(&dir).join(name);
        report::write_png(&path, png).unwrap();
    }
}

/// A deterministic vibration-like signal: decaying impacts every `period`
/// samples ringing at a resonance, on a slow sinusoid.
fn impacts(n: usize, fs_hz: f64) -> Vec<f64> {
    let period = 5120;
    (0..n)
        .map(|i| {
            let t = i as f64 / fs_hz;
            let since = (i % period) as f64 / fs_hz;
            0.3 * (2.0 * PI * 25.0 * t).sin()
                + 4.0 * (-since * 800.0).exp() * (2.0 * PI * 3000.0 * since).sin()
        })
        .collect()
}

#[test]
fn waveform_of_a_million_samples() {
    const FS_HZ: f64 = 51_200.0;
    let a = impacts(1_000_000, FS_HZ);
    let b: Vec<f64> = a.iter().map(|v| -0.5 * v).collect();
    let params = WaveformChart {
        frame: Frame::new("Axle-box acceleration", "time, s", "acceleration, m/s²")
            .with_size(1000, 600),
        start_s: 0.0,
        fs_hz: FS_HZ,
    };
    let channels = [
        Channel {
            name: "vertical",
            samples: &a,
        },
        Channel {
            name: "lateral",
            samples: &b,
        },
    ];
    let png = report::waveform(&params, &channels).unwrap();
    gallery("waveform.png", &png);
    let img = decode(&png, 1000, 600);
    // The envelope fills most of each panel's width in the series colour.
    let c = report::colour(0);
    let blue = [c.0, c.1, c.2];
    assert!(count_colour(&img, blue) > 2 * 800, "series barely drawn");
    assert!(inked(&img) > 20_000);
}

fn series_colour(i: usize) -> [u8; 3] {
    let c = report::colour(i);
    [c.0, c.1, c.2]
}

#[test]
fn lines_speed_profile_with_legend_and_shading() {
    let t: Vec<f64> = (0..2001).map(|i| i as f64 * 0.005).collect();
    let input: Vec<f64> = t
        .iter()
        .map(|t| 1500.0 + 400.0 * (2.0 * PI * 0.1 * t).sin())
        .collect();
    let estimated: Vec<f64> = input
        .iter()
        .enumerate()
        .map(|(i, v)| v + 15.0 * ((i as f64 * 0.7).sin() + (i as f64 * 0.13).cos()))
        .collect();
    let fitted: Vec<f64> = t
        .iter()
        .map(|t| 1500.0 + 395.0 * (2.0 * PI * 0.1 * t).sin())
        .collect();
    let params = LinesChart {
        frame: Frame::new("Shaft speed", "time, s", "speed, rpm"),
        shaded: vec![
            Span {
                start: 2.0,
                end: 3.1,
            },
            Span {
                start: 7.5,
                end: 8.0,
            },
        ],
        shaded_label: "low confidence".into(),
        legend: LegendPosition::LowerLeft,
    };
    let series = [
        Series {
            name: "input",
            x: &t,
            y: &input,
            stroke: Stroke::Solid,
        },
        Series {
            name: "estimated",
            x: &t,
            y: &estimated,
            stroke: Stroke::Solid,
        },
        Series {
            name: "fitted",
            x: &t,
            y: &fitted,
            stroke: Stroke::Dashed,
        },
    ];
    let png = report::lines(&params, &series).unwrap();
    gallery("lines.png", &png);
    let img = decode(&png, 1000, 500);
    for i in 0..3 {
        assert!(
            count_colour(&img, series_colour(i)) > 500,
            "series {i} missing"
        );
    }
    assert!(
        count_colour(&img, [225, 225, 225]) > 5_000,
        "shading missing"
    );
}

/// A spectrum with Lorentzian-like lines at the given orders on a noise floor.
fn synthetic_spectrum(orders: &[f64], lines: &[(f64, f64)]) -> Vec<f64> {
    orders
        .iter()
        .enumerate()
        .map(|(i, &o)| {
            let floor = 0.02 * (1.0 + 0.5 * ((i as f64) * 1.7).sin().abs());
            floor
                + lines
                    .iter()
                    .map(|&(c, a)| a / (1.0 + ((o - c) / 0.01).powi(2)))
                    .sum::<f64>()
        })
        .collect()
}

#[test]
fn order_spectrum_with_markers_and_peaks() {
    const BPFO: f64 = 3.58;
    const BPFI: f64 = 5.42;
    const FTF: f64 = 0.398;
    let orders: Vec<f64> = (0..40_000).map(|i| i as f64 * 0.0005).collect();
    let amp = synthetic_spectrum(
        &orders,
        &[
            (BPFO, 1.0),
            (2.0 * BPFO, 0.55),
            (3.0 * BPFO, 0.3),
            (1.0, 0.4),
        ],
    );
    let params = SpectrumChart {
        frame: Frame::new(
            "Order spectrum, outer-race fault",
            "order",
            "amplitude, m/s²",
        ),
        order_range: Some((0.0, 15.0)),
        families: vec![
            OrderFamily {
                name: "BPFO".into(),
                order: BPFO,
                harmonics: 4,
            },
            OrderFamily {
                name: "BPFI".into(),
                order: BPFI,
                harmonics: 2,
            },
            OrderFamily {
                name: "FTF".into(),
                order: FTF,
                harmonics: 3,
            },
            OrderFamily {
                name: "1×".into(),
                order: 1.0,
                harmonics: 1,
            },
        ],
    };
    let peaks = [
        Peak {
            order: BPFO,
            amplitude: 1.02,
        },
        Peak {
            order: 2.0 * BPFO,
            amplitude: 0.57,
        },
        Peak {
            order: 3.0 * BPFO,
            amplitude: 0.32,
        },
        Peak {
            order: 1.0,
            amplitude: 0.42,
        },
    ];
    let png = report::order_spectrum(&params, &orders, &amp, &peaks).unwrap();
    gallery("spectrum.png", &png);
    let img = decode(&png, 1000, 500);
    assert!(count_colour(&img, [50, 50, 60]) > 800, "trace missing");
    assert!(
        count_colour(&img, series_colour(0)) > 4 * 20,
        "peak markers missing"
    );
    for family in 0..4 {
        assert!(
            count_colour(&img, series_colour(family + 1)) > 100,
            "family {family} missing"
        );
    }
}

#[test]
fn heatmap_of_order_frequency_map() {
    let (columns, rows) = (300, 200);
    let (x_range, y_range) = ((0.0, 12.0), (0.0, 5000.0));
    let mut values = vec![0.0; columns * rows];
    for r in 0..rows {
        let f = y_range.1 * (r as f64 + 0.5) / rows as f64;
        for c in 0..columns {
            let o = x_range.1 * (c as f64 + 0.5) / columns as f64;
            let ridge = |order: f64| (-((o - order) / 0.08).powi(2)).exp();
            let resonance = (-((f - 3000.0) / 400.0).powi(2)).exp();
            values[r * columns + c] =
                1e-3 + resonance * (ridge(3.58) + 0.5 * ridge(7.16)) + 0.2 * ridge(1.0);
        }
    }
    let params = HeatmapChart {
        frame: Frame::new("Order–frequency map", "order", "frequency, Hz"),
        x_range,
        y_range,
        colour_label: "amplitude, dB re max".into(),
        scale: ColourScale::Decibel { range_db: 50.0 },
    };
    let png = report::heatmap(
        &params,
        Grid {
            values: &values,
            columns,
            rows,
        },
    )
    .unwrap();
    gallery("heatmap.png", &png);
    let img = decode(&png, 1000, 500);
    // Both ends of the colour scale are present: the floor and the ridge.
    let bottom = report::viridis(0.0);
    assert!(count_colour(&img, [bottom.0, bottom.1, bottom.2]) > 10_000);
    // The top end of viridis is yellow (high red and green, low blue); count
    // it left of the colour bar's 120 px panel, i.e. in the map itself.
    let yellow = img
        .enumerate_pixels()
        .filter(|(x, _, p)| *x < 1000 - 120 && p.0[0] > 200 && p.0[1] > 200 && p.0[2] < 100)
        .count();
    assert!(yellow > 50, "ridge peak missing: {yellow} yellow pixels");

    let linear = HeatmapChart {
        scale: ColourScale::Linear,
        colour_label: "amplitude, m/s²".into(),
        ..params
    };
    let png = report::heatmap(
        &linear,
        Grid {
            values: &values,
            columns,
            rows,
        },
    )
    .unwrap();
    gallery("heatmap_linear.png", &png);
    decode(&png, 1000, 500);
}

#[test]
fn sweep_with_lower_panel() {
    const SIZE_MM: [f64; 6] = [0.5, 1.0, 1.5, 2.0, 2.5, 3.0];
    const OUTER_PAPER: [f64; 6] = [1.2, 1.9, 2.6, 3.1, 3.5, 3.8];
    const OUTER_OURS: [f64; 6] = [1.25, 1.85, 2.5, 3.2, 3.45, 3.9];
    const INNER_PAPER: [f64; 6] = [1.1, 1.5, 1.9, 2.2, 2.4, 2.6];
    const INNER_OURS: [f64; 6] = [1.05, 1.55, 2.0, 2.1, 2.45, 2.5];
    const RMS_OUTER: [f64; 6] = [0.8, 1.1, 1.6, 2.0, 2.3, 2.7];
    const RMS_INNER: [f64; 6] = [0.7, 0.9, 1.2, 1.4, 1.7, 1.9];
    let params = SweepChart {
        frame: Frame::new("ACSF vs fault size", "fault size, mm", "ACSF").with_size(900, 650),
        lower_y_label: "RMS, m/s²".into(),
        legend: LegendPosition::UpperLeft,
    };
    let s = |name, y: &'static [f64], marker, stroke, colour| SweepSeries {
        line: Series {
            name,
            x: &SIZE_MM,
            y,
            stroke,
        },
        marker,
        colour,
    };
    let upper = [
        s(
            "outer, paper",
            &OUTER_PAPER,
            Marker::Square,
            Stroke::Dashed,
            0,
        ),
        s("outer, ours", &OUTER_OURS, Marker::Circle, Stroke::Solid, 0),
        s(
            "inner, paper",
            &INNER_PAPER,
            Marker::Triangle,
            Stroke::Dashed,
            1,
        ),
        s("inner, ours", &INNER_OURS, Marker::Cross, Stroke::Solid, 1),
    ];
    let lower = [
        s("outer", &RMS_OUTER, Marker::Circle, Stroke::Solid, 0),
        s("inner", &RMS_INNER, Marker::Circle, Stroke::Solid, 1),
    ];
    let png = report::sweep(&params, &upper, &lower).unwrap();
    gallery("sweep.png", &png);
    let img = decode(&png, 900, 650);
    assert!(count_colour(&img, series_colour(0)) > 400);
    assert!(count_colour(&img, series_colour(1)) > 400);

    let png = report::sweep(&params, &upper, &[]).unwrap();
    gallery("sweep_single.png", &png);
    decode(&png, 900, 650);
}
