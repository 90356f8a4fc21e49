//! Soft travel limits: keep an axis's command inside its mechanical travel with a
//! margin, before the hard end stops are reached.
//!
//! An axis with travel `[min_rad, max_rad]` (relative angle, encoder) and margin
//! `margin_rad` has the soft band `[lo, hi] = [min + margin, max - margin]`:
//!
//! - **Position mode:** the angle setpoint is clamped into `[lo, hi]`, so the
//!   position loop never aims past the soft band.
//! - **Inertial mode:** inside the band the inertial-rate setpoint passes
//!   unchanged. Past `hi` the setpoint is clamped to at most
//!   `-return_gain_per_s (q - hi)` (past `lo`, at least `return_gain_per_s (lo - q)`):
//!   the axis may not be commanded further out, and is drawn back at a rate
//!   proportional to the overrun. The setpoint is inertial, so a base turning the
//!   axis outward at `w_b` still pushes it about `w_b / return_gain_per_s` beyond
//!   `hi` before the loop holds it: choose the margin to cover the vehicle's rates.
//!
//! No heap, no panic: a non-finite encoder value has already been replaced by the
//! platform controller's held value before the limit is applied.

use crate::error::{ConfigError, finite, non_negative, positive};
use num_traits::Float;

/// The travel of one axis and how the soft limit acts.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct TravelLimit<T> {
    /// Lower end of the mechanical travel (rad).
    pub min_rad: T,
    /// Upper end of the mechanical travel (rad), `> min_rad + 2 margin_rad`.
    pub max_rad: T,
    /// Distance kept from each end (rad), `>= 0`.
    pub margin_rad: T,
    /// Inertial mode: the return rate per radian of overrun (1/s), `> 0`.
    pub return_gain_per_s: T,
}

impl<T: Float> TravelLimit<T> {
    /// Checks the limit.
    ///
    /// # Errors
    /// [`ConfigError`] naming the field: non-finite ends, a negative margin, a
    /// band that is empty once the margins are taken, a non-positive gain.
    pub fn validate(&self) -> Result<(), ConfigError> {
        finite(self.min_rad, "min_rad")?;
        finite(self.max_rad, "max_rad")?;
        let m = non_negative(self.margin_rad, "margin_rad")?;
        positive(self.return_gain_per_s, "return_gain_per_s")?;
        // The ends and margin are finite here, so `<=` is the negation of `>`.
        if self.max_rad - m <= self.min_rad + m {
            return Err(ConfigError::new(
                "max_rad",
                "greater than min_rad + 2 margin_rad (a non-empty soft band)",
            ));
        }
        Ok(())
    }

    /// The soft band `[min + margin, max - margin]` (rad).
    #[inline]
    pub fn band(&self) -> (T, T) {
        (
            self.min_rad + self.margin_rad,
            self.max_rad - self.margin_rad,
        )
    }

    /// The position setpoint clamped into the soft band (rad).
    #[inline]
    pub fn clamp_position(&self, setpoint_rad: T) -> T {
        let (lo, hi) = self.band();
        setpoint_rad.max(lo).min(hi)
    }

    /// The inertial-rate setpoint (rad/s) allowed at the encoder angle `q_rad`.
    #[inline]
    pub fn clamp_rate(&self, setpoint_rad_s: T, q_rad: T) -> T {
        let (lo, hi) = self.band();
        if q_rad > hi {
            setpoint_rad_s.min(-self.return_gain_per_s * (q_rad - hi))
        } else if q_rad < lo {
            setpoint_rad_s.max(self.return_gain_per_s * (lo - q_rad))
        } else {
            setpoint_rad_s
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limit() -> TravelLimit<f64> {
        TravelLimit {
            min_rad: -0.5,
            max_rad: 1.25,
            margin_rad: 0.25,
            return_gain_per_s: 2.0,
        }
    }

    #[test]
    fn the_band_and_the_clamps() {
        let l = limit();
        assert_eq!(l.band(), (-0.25, 1.0));
        assert_eq!(l.clamp_position(1.5), 1.0);
        assert_eq!(l.clamp_position(-3.0), -0.25);
        assert_eq!(l.clamp_position(0.3), 0.3);
        // Inside: unchanged; past hi by 0.05: at most -0.1 rad/s.
        assert_eq!(l.clamp_rate(0.7, 0.0), 0.7);
        assert!((l.clamp_rate(0.7, 1.05) + 0.1).abs() < 1e-12);
        assert_eq!(l.clamp_rate(-0.5, 1.05), -0.5);
        assert!((l.clamp_rate(-0.7, -0.3) - 0.1).abs() < 1e-12);
    }

    #[test]
    fn bad_limits_are_named() {
        let mut l = limit();
        l.margin_rad = 1.0; // band [0.5, 0.25]: empty
        assert_eq!(l.validate().unwrap_err().parameter, "max_rad");
        let mut l = limit();
        l.return_gain_per_s = 0.0;
        assert_eq!(l.validate().unwrap_err().parameter, "return_gain_per_s");
        let mut l = limit();
        l.min_rad = f64::NAN;
        assert_eq!(l.validate().unwrap_err().parameter, "min_rad");
        assert!(limit().validate().is_ok());
    }
}
