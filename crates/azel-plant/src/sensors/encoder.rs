//! Encoder: the axis angle relative to the base, rad, optionally quantized.

use serde::{Deserialize, Serialize};

use crate::ParamError;

/// Encoder model. With `counts_per_rev = 0` the encoder is ideal; otherwise the
/// reading is the angle truncated towards minus infinity to a whole count, as an
/// incremental encoder's counter reports it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct EncoderParams {
    /// Counts per revolution of the axis (0: ideal, no quantization).
    pub counts_per_rev: u64,
}

impl EncoderParams {
    /// The size of one count, rad (0 when ideal).
    pub fn resolution_rad(&self) -> f64 {
        if self.counts_per_rev == 0 {
            0.0
        } else {
            core::f64::consts::TAU / self.counts_per_rev as f64
        }
    }

    /// The reading of a true relative angle, rad.
    #[inline]
    pub fn measure(&self, angle_rad: f64) -> f64 {
        if self.counts_per_rev == 0 {
            angle_rad
        } else {
            let r = self.resolution_rad();
            (angle_rad / r).floor() * r
        }
    }

    /// Checks the parameters (every count is valid).
    pub fn validate(&self) -> Result<(), ParamError> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantizes_to_whole_counts() {
        let e = EncoderParams { counts_per_rev: 4 };
        let q = core::f64::consts::FRAC_PI_2;
        assert_eq!(e.measure(0.99 * q), 0.0);
        assert_eq!(e.measure(1.01 * q), q);
        assert_eq!(e.measure(-0.01), -q);
        assert_eq!(EncoderParams::default().measure(0.123), 0.123);
    }
}
