//! The sensors as the sample loop reads them: the true state of the integrator
//! mapped to the readings the command source gets at each sample instant, with
//! every error model of `azel_plant::sensors` applied.
//!
//! At sample `k` (instant `t_k`):
//!
//! ```text
//! gyro_k    = G(w_g(t_k))        w_g: the eq. (4) gyro's output (its 2nd-order bandwidth),
//!                                G: GyroErrorModel::sample (IEEE 952 terms, scale,
//!                                cross-axis, saturation, quantization, output rate)
//! encoder_k = E(q(t_k))          interpolation error, then the count's floor
//! rate_k    = tachometer:         c v (1 + r sin(n q)) + D sqrt(f_s) n_k
//!             encoder-difference: EncoderRateEstimator::update(encoder_k)
//! ```
//!
//! The noisy models draw from the run's named ChaCha8 streams
//! (`azel_plant::noise`), keyed by `simulation.seed`: the same seed gives the same
//! readings, bit for bit, whatever else runs on the machine. Each model draws a
//! fixed number of deviates per sample, so reading the sensors once per sample
//! (and only then) keeps a run reproducible. Nothing here allocates after
//! [`Sensing::new`].

use azel_control::rate::{EncoderRateConfig, EncoderRateEstimator};
use azel_plant::ParamError;
use azel_plant::noise::NoiseSeed;
use azel_plant::sensors::RateSource;
use azel_plant::sensors::{GyroErrorModel, TachometerModel};

use crate::SimError;
use crate::command::Measurements;
use crate::integrator::Integrator;
use crate::setup::RunSpec;

/// The run's sensors with their random state (gyro errors, tachometer noise) and
/// the encoder-difference rate estimators when the inner loop uses them.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensing {
    gyro: GyroErrorModel,
    tachometer: TachometerModel,
    encoder_rate: Option<[EncoderRateEstimator<f64>; 2]>,
}

impl Sensing {
    /// The sensors of `spec`, their noise seeded by `spec.simulation.seed`.
    ///
    /// # Errors
    /// [`SimError::Invalid`] naming the `sensors.*` field a model refuses.
    pub fn new(spec: &RunSpec) -> Result<Self, SimError> {
        let sim = &spec.simulation;
        let s = &spec.sensors;
        let seed = NoiseSeed(sim.seed);
        let rate_hz = sim.control_rate_hz;
        let invalid = |prefix: &str, e: ParamError| SimError::Invalid {
            field: format!("sensors.{prefix}.{}", e.field),
            value: e.value.to_string(),
            allowed: e.allowed,
        };
        let gyro = GyroErrorModel::new(&s.gyro.error_spec(), rate_hz, seed)
            .map_err(|e| invalid("gyro", e))?;
        let tachometer = TachometerModel::new(&s.tachometer, rate_hz, seed)
            .map_err(|e| invalid("tachometer", e))?;
        let encoder_rate = match s.rate_source {
            RateSource::Tachometer => None,
            RateSource::EncoderDifference => {
                let resolution = s.encoder.resolution_rad();
                let config = EncoderRateConfig {
                    sample_time_s: sim.sample_period_s(),
                    cutoff_hz: s.encoder_rate_filter_hz_at(rate_hz),
                    // Only `update_counts` uses the count size; an ideal encoder
                    // (no counts) is differenced in radians.
                    rad_per_count: if resolution > 0.0 { resolution } else { 1.0 },
                    counter_bits: 32,
                };
                let est = EncoderRateEstimator::new(&config).map_err(|e| SimError::Invalid {
                    field: "sensors.encoder_rate_filter_hz".into(),
                    value: config.cutoff_hz.to_string(),
                    allowed: format!(
                        "a cut-off in (0, {}] Hz (half the control rate): {e}",
                        0.5 * rate_hz
                    ),
                })?;
                let mut pair = [est, est];
                pair[0].initialize(spec.initial.psi_dot_rad_s);
                pair[1].initialize(spec.initial.theta_dot_rad_s);
                Some(pair)
            }
        };
        Ok(Sensing {
            gyro,
            tachometer,
            encoder_rate,
        })
    }

    /// The readings at the integrator's current state (call once per sample).
    #[inline]
    pub fn measure(&mut self, spec: &RunSpec, it: &Integrator) -> Measurements {
        let y = it.state();
        let e = &spec.sensors.encoder;
        // The encoder and tachometer of a two-mass axis read the side it names.
        let angles = it.model().encoder_angles_rad(y);
        let encoder_rad = [e.measure(angles[0]), e.measure(angles[1])];
        let tach = self
            .tachometer
            .sample(it.model().tachometer_rates_rad_s(y), angles);
        let tach_rad_s = match &mut self.encoder_rate {
            None => tach,
            Some(est) => [est[0].update(encoder_rad[0]), est[1].update(encoder_rad[1])],
        };
        Measurements {
            encoder_rad,
            tach_rad_s,
            gyro_rad_s: self.gyro.sample(it.gyro_rates_rad_s()),
        }
    }
}
