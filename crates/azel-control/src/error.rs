//! Configuration errors.
//!
//! Every constructor in this crate validates its parameters and returns
//! `Result<_, ConfigError>`. The error names the offending parameter (with its
//! path, e.g. `position[1].e_lim_rad` at the platform level) and states the
//! allowed range in words, so a user can fix a scenario file without reading code.
//! No heap: both fields are `&'static str`.

use core::fmt;

/// A parameter is outside its allowed range.
///
/// `parameter` is the field name as spelled in the gain/parameter structs;
/// `allowed` says what values are accepted (e.g. `"finite and > 0"`).
/// At the platform level `group` and `axis` locate the parameter
/// (`position[1].e_lim_rad`); for a standalone block they are empty.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ConfigError {
    /// Field name of the offending parameter, e.g. `"sample_time_s"`.
    pub parameter: &'static str,
    /// The allowed range, in words, e.g. `"finite and > 0"`.
    pub allowed: &'static str,
    /// The group of parameters it belongs to (`"position"`, `"inertial"`), or `""`.
    pub group: &'static str,
    /// The axis (0 = azimuth, 1 = elevation), if the parameter is per axis.
    pub axis: Option<usize>,
}

impl ConfigError {
    /// Builds an error for `parameter` with the `allowed` range.
    pub const fn new(parameter: &'static str, allowed: &'static str) -> Self {
        Self {
            parameter,
            allowed,
            group: "",
            axis: None,
        }
    }

    /// The same error located in `group[axis]`.
    pub const fn at(self, group: &'static str, axis: usize) -> Self {
        Self {
            group,
            axis: Some(axis),
            ..self
        }
    }
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("invalid controller parameter `")?;
        if !self.group.is_empty() {
            f.write_str(self.group)?;
            if let Some(axis) = self.axis {
                write!(f, "[{axis}]")?;
            }
            f.write_str(".")?;
        }
        write!(f, "{}`: must be {}", self.parameter, self.allowed)
    }
}

impl core::error::Error for ConfigError {}

/// Range descriptions shared by the validators (one spelling everywhere).
pub(crate) mod allowed {
    pub const POSITIVE: &str = "finite and > 0";
    pub const NON_NEGATIVE: &str = "finite and >= 0";
    pub const FINITE: &str = "finite";
}

use num_traits::Float;

/// `Ok(x)` if `x` is finite and > 0.
pub(crate) fn positive<T: Float>(x: T, parameter: &'static str) -> Result<T, ConfigError> {
    if x.is_finite() && x > T::zero() {
        Ok(x)
    } else {
        Err(ConfigError::new(parameter, allowed::POSITIVE))
    }
}

/// `Ok(x)` if `x` is finite and >= 0.
pub(crate) fn non_negative<T: Float>(x: T, parameter: &'static str) -> Result<T, ConfigError> {
    if x.is_finite() && x >= T::zero() {
        Ok(x)
    } else {
        Err(ConfigError::new(parameter, allowed::NON_NEGATIVE))
    }
}

/// `Ok(x)` if `x` is finite.
pub(crate) fn finite<T: Float>(x: T, parameter: &'static str) -> Result<T, ConfigError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(ConfigError::new(parameter, allowed::FINITE))
    }
}
