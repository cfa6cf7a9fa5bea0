//! Characteristic orders of a bearing with a stationary outer ring.
//!
//! An "order" is a frequency per shaft revolution, so these hold at any speed.
//!
//! # References
//! - Liu, Wang, Zhang, Yang, *Establishment of dynamic model for axle box
//!   bearing of high-speed trains under variable speed conditions*, Eqs. 11,
//!   13, 15 and 22–24.
//! - R. B. Randall, J. Antoni, *Rolling element bearing diagnostics — a
//!   tutorial*, MSSP 25 (2011), Sec. 2 (the same formulas, with the minus sign
//!   in the ball-spin frequency).

use super::Geometry;

/// Fault orders (multiples of shaft speed) of a bearing.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CharacteristicOrders {
    /// Fundamental train (cage) order: (1/2)(1 − r), Eq. 11 divided by ω0.
    pub ftf: f64,
    /// Ball-pass order, outer race: (N0/2)(1 − r), Eq. 22.
    pub bpfo: f64,
    /// Ball-pass order, inner race: (N0/2)(1 + r), Eq. 23.
    pub bpfi: f64,
    /// Ball (roller) spin order: (D/2d)(1 − r²), Eq. 24 with the sign
    /// corrected (the paper prints "+", which gives 3.030 for its bearing
    /// instead of its own 2.871; see `docs/paper-notes.md`). A roller defect that strikes
    /// both races shows at 2 × BSF.
    pub bsf: f64,
}

impl CharacteristicOrders {
    /// Orders of `geometry`, with r = (d/D)·cos α.
    pub fn of(geometry: &Geometry) -> Self {
        let r = geometry.diameter_ratio();
        let n = geometry.rollers as f64;
        let pitch_over_roller = geometry.pitch_diameter_m / geometry.roller_diameter_m;
        Self {
            ftf: 0.5 * (1.0 - r),
            bpfo: 0.5 * n * (1.0 - r),
            bpfi: 0.5 * n * (1.0 + r),
            bsf: 0.5 * pitch_over_roller * (1.0 - r * r),
        }
    }

    /// Eq. 24 exactly as printed, with "+": kept so reports can show what the
    /// literal formula gives beside the corrected one.
    pub fn bsf_as_printed(geometry: &Geometry) -> f64 {
        let r = geometry.diameter_ratio();
        0.5 * geometry.pitch_diameter_m / geometry.roller_diameter_m * (1.0 + r * r)
    }

    /// Speed of the rollers relative to the inner ring, per shaft revolution:
    /// (1/2)(1 + r), Eq. 13 divided by ω0. N0 times this is BPFI.
    pub fn inner_relative(&self) -> f64 {
        1.0 - self.ftf
    }
}

impl Geometry {
    /// Characteristic orders of this geometry.
    pub fn orders(&self) -> CharacteristicOrders {
        CharacteristicOrders::of(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    /// Eqs. 22–24 evaluated by hand for Table 1 agree to the 4th decimal.
    const TABLE1_ORDER_TOL: f64 = 1e-4;

    fn table1() -> Geometry {
        Geometry::new(17, 26.5e-3, 156.25e-3, 10f64.to_radians()).unwrap()
    }

    #[test]
    fn table1_orders_match_hand_computation() {
        let o = table1().orders();
        assert_abs_diff_eq!(o.bpfo, 7.0803, epsilon = TABLE1_ORDER_TOL);
        assert_abs_diff_eq!(o.bpfi, 9.9197, epsilon = TABLE1_ORDER_TOL);
        assert_abs_diff_eq!(o.bsf, 2.8659, epsilon = TABLE1_ORDER_TOL);
        assert_abs_diff_eq!(o.ftf, 0.41649, epsilon = TABLE1_ORDER_TOL);
    }

    #[test]
    fn printed_eq24_gives_the_wrong_value_notes_describe() {
        assert_abs_diff_eq!(
            CharacteristicOrders::bsf_as_printed(&table1()),
            3.030,
            epsilon = 1e-3
        );
    }

    #[test]
    fn orders_obey_the_identities() {
        // BPFO + BPFI = N0 and BPFO = N0·FTF hold for any geometry.
        let g = Geometry::new(9, 7.94e-3, 39.04e-3, 0.0).unwrap();
        let o = g.orders();
        assert_abs_diff_eq!(o.bpfo + o.bpfi, 9.0, epsilon = 1e-12);
        assert_abs_diff_eq!(o.bpfo, 9.0 * o.ftf, epsilon = 1e-12);
        // CWRU's published drive-end orders (SKF 6205).
        assert_abs_diff_eq!(o.bpfo, 3.5848, epsilon = TABLE1_ORDER_TOL);
        assert_abs_diff_eq!(o.bpfi, 5.4152, epsilon = TABLE1_ORDER_TOL);
        assert_abs_diff_eq!(2.0 * o.bsf, 4.7135, epsilon = TABLE1_ORDER_TOL);
    }
}
