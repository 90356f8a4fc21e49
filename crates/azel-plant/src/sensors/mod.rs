//! Sensors: the gyro of eq. (4) on each axis's inertial rate, the tachometer
//! (rate relative to the base) and the encoder (angle relative to the base).
//!
//! Each is its own model with its own parameters. The ideal setting is valid for
//! all three; scale-factor error and encoder quantization are modelled now, and
//! noise enters through the same seam later (a sensor maps the true value to the
//! measured one at a sample instant).

pub mod encoder;
pub mod gyro;
pub mod tachometer;

use serde::{Deserialize, Serialize};

pub use encoder::EncoderParams;
pub use gyro::{GyroParams, GyroState, GyroStep};
pub use tachometer::TachometerParams;

use crate::ParamError;

/// The sensors of both axes (the same model on each axis).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct SensorParams {
    /// Rate gyros on the inertial rate of each axis, eq. (4).
    pub gyro: GyroParams,
    /// Tachometers on each axis's relative rate.
    pub tachometer: TachometerParams,
    /// Encoders on each axis's relative angle.
    pub encoder: EncoderParams,
}

impl SensorParams {
    /// Checks every sensor parameter; the error's field is relative to the sensors table.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.gyro.validate().map_err(|e| e.prefixed("gyro"))?;
        self.tachometer
            .validate()
            .map_err(|e| e.prefixed("tachometer"))?;
        self.encoder.validate().map_err(|e| e.prefixed("encoder"))?;
        Ok(())
    }
}
