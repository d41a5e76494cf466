//! The range checks the config sections share: hidden widths, positive and non-negative
//! fields, each error naming its field.
use hisrl_envs::ConfigError;

/// Hidden widths: positive multiples of 4.
pub(super) fn widths(field: &str, widths: &[usize]) -> Result<(), ConfigError> {
    match widths.iter().find(|w| **w == 0 || **w % 4 != 0) {
        Some(&w) => Err(ConfigError::OutOfRange {
            field: field.into(),
            value: w as f64,
            accepted: "positive multiples of 4",
        }),
        None => Ok(()),
    }
}

/// Each value is finite and > 0, else an error naming its field.
pub(super) fn positive(fields: &[(&str, f64)]) -> Result<(), ConfigError> {
    for &(field, value) in fields {
        if !(value > 0.0 && value.is_finite()) {
            return Err(ConfigError::NotPositive {
                field: field.into(),
                value,
            });
        }
    }
    Ok(())
}

/// Each value is finite and ≥ 0, else an error naming its field.
pub(super) fn non_negative(fields: &[(&str, f32)]) -> Result<(), ConfigError> {
    for &(field, value) in fields {
        if !(value >= 0.0 && value.is_finite()) {
            return Err(ConfigError::Negative {
                field: field.into(),
                value: f64::from(value),
            });
        }
    }
    Ok(())
}
