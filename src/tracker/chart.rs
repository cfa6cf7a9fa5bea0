//! An estimated speed curve as charts, drawn by the crate's one chart stack
//! ([`crate::report`]): the speed (with the fit and a reference curve when
//! given, rows that are not confident shaded, speed jumps marked) and the
//! row confidence. `speed --report` writes them.

use super::{RowFlag, SpeedTrack};
use crate::report::{lines, Frame, LegendPosition, LinesChart, ReportError, Series, Span, Stroke};

/// A reference curve to draw under the estimate: (time_s, speed_rpm)
/// points and their legend entry (the truth, a tacho).
#[derive(Debug, Clone, Copy)]
pub struct Reference<'a> {
    /// (time_s, speed_rpm) points.
    pub points: &'a [(f64, f64)],
    /// Legend entry.
    pub label: &'a str,
}

/// Headroom of a jump marker over the highest speed drawn (a marker spans
/// 0 to 110 % of it, so it crosses the whole curve).
const JUMP_MARKER_HEADROOM: f64 = 1.1;

/// The PNG of `track`'s speed over time, with `reference` when given; `None`
/// when there is no speed to draw (no row has an estimate, and there is no
/// reference or fit).
pub fn speed_png(
    track: &SpeedTrack,
    reference: Option<Reference<'_>>,
) -> Result<Option<Vec<u8>>, ReportError> {
    let (ref_t, ref_rpm): (Vec<f64>, Vec<f64>) =
        reference.map_or_else(Default::default, |r| r.points.iter().copied().unzip());
    let (est_t, est_rpm) = broken_at_jumps(track);
    let fit_rpm: Vec<f64> = track.fit.as_ref().map_or_else(Vec::new, |f| {
        track.time_s.iter().map(|&t| f.eval(t)).collect()
    });
    let formula = track.fit.as_ref().map(|f| f.formula()).unwrap_or_default();
    let (jump_t, jump_rpm) = jump_markers(track, &[&ref_rpm, &est_rpm, &fit_rpm]);

    let mut series = Vec::new();
    if let Some(r) = reference {
        series.push(Series {
            name: r.label,
            x: &ref_t,
            y: &ref_rpm,
            stroke: Stroke::Solid,
        });
    }
    series.push(Series {
        name: "estimated from vibration",
        x: &est_t,
        y: &est_rpm,
        stroke: Stroke::Solid,
    });
    if track.fit.is_some() {
        series.push(Series {
            name: &formula,
            x: &track.time_s,
            y: &fit_rpm,
            stroke: Stroke::Dashed,
        });
    }
    if !jump_t.is_empty() {
        series.push(Series {
            name: "speed jump",
            x: &jump_t,
            y: &jump_rpm,
            stroke: Stroke::Dashed,
        });
    }
    if !series.iter().any(|s| s.y.iter().any(|v| v.is_finite())) {
        return Ok(None);
    }
    lines(
        &LinesChart {
            frame: Frame::new("Estimated shaft speed", "time, s", "speed, rpm"),
            shaded: not_confident(track),
            shaded_label: "not confident".into(),
            legend: LegendPosition::LowerRight,
        },
        &series,
    )
    .map(Some)
}

/// The PNG of `track`'s row confidence over time.
pub fn confidence_png(track: &SpeedTrack) -> Result<Vec<u8>, ReportError> {
    lines(
        &LinesChart {
            frame: Frame::new("Confidence of the speed estimate", "time, s", "confidence"),
            legend: LegendPosition::LowerRight,
            ..LinesChart::default()
        },
        &[Series {
            name: "",
            x: &track.time_s,
            y: &track.confidence,
            stroke: Stroke::Solid,
        }],
    )
}

/// The estimate with a gap (a NaN point) at each speed jump, so that the
/// line does not join the speeds before and after it.
fn broken_at_jumps(track: &SpeedTrack) -> (Vec<f64>, Vec<f64>) {
    let n = track.time_s.len() + track.jumps.len();
    let (mut t_out, mut rpm_out) = (Vec::with_capacity(n), Vec::with_capacity(n));
    let mut next_jump = track.jumps.iter().map(|j| j.time_s).peekable();
    for (&t, &v) in track.time_s.iter().zip(&track.speed_rpm) {
        while let Some(tj) = next_jump.next_if(|&tj| tj <= t) {
            t_out.push(tj);
            rpm_out.push(f64::NAN);
        }
        t_out.push(t);
        rpm_out.push(v);
    }
    (t_out, rpm_out)
}

/// One vertical segment per jump, from 0 to a little above the highest
/// speed in `curves`, separated by NaN gaps.
fn jump_markers(track: &SpeedTrack, curves: &[&[f64]]) -> (Vec<f64>, Vec<f64>) {
    // f64::max skips the NaN of rows without an estimate.
    let top_rpm = curves
        .iter()
        .flat_map(|c| c.iter().copied())
        .fold(0.0, f64::max);
    let top_rpm = (JUMP_MARKER_HEADROOM * top_rpm).max(1.0);
    let mut t = Vec::with_capacity(3 * track.jumps.len());
    let mut rpm = Vec::with_capacity(3 * track.jumps.len());
    for j in &track.jumps {
        t.extend([j.time_s, j.time_s, j.time_s]);
        rpm.extend([0.0, top_rpm, f64::NAN]);
    }
    (t, rpm)
}

/// The stretches of rows that are not confident, each widened by half a
/// row on either side so that a single row shows.
fn not_confident(track: &SpeedTrack) -> Vec<Span> {
    let half_row_s = match track.time_s.as_slice() {
        [a, b, ..] => 0.5 * (b - a),
        _ => 0.0,
    };
    track
        .flagged_intervals()
        .into_iter()
        .filter(|(_, _, flag)| *flag != RowFlag::Confident)
        .map(|(start, end, _)| Span {
            start: start - half_row_s,
            end: end + half_row_s,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tracker::Jump;

    /// A track of `speed_rpm` (rows 5 ms apart, all confident) and `jumps`.
    fn track(speed_rpm: Vec<f64>, jumps: Vec<Jump>) -> SpeedTrack {
        let n = speed_rpm.len();
        let mut t = crate::tracker::tests::track_with(vec![RowFlag::Confident; n]);
        t.speed_rpm = speed_rpm;
        t.jumps = jumps;
        t
    }

    #[test]
    fn a_jump_breaks_the_line() {
        let jump = Jump {
            time_s: 0.012,
            before_rpm: 1000.0,
            after_rpm: 1200.0,
        };
        let t = track(vec![1000.0, 1000.0, 1000.0, 1200.0, 1200.0], vec![jump]);
        let (x, y) = broken_at_jumps(&t);
        assert_eq!(x.len(), 6);
        assert_eq!(x[3], 0.012);
        assert!(y[3].is_nan());
        assert_eq!(y[4], 1200.0);
        let (mx, my) = jump_markers(&t, &[&y]);
        assert_eq!(mx, [0.012; 3]);
        assert_eq!(my[..2], [0.0, JUMP_MARKER_HEADROOM * 1200.0]);
        assert!(my[2].is_nan());
    }

    #[test]
    fn draws_a_track_with_gaps_and_jumps() {
        let mut t = track(
            vec![1000.0, f64::NAN, 1000.0, 1200.0, 1200.0],
            vec![Jump {
                time_s: 0.012,
                before_rpm: 1000.0,
                after_rpm: 1200.0,
            }],
        );
        t.flags[1] = RowFlag::NoEstimate;
        assert_eq!(not_confident(&t).len(), 1);
        let png = speed_png(
            &t,
            Some(Reference {
                points: &[(0.0, 1000.0), (0.02, 1200.0)],
                label: "true speed",
            }),
        )
        .unwrap()
        .unwrap();
        assert!(png.starts_with(b"\x89PNG"));
        assert!(confidence_png(&t).unwrap().starts_with(b"\x89PNG"));
        // No row with an estimate and nothing else: nothing to draw.
        let empty = track(vec![f64::NAN; 3], Vec::new());
        assert_eq!(speed_png(&empty, None).unwrap(), None);
    }
}
