//! The paper's printed numbers (`reference_data/paper_values.toml`), embedded
//! in the binary so reports can always show them beside ours.

/// Values the paper prints, with where it prints them.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct PaperValues {
    /// Theory orders as printed after Eq. 24.
    pub theory_printed: PrintedOrders,
    /// Simulated orders as printed for Figs. 8–10.
    pub simulated_printed: PrintedOrders,
    /// Experiment-vs-theory errors of Sec. 4.1.
    pub experiment_errors_printed: ExperimentErrors,
    /// The fitted speed quartics of Sec. 4.2.
    pub fitted_speed_printed: FittedSpeed,
}

/// One printed order per fault family.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct PrintedOrders {
    /// Where in the paper.
    pub source: String,
    /// Outer-ring fault order.
    pub outer_order: f64,
    /// Inner-ring fault order.
    pub inner_order: f64,
    /// Rolling-element fault order.
    pub roller_order: f64,
}

/// Printed percentage errors of the first three fault orders.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentErrors {
    /// Where in the paper.
    pub source: String,
    /// Outer-ring fault, k = 1, 2, 3, percent.
    pub outer_percent: [f64; 3],
    /// Inner-ring fault, k = 1, 2, 3, percent.
    pub inner_percent: [f64; 3],
}

/// Printed speed quartics.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct FittedSpeed {
    /// Where in the paper.
    pub source: String,
    /// Outer-fault experiment, rpm, highest power first.
    pub outer_coefficients_rpm: Vec<f64>,
    /// Inner-fault experiment, rpm, highest power first.
    pub inner_coefficients_rpm: Vec<f64>,
    /// Length of the experiment records, s.
    pub record_length_s: f64,
}

const PAPER_VALUES_TOML: &str = include_str!("../reference_data/paper_values.toml");

/// The paper's printed values.
pub fn paper_values() -> PaperValues {
    toml::from_str(PAPER_VALUES_TOML).expect("reference_data/paper_values.toml is valid (tested)")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::speed::SpeedSpec;

    #[test]
    fn reference_file_parses_and_matches_the_built_in_quartics() {
        let v = paper_values();
        assert_eq!(v.theory_printed.outer_order, 7.082);
        assert_eq!(v.simulated_printed.roller_order, 2.8694);
        let coefficients_rpm = |spec| match spec {
            SpeedSpec::Polynomial {
                coefficients_rpm, ..
            } => coefficients_rpm,
            _ => unreachable!("the paper's quartics are polynomials"),
        };
        let printed = v.fitted_speed_printed;
        assert_eq!(
            coefficients_rpm(SpeedSpec::paper_outer_quartic()),
            printed.outer_coefficients_rpm
        );
        assert_eq!(
            coefficients_rpm(SpeedSpec::paper_inner_quartic()),
            printed.inner_coefficients_rpm
        );
    }
}
