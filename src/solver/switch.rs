//! Switches: instants where the right-hand side jumps in time, such as a
//! roller reaching a fault edge, located so that no step straddles one.
//!
//! An embedded pair sees a jump inside a step as a large local error: it
//! rejects, shrinks the step geometrically until the jump's share passes
//! the tolerance, and grows back over many short steps. In the Eq. 25
//! outer-fault case that cost ~17 rejected trials and ~50 extra accepted
//! steps per edge, a quarter more steps than the healthy bearing. When the
//! system labels the smooth pieces of f ([`OdeSystem::piece`]), the stepper
//! instead ends a step at the last double before the switch and starts the
//! next at the first double after it, with k₁ evaluated there: one extra
//! evaluation per switch, and every step (and its interpolant) sees one
//! smooth f.
//!
//! Between the two doubles the state is held, a time gap of one ulp of t
//! (~1e-15 s at 5 s): far below any tolerance.
//!
//! # References
//! - E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential
//!   Equations I*, 2nd ed., Springer 1993, Sec. II.6 ("Discontinuous
//!   equations": integrate up to the discontinuity and restart there).

use super::OdeSystem;

/// The two sides of a switch: adjacent doubles with f's piece at
/// `before_s` the step's own and at `after_s` another.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Switch {
    pub before_s: f64,
    pub after_s: f64,
}

/// Fraction of the system's shortest piece ([`OdeSystem::shortest_piece_s`])
/// a step may span. A step no longer than a piece cannot hold a whole one;
/// the other 10 % keeps clear of the ways a step grows past its request
/// (the last step stretched by up to 1 %, a step end snapped onto a sample
/// time by up to 1 ppm) and of a bound read from a sampled speed.
pub(crate) const PIECE_STEP_FRACTION: f64 = 0.9;

/// Steps a span of `span_s` takes at least when no step may exceed
/// [`PIECE_STEP_FRACTION`] of a piece `shortest_piece_s` long: what a
/// caller can check before starting a run the bound would make endless.
pub(crate) fn steps_forced_by_pieces(span_s: f64, shortest_piece_s: f64) -> f64 {
    span_s / (PIECE_STEP_FRACTION * shortest_piece_s)
}

/// `max_step_s` lowered, for a system with switches, to
/// [`PIECE_STEP_FRACTION`] of its shortest piece over [`t0_s`, `t1_s`].
pub(crate) fn piece_step_cap<S: OdeSystem<N>, const N: usize>(
    system: &S,
    max_step_s: f64,
    t0_s: f64,
    t1_s: f64,
) -> f64 {
    if system.has_switches() {
        max_step_s.min(PIECE_STEP_FRACTION * system.shortest_piece_s(t0_s, t1_s))
    } else {
        max_step_s
    }
}

/// A switch in (`t_a_s`, `t_b_s`], given that the piece at `t_a_s` is
/// `piece_a` and the piece at `t_b_s` is another: bisection down to two
/// adjacent doubles (~35 halvings of a 20 µs step at t ≈ 5 s).
///
/// With one switch in the interval it is that switch. With several (a
/// roller entering and leaving a narrow fault inside one step), it is one of
/// them and [t_a, before] may hold others whose net change is nil; the
/// error control still guards such a step, as it guards every step of a
/// system without labels. A step that held a whole piece would show no
/// change at all: [`piece_step_cap`] keeps steps shorter than that.
#[inline]
pub(crate) fn locate<S: OdeSystem<N>, const N: usize>(
    system: &S,
    t_a_s: f64,
    t_b_s: f64,
    piece_a: u64,
) -> Switch {
    let (mut lo, mut hi) = (t_a_s, t_b_s);
    loop {
        let mid = lo + 0.5 * (hi - lo);
        // Once lo and hi are adjacent doubles the midpoint rounds onto one.
        if mid <= lo || mid >= hi {
            return Switch {
                before_s: lo,
                after_s: hi,
            };
        }
        if system.piece(mid) == piece_a {
            lo = mid;
        } else {
            hi = mid;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// f jumps at `edge_s`: the piece is 1 from there on.
    struct Step {
        edge_s: f64,
    }

    impl OdeSystem<1> for Step {
        fn rhs(&self, t_s: f64, _y: &[f64; 1], dydt: &mut [f64; 1]) {
            dydt[0] = self.piece(t_s) as f64;
        }
        fn has_switches(&self) -> bool {
            true
        }
        fn piece(&self, t_s: f64) -> u64 {
            u64::from(t_s >= self.edge_s)
        }
    }

    #[test]
    fn the_switch_lies_between_adjacent_doubles_around_the_edge() {
        for edge_s in [1e-9, 0.3, 4.999_999_999_7, 5.0, 1234.5678] {
            let system = Step { edge_s };
            let (t_a, t_b) = (edge_s * (1.0 - 1e-6), edge_s + 2e-5);
            let switch = locate(&system, t_a, t_b, 0);
            assert_eq!(
                switch.after_s, edge_s,
                "the first double at or past the edge"
            );
            assert_eq!(switch.before_s.next_up(), switch.after_s);
        }
    }
}
