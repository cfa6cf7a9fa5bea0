//! A parameter that breaks a rule, named by its field: the one shape of the
//! library's parameter checks, which each module's error wraps with its own
//! context (`speed profile: `mean_rpm` must be positive`).

/// A field and the rule its value breaks.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{field}` {rule}")]
pub struct Broken {
    /// The field, as the caller's parameter struct or file names it.
    pub field: &'static str,
    /// The rule, worded to follow the field ("must be positive").
    pub rule: String,
}

/// `Ok` when `holds`, else `field` breaking `rule`. The rule is written out
/// only when broken: pass `format_args!(…)` for a worded one, so a check
/// that holds allocates nothing.
pub fn ensure(
    holds: bool,
    field: &'static str,
    rule: impl std::fmt::Display,
) -> Result<(), Broken> {
    if holds {
        Ok(())
    } else {
        Err(Broken {
            field,
            rule: rule.to_string(),
        })
    }
}

/// Whether `value` is a finite number above zero.
pub fn positive(value: f64) -> bool {
    value.is_finite() && value > 0.0
}
