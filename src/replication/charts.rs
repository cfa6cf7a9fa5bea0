//! The charts of one run, drawn while its samples are still in memory.

use super::outcome::SpeedComparison;
use crate::analysis::{spectrum_png, Analysis};
use crate::bearing::CharacteristicOrders;
use crate::case::SpeedSource;
use crate::report::{
    lines, waveform, Channel, Frame, LegendPosition, LinesChart, ReportError, Series, Stroke,
    WaveformChart,
};
use crate::speed::SpeedProfile;

/// A rendered chart and its caption.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    /// Caption under the image.
    pub caption: String,
    /// PNG bytes.
    pub png: Vec<u8>,
}

/// Rows per second of the true-speed trace in the speed chart.
const SPEED_TRACE_RATE_HZ: f64 = 50.0;

/// Waveform, speed and order-spectrum charts of a run.
pub struct RunCharts<'a> {
    /// Label of the run ("paper, L0 = 1 mm").
    pub label: &'a str,
    /// The analysed channel.
    pub samples: &'a [f64],
    /// Its rate, Hz.
    pub fs_hz: f64,
    /// The channel's name.
    pub channel: &'a str,
    /// The simulated speed.
    pub truth: &'a SpeedProfile,
    /// Estimated speed, when an analysis estimated it.
    pub speed: Option<&'a SpeedComparison>,
    /// The analyses, each with its speed source when the run has more
    /// than one.
    pub spectra: Vec<(Option<SpeedSource>, &'a Analysis)>,
    /// Theory orders.
    pub orders: &'a CharacteristicOrders,
}

impl RunCharts<'_> {
    /// Renders the charts.
    pub fn render(&self) -> Result<Vec<Chart>, ReportError> {
        let mut charts = Vec::new();
        let wave = waveform(
            &WaveformChart {
                frame: self.over_time("Vibration", "acceleration, m/s²"),
                start_s: 0.0,
                fs_hz: self.fs_hz,
            },
            &[Channel {
                name: self.channel,
                samples: self.samples,
            }],
        )?;
        charts.push(Chart {
            caption: format!(
                "Time waveform of {} (min/max per pixel column)",
                self.channel
            ),
            png: wave,
        });

        let duration = self.samples.len() as f64 / self.fs_hz;
        let n = (duration * SPEED_TRACE_RATE_HZ).ceil() as usize + 1;
        let t: Vec<f64> = (0..n)
            .map(|i| (i as f64 / SPEED_TRACE_RATE_HZ).min(duration))
            .collect();
        let w: Vec<f64> = t.iter().map(|&x| self.truth.speed_rpm(x)).collect();
        let mut series = vec![Series {
            name: "input (simulated)",
            x: &t,
            y: &w,
            stroke: Stroke::Solid,
        }];
        if let Some(s) = self.speed {
            series.push(Series {
                name: "estimated from vibration",
                x: &s.time_s,
                y: &s.estimated_rpm,
                stroke: Stroke::Solid,
            });
            if !s.fitted_rpm.is_empty() {
                series.push(Series {
                    name: "fitted polynomial",
                    x: &s.time_s,
                    y: &s.fitted_rpm,
                    stroke: Stroke::Dashed,
                });
            }
        }
        let speed_png = lines(
            &LinesChart {
                frame: self.over_time("Shaft speed", "speed, rpm"),
                legend: LegendPosition::LowerRight,
                ..LinesChart::default()
            },
            &series,
        )?;
        charts.push(Chart {
            caption: "Shaft speed profile".into(),
            png: speed_png,
        });

        for &(source, a) in &self.spectra {
            charts.push(self.spectrum(source, a)?);
        }
        Ok(charts)
    }

    /// The frame of a chart over the run's time: titled "`what` (run
    /// label)", `y_label` up.
    fn over_time(&self, what: &str, y_label: &str) -> Frame {
        Frame::new(&format!("{what} ({})", self.label), "time, s", y_label)
    }

    /// The order spectrum of one analysis, its significant lines marked.
    fn spectrum(&self, source: Option<SpeedSource>, a: &Analysis) -> Result<Chart, ReportError> {
        let title = format!(
            "Order spectrum ({}{}, {}, band {:.0}-{:.0} Hz)",
            self.label,
            source.map_or(String::new(), |s| format!(", {} speed", s.name())),
            a.signal.method.name(),
            a.signal.band_hz.0,
            a.signal.band_hz.1
        );
        let spectrum = spectrum_png(a, self.orders, &title)?;
        // The verdict is not in the caption: the chart is drawn before a
        // healthy control's level gate is applied (the page states it).
        Ok(Chart {
            caption: format!(
                "Envelope order spectrum{}, significant lines marked",
                source.map_or(String::new(), |s| format!(" ({} speed)", s.name())),
            ),
            png: spectrum,
        })
    }
}
