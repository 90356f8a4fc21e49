//! The gyro error model of IEEE Std 952 (specification format guide and test
//! procedure for single-axis interferometric fibre-optic gyros; its Annex C
//! defines the Allan-variance noise terms), applied to the sampled output of
//! eq. (4) on each axis.
//!
//! # Model
//!
//! With `w` the output of eq. (4) on this axis and `w_o` on the other axis, the
//! gyro output `k` (at the gyro's output rate `f_o`, period `h = 1/f_o`) is
//!
//! ```text
//! y_k = Q( sat( (1 + S) w + M w_o + b_0 + b_k + r_k + N sqrt(f_o) n_k ) )
//! b_k = exp(-h/T) b_(k-1) + s_GM sqrt(1 - exp(-2h/T)) g_k      Gauss-Markov, b_0 ~ N(0, s_GM^2)
//! r_k = r_(k-1) + K sqrt(h) u_k,  r = 0 before the first output rate random walk
//! ```
//!
//! with `n`, `g`, `u` independent standard normal sequences, each from its own
//! named stream ([`crate::noise`]), `S` the scale-factor error, `M` the cross-axis
//! sensitivity, `b_0` the constant bias, `sat` the clamp to `+-range` and `Q` the
//! rounding to a multiple of the resolution (mid-tread, so zero is a code).
//!
//! # Units and conversions (exact)
//!
//! - angle random walk `N`: `1 deg/sqrt(h) = (pi/180)/60 rad/s/sqrt(Hz)` (=
//!   `rad/sqrt(s)`); a datasheet noise density in `deg/s/sqrt(Hz)` is `N / 60` in
//!   `deg/sqrt(h)`, the usual reading (ARW = 60 x density);
//! - bias, bias instability: `1 deg/h = (pi/180)/3600 rad/s`;
//! - rate random walk `K`: `1 deg/h/sqrt(h) = (pi/180)/3600/60 rad/s/sqrt(s)`;
//! - ppm: `1e-6`.
//!
//! The white term's standard deviation at output rate `f_o` is `N sqrt(f_o)`: the
//! mean of `m` samples then has variance `N^2 f_o / m = N^2 / tau`, which is the
//! Allan variance `N^2 / tau` of IEEE 952 Annex C. As a spectrum this is a
//! two-sided density `N^2` over `|f| < f_o/2`, i.e. a one-sided density `2 N^2`:
//! a linear noise prediction through the loop must use the same convention.
//!
//! # Bias instability as a Gauss-Markov process
//!
//! IEEE 952 defines the bias instability `B` by a `1/f` rate spectrum, whose
//! Allan deviation is flat at `sqrt(2 ln 2 / pi) B = 0.664 B`. A first-order
//! Gauss-Markov process (variance `s^2`, correlation time `T`) has the closed-form
//! Allan variance (the exponentially correlated noise of IEEE 952 Annex C, with
//! its driving amplitude `q^2 = 2 s^2 / T`)
//!
//! ```text
//! AVAR(tau) = s^2 F(tau/T),  F(x) = (2/x) (1 - (3 - 4 e^-x + e^-2x) / (2x))
//! ```
//!
//! which rises as `tau^(1/2)`, peaks at `x* = 1.8926` with `sqrt(F(x*)) = 0.61736`,
//! and falls as `tau^(-1/2)`. We set `s = 0.664 B / 0.61736 = 1.0760 B`
//! ([`GM_SIGMA_PER_INSTABILITY`]) so the peak of its Allan deviation, the
//! process's best stand-in for the flat floor, equals `0.664 B` exactly, at
//! `tau = 1.89 T`: choose `T` so that this is where the datasheet's Allan curve
//! has its floor. The flat region of a true `1/f` process is wider than one GM
//! hump; the GM reproduces the floor's level and position, not its width.
//! The discretization above is exact for any `h` (no Euler error), and the
//! process starts stationary (a turn-on residual bias of standard deviation `s`).
//!
//! # Presets ([`GyroGrade`])
//!
//! Values typical of public datasheets of each class (typical, not worst-case,
//! figures). Terms a datasheet does not give are stated as such:
//!
//! | term | `consumer-mems` | `tactical-mems` | `fog` |
//! |---|---|---|---|
//! | family | TDK InvenSense ICM-20602 / MPU-6000 | Safran Sensonor STIM300 / ADI ADIS16495 | KVH DSP-1750/1760 / Emcore |
//! | ARW, deg/sqrt(h) | 0.24 (4 mdps/sqrt(Hz)) | 0.15 | 0.012 |
//! | bias instability, deg/h | 10 (1) | 0.5 | 0.05 |
//! | correlation time, s | 50 (floor near 100 s) | 300 (floor near 600 s) | 1000 (floor near 1900 s) |
//! | rate random walk | 0 (2) | 0 (2) | 0 (2) |
//! | constant bias | 0 (3) | 0 (3) | 0 (3) |
//! | scale-factor error, ppm | 10000 (+-1 %) | 500 | 50 |
//! | cross-axis, ppm | 20000 (+-2 %) | 1000 (1 mrad) | 1000 (4) |
//! | range, deg/s | 250 (the +-250 dps setting) | 400 | 490 |
//! | resolution | 1/131 deg/s (16 bit at 250 dps) | 0.22 deg/h (24 bit) | 0 (5) |
//!
//! (1) not on the consumer datasheets; 10 deg/h is the figure of the same-class
//! Xsens MTi-1 datasheet and of published Allan analyses of MPU-6000-class parts.
//! (2) not specified by these datasheets: set it from your own Allan analysis.
//! (3) a constant bias is what a power-up zero-rate calibration removes; the
//! residual is the Gauss-Markov term's random starting value (std `1.076 B`).
//! Set `bias_deg_per_hr` to study an uncalibrated gyro.
//! (4) a single-axis FOG has no cross-axis figure of its own; 1 mrad is the
//! mounting alignment we assume. (5) digital output far finer than the noise.
//! The output rate of every preset follows the control rate (all three classes
//! output at 1-8 kHz). The eq. (4) bandwidth is not part of a grade.

use core::f64::consts::PI;

use serde::{Deserialize, Serialize};

use crate::ParamError;
use crate::check::{finite, non_negative, positive};
use crate::noise::{NoiseSeed, NoiseStream, source};

/// `1 deg/sqrt(h)` in rad/s/sqrt(Hz).
pub const RAD_S_RT_HZ_PER_DEG_RT_HR: f64 = PI / 180.0 / 60.0;
/// `1 deg/h` in rad/s.
pub const RAD_S_PER_DEG_HR: f64 = PI / 180.0 / 3600.0;
/// `1 deg/h/sqrt(h)` in rad/s/sqrt(s).
pub const RAD_S_RT_S_PER_DEG_HR_RT_HR: f64 = PI / 180.0 / 3600.0 / 60.0;
/// `sqrt(2 ln 2 / pi)`: the Allan deviation floor of a `1/f` process per unit of
/// bias instability `B` (IEEE 952 Annex C).
pub const FLICKER_FLOOR_PER_INSTABILITY: f64 = 0.664_282_470_267_960_1;
/// `x* = tau / T` where a Gauss-Markov process's Allan deviation peaks.
pub const GM_PEAK_TAU_PER_CORRELATION_TIME: f64 = 1.892_617_797_645_221;
/// `sqrt(F(x*))`: the peak Allan deviation of a Gauss-Markov process per unit of
/// its standard deviation.
pub const GM_PEAK_ALLAN_PER_SIGMA: f64 = 0.617_364_283_144_441_3;
/// The Gauss-Markov standard deviation per unit of bias instability,
/// `0.664 / 0.61736 = 1.0760`, so the peak equals the flicker floor `0.664 B`.
pub const GM_SIGMA_PER_INSTABILITY: f64 = FLICKER_FLOOR_PER_INSTABILITY / GM_PEAK_ALLAN_PER_SIGMA;

/// The closed-form Allan variance of a Gauss-Markov process of unit variance at
/// `x = tau / T`: `F(x) = (2/x) (1 - (3 - 4 e^-x + e^-2x) / (2x))`.
pub fn gauss_markov_allan_variance(x: f64) -> f64 {
    if x < 1e-2 {
        gm_allan_series(x)
    } else {
        gm_allan_closed(x)
    }
}

/// The closed form of `F` (cancels badly as `x -> 0`: relative rounding error
/// about `1e-16 / x^2`).
fn gm_allan_closed(x: f64) -> f64 {
    (2.0 / x) * (1.0 - (3.0 - 4.0 * (-x).exp() + (-2.0 * x).exp()) / (2.0 * x))
}

/// Taylor series of `F`, `2x/3 - x^2/2 + 7x^3/30 - x^4/12`, for small `x`.
fn gm_allan_series(x: f64) -> f64 {
    x * (2.0 / 3.0 + x * (-0.5 + x * (7.0 / 30.0 - x / 12.0)))
}

/// A preset of the gyro error terms (see the module's table).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum GyroGrade {
    /// No error at all (the paper's gyro, eq. 4 only).
    #[default]
    Ideal,
    /// Consumer MEMS: TDK InvenSense ICM-20602 / MPU-6000 class.
    ConsumerMems,
    /// Tactical MEMS: Safran Sensonor STIM300 / ADI ADIS16495 class.
    TacticalMems,
    /// Fibre-optic gyro: KVH DSP-1750/1760 / Emcore class.
    Fog,
}

impl GyroGrade {
    /// Every grade, in order of increasing quality after `Ideal`.
    pub const ALL: [GyroGrade; 4] = [
        GyroGrade::Ideal,
        GyroGrade::ConsumerMems,
        GyroGrade::TacticalMems,
        GyroGrade::Fog,
    ];

    /// The name used in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            GyroGrade::Ideal => "ideal",
            GyroGrade::ConsumerMems => "consumer-mems",
            GyroGrade::TacticalMems => "tactical-mems",
            GyroGrade::Fog => "fog",
        }
    }

    /// The preset's error terms, in datasheet units (the module's table).
    pub fn preset(self) -> GyroErrorSpec {
        let ideal = GyroErrorSpec::IDEAL;
        match self {
            GyroGrade::Ideal => ideal,
            GyroGrade::ConsumerMems => GyroErrorSpec {
                angle_random_walk_deg_per_rt_hr: 0.24,
                bias_instability_deg_per_hr: 10.0,
                bias_correlation_time_s: 50.0,
                scale_factor_error_ppm: 10_000.0,
                cross_axis_sensitivity_ppm: 20_000.0,
                resolution_rad_s: (1.0 / 131.0) * PI / 180.0,
                range_rad_s: Some(250.0 * PI / 180.0),
                ..ideal
            },
            GyroGrade::TacticalMems => GyroErrorSpec {
                angle_random_walk_deg_per_rt_hr: 0.15,
                bias_instability_deg_per_hr: 0.5,
                bias_correlation_time_s: 300.0,
                scale_factor_error_ppm: 500.0,
                cross_axis_sensitivity_ppm: 1000.0,
                resolution_rad_s: 0.22 * RAD_S_PER_DEG_HR,
                range_rad_s: Some(400.0 * PI / 180.0),
                ..ideal
            },
            GyroGrade::Fog => GyroErrorSpec {
                angle_random_walk_deg_per_rt_hr: 0.012,
                bias_instability_deg_per_hr: 0.05,
                bias_correlation_time_s: 1000.0,
                scale_factor_error_ppm: 50.0,
                cross_axis_sensitivity_ppm: 1000.0,
                resolution_rad_s: 0.0,
                range_rad_s: Some(490.0 * PI / 180.0),
                ..ideal
            },
        }
    }
}

/// The resolved gyro error terms in datasheet units (a preset with the user's
/// fields over it, [`super::GyroParams::error_spec`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GyroErrorSpec {
    /// `N`, deg/sqrt(h).
    pub angle_random_walk_deg_per_rt_hr: f64,
    /// Constant bias, deg/h.
    pub bias_deg_per_hr: f64,
    /// `B`, deg/h.
    pub bias_instability_deg_per_hr: f64,
    /// Gauss-Markov correlation time `T`, s.
    pub bias_correlation_time_s: f64,
    /// `K`, deg/h/sqrt(h).
    pub rate_random_walk_deg_per_hr_per_rt_hr: f64,
    /// Scale-factor error, ppm.
    pub scale_factor_error_ppm: f64,
    /// Cross-axis sensitivity, ppm.
    pub cross_axis_sensitivity_ppm: f64,
    /// One LSB, rad/s (0: none).
    pub resolution_rad_s: f64,
    /// Saturation, rad/s (`None`: unlimited).
    pub range_rad_s: Option<f64>,
    /// Output rate, Hz (`None`: the control rate).
    pub output_rate_hz: Option<f64>,
}

impl GyroErrorSpec {
    /// No error. The correlation time, unused while the instability is 0, is the
    /// default for a user who sets an instability on the ideal grade: 100 s.
    pub const IDEAL: GyroErrorSpec = GyroErrorSpec {
        angle_random_walk_deg_per_rt_hr: 0.0,
        bias_deg_per_hr: 0.0,
        bias_instability_deg_per_hr: 0.0,
        bias_correlation_time_s: 100.0,
        rate_random_walk_deg_per_hr_per_rt_hr: 0.0,
        scale_factor_error_ppm: 0.0,
        cross_axis_sensitivity_ppm: 0.0,
        resolution_rad_s: 0.0,
        range_rad_s: None,
        output_rate_hz: None,
    };

    /// Checks every term; the error names the `[sensors.gyro]` field, its value
    /// and the allowed range.
    pub fn validate(&self) -> Result<(), ParamError> {
        non_negative(
            "angle_random_walk_deg_per_rt_hr",
            self.angle_random_walk_deg_per_rt_hr,
        )?;
        finite("bias_deg_per_hr", self.bias_deg_per_hr)?;
        non_negative(
            "bias_instability_deg_per_hr",
            self.bias_instability_deg_per_hr,
        )?;
        positive("bias_correlation_time_s", self.bias_correlation_time_s)?;
        non_negative(
            "rate_random_walk_deg_per_hr_per_rt_hr",
            self.rate_random_walk_deg_per_hr_per_rt_hr,
        )?;
        let sf = self.scale_factor_error_ppm;
        if !(sf.is_finite() && sf > -1e6) {
            return Err(ParamError::new(
                "scale_factor_error_ppm",
                sf,
                "a finite number > -1e6 (the gain 1 + 1e-6 s must stay positive)",
            ));
        }
        let m = self.cross_axis_sensitivity_ppm;
        if !(m.is_finite() && m.abs() < 1e6) {
            return Err(ParamError::new(
                "cross_axis_sensitivity_ppm",
                m,
                "a finite number with |m| < 1e6",
            ));
        }
        non_negative("resolution_rad_s", self.resolution_rad_s)?;
        if let Some(range) = self.range_rad_s {
            positive("range_rad_s", range)?;
            if self.resolution_rad_s > range {
                return Err(ParamError::new(
                    "resolution_rad_s",
                    self.resolution_rad_s,
                    format!("a resolution <= range_rad_s = {range} rad/s"),
                ));
            }
        }
        if let Some(rate) = self.output_rate_hz {
            positive("output_rate_hz", rate)?;
        }
        Ok(())
    }

    /// The terms in SI units (no validation: call [`validate`](Self::validate)).
    pub fn to_si(&self) -> GyroErrorTerms {
        GyroErrorTerms {
            white_noise_rad_s_per_rt_hz: self.angle_random_walk_deg_per_rt_hr
                * RAD_S_RT_HZ_PER_DEG_RT_HR,
            bias_rad_s: self.bias_deg_per_hr * RAD_S_PER_DEG_HR,
            bias_instability_rad_s: self.bias_instability_deg_per_hr * RAD_S_PER_DEG_HR,
            bias_correlation_time_s: self.bias_correlation_time_s,
            rate_random_walk_rad_s_per_rt_s: self.rate_random_walk_deg_per_hr_per_rt_hr
                * RAD_S_RT_S_PER_DEG_HR_RT_HR,
            scale_factor_error: self.scale_factor_error_ppm * 1e-6,
            cross_axis_sensitivity: self.cross_axis_sensitivity_ppm * 1e-6,
            resolution_rad_s: self.resolution_rad_s,
            range_rad_s: self.range_rad_s.unwrap_or(f64::INFINITY),
            output_rate_hz: self.output_rate_hz,
        }
    }
}

/// The gyro error terms in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GyroErrorTerms {
    /// `N`, rad/s/sqrt(Hz) (= rad/sqrt(s)).
    pub white_noise_rad_s_per_rt_hz: f64,
    /// Constant bias `b_0`, rad/s.
    pub bias_rad_s: f64,
    /// Bias instability `B`, rad/s.
    pub bias_instability_rad_s: f64,
    /// Gauss-Markov correlation time `T`, s.
    pub bias_correlation_time_s: f64,
    /// Rate random walk `K`, rad/s/sqrt(s).
    pub rate_random_walk_rad_s_per_rt_s: f64,
    /// Scale-factor error `S` (fraction).
    pub scale_factor_error: f64,
    /// Cross-axis sensitivity `M` (fraction).
    pub cross_axis_sensitivity: f64,
    /// One LSB, rad/s (0: none).
    pub resolution_rad_s: f64,
    /// Saturation, rad/s (`inf`: none).
    pub range_rad_s: f64,
    /// Output rate, Hz (`None`: the control rate).
    pub output_rate_hz: Option<f64>,
}

impl GyroErrorTerms {
    /// The Gauss-Markov standard deviation `s = 1.0760 B`, rad/s.
    pub fn gauss_markov_sigma_rad_s(&self) -> f64 {
        GM_SIGMA_PER_INSTABILITY * self.bias_instability_rad_s
    }
}

/// `x` clamped to `+-range`, rounded to a multiple of `lsb` (mid-tread; `lsb = 0`:
/// no rounding), and kept within the largest code `<= range`. NaN stays NaN.
#[inline]
pub fn saturate_quantize(x: f64, range: f64, lsb: f64) -> f64 {
    let x = x.clamp(-range, range);
    if lsb > 0.0 {
        let top = (range / lsb).floor();
        (x / lsb).round().clamp(-top, top) * lsb
    } else {
        x
    }
}

/// The noise components of one axis at its latest output, rad/s (for budgets and
/// tests; their sum with the bias, scale and cross-axis terms is the output
/// before saturation and quantization).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GyroNoise {
    /// The white term `N sqrt(f_o) n_k`.
    pub white_rad_s: f64,
    /// The Gauss-Markov bias `b_k`.
    pub bias_instability_rad_s: f64,
    /// The rate random walk `r_k`.
    pub rate_random_walk_rad_s: f64,
}

/// The random state of one axis: three independent streams and two processes.
#[derive(Debug, Clone, PartialEq)]
struct AxisNoise {
    white: NoiseStream,
    gauss_markov: NoiseStream,
    random_walk: NoiseStream,
    noise: GyroNoise,
}

/// The error model of the two gyros (azimuth, elevation), with its noise state.
///
/// Built once per run from the resolved terms, the control rate and the run's
/// seed; [`sample`](Self::sample) is then called once per control sample and
/// allocates nothing (`benches/sensor_noise.rs` measures it).
///
/// Output timing: gyro output `m` is taken at `t = m / f_o`; at control sample `k`
/// (`t_k = k / f_c`) the controller reads the latest output, `m = floor(k f_o / f_c)`
/// (sample and hold). A new output uses the true rate of the control sample that
/// reads it first, i.e. the rate at the first control instant at or after the
/// output instant (exact when the output instants fall on control instants, e.g.
/// 500 Hz read at 1 kHz). When `f_o > f_c` the outputs in between are not seen;
/// the noise processes still advance over them, exactly.
#[derive(Debug, Clone, PartialEq)]
pub struct GyroErrorModel {
    terms: GyroErrorTerms,
    axes: [AxisNoise; 2],
    output_rate_hz: f64,
    control_rate_hz: f64,
    step: Discrete,
    tick: u64,
    last_output: Option<u64>,
    held: [f64; 2],
}

/// The per-output-step constants of the noise processes.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Discrete {
    /// Output period `h`, s.
    h: f64,
    /// `N sqrt(f_o)`.
    white_std: f64,
    /// `s`, the Gauss-Markov standard deviation.
    gm_sigma: f64,
    /// `T`.
    correlation_time_s: f64,
    /// `exp(-h/T)`.
    gm_phi: f64,
    /// `s sqrt(1 - exp(-2h/T))`.
    gm_drive: f64,
    /// `K`.
    rrw: f64,
    /// `K sqrt(h)`.
    rw_drive: f64,
}

impl Discrete {
    /// The Gauss-Markov transition and drive over `steps` output periods. Out
    /// of line: inlined, the compiler evaluated its `exp` at every sample,
    /// for the one-period case too.
    #[cold]
    #[inline(never)]
    fn gauss_markov_over(&self, steps: u64) -> (f64, f64) {
        let span = steps as f64 * self.h / self.correlation_time_s;
        (
            (-span).exp(),
            self.gm_sigma * (-(-2.0 * span).exp_m1()).sqrt(),
        )
    }

    /// Advances one axis's processes by `steps` output periods and draws its white
    /// term (exact for any number of steps).
    #[inline]
    fn advance(&self, a: &mut AxisNoise, steps: u64) {
        if self.white_std > 0.0 {
            a.noise.white_rad_s = self.white_std * a.white.normal();
        }
        if steps == 0 {
            return;
        }
        if self.gm_sigma > 0.0 {
            let (phi, drive) = if steps == 1 {
                (self.gm_phi, self.gm_drive)
            } else {
                self.gauss_markov_over(steps)
            };
            a.noise.bias_instability_rad_s =
                phi * a.noise.bias_instability_rad_s + drive * a.gauss_markov.normal();
        }
        if self.rrw > 0.0 {
            let drive = if steps == 1 {
                self.rw_drive
            } else {
                self.rrw * (steps as f64 * self.h).sqrt()
            };
            a.noise.rate_random_walk_rad_s += drive * a.random_walk.normal();
        }
    }
}

impl GyroErrorModel {
    /// A model of `spec` read at `control_rate_hz`, its noise from `seed`
    /// (streams [`source::GYRO_WHITE`], [`source::GYRO_BIAS_INSTABILITY`],
    /// [`source::GYRO_RATE_RANDOM_WALK`]). Validates `spec` and the rate.
    pub fn new(
        spec: &GyroErrorSpec,
        control_rate_hz: f64,
        seed: NoiseSeed,
    ) -> Result<Self, ParamError> {
        spec.validate()?;
        positive("control_rate_hz", control_rate_hz)?;
        let terms = spec.to_si();
        let output_rate_hz = terms.output_rate_hz.unwrap_or(control_rate_hz);
        let h = 1.0 / output_rate_hz;
        let gm_sigma = terms.gauss_markov_sigma_rad_s();
        let gm_phi = (-h / terms.bias_correlation_time_s).exp();
        let axis = |i: usize| {
            let mut gauss_markov = seed.stream(source::GYRO_BIAS_INSTABILITY[i]);
            let start = if gm_sigma > 0.0 {
                gm_sigma * gauss_markov.normal()
            } else {
                0.0
            };
            AxisNoise {
                white: seed.stream(source::GYRO_WHITE[i]),
                gauss_markov,
                random_walk: seed.stream(source::GYRO_RATE_RANDOM_WALK[i]),
                noise: GyroNoise {
                    bias_instability_rad_s: start,
                    ..GyroNoise::default()
                },
            }
        };
        Ok(GyroErrorModel {
            terms,
            axes: [axis(0), axis(1)],
            output_rate_hz,
            control_rate_hz,
            step: Discrete {
                h,
                white_std: terms.white_noise_rad_s_per_rt_hz * output_rate_hz.sqrt(),
                gm_sigma,
                correlation_time_s: terms.bias_correlation_time_s,
                gm_phi,
                gm_drive: gm_sigma * (-(-2.0 * h / terms.bias_correlation_time_s).exp_m1()).sqrt(),
                rrw: terms.rate_random_walk_rad_s_per_rt_s,
                rw_drive: terms.rate_random_walk_rad_s_per_rt_s * h.sqrt(),
            },
            tick: 0,
            last_output: None,
            held: [0.0; 2],
        })
    }

    /// The gyro's output rate, Hz.
    pub fn output_rate_hz(&self) -> f64 {
        self.output_rate_hz
    }

    /// The terms in SI units.
    pub fn terms(&self) -> &GyroErrorTerms {
        &self.terms
    }

    /// The noise components of each axis at the latest output.
    pub fn noise(&self) -> [GyroNoise; 2] {
        [self.axes[0].noise, self.axes[1].noise]
    }

    /// The gyro readings at the next control sample, rad/s, from the true rates
    /// `[azimuth, elevation]` (the outputs of eq. 4 at this instant).
    #[inline]
    pub fn sample(&mut self, true_rates_rad_s: [f64; 2]) -> [f64; 2] {
        // (k f_o) / f_c: exact for integer rates (k f_o is an exact integer and the
        // division is correctly rounded), so commensurate rates land on integers.
        let m = if self.output_rate_hz == self.control_rate_hz {
            self.tick
        } else {
            (self.tick as f64 * self.output_rate_hz / self.control_rate_hz).floor() as u64
        };
        self.tick += 1;
        let steps = match self.last_output {
            Some(last) if last == m => return self.held,
            Some(last) => m - last,
            None => 0,
        };
        self.last_output = Some(m);
        for a in &mut self.axes {
            self.step.advance(a, steps);
        }
        let t = &self.terms;
        let gain = 1.0 + t.scale_factor_error;
        let [w0, w1] = true_rates_rad_s;
        let others = [w1, w0];
        for (i, a) in self.axes.iter().enumerate() {
            let w = [w0, w1][i];
            let n = &a.noise;
            let y = gain * w
                + t.cross_axis_sensitivity * others[i]
                + t.bias_rad_s
                + n.bias_instability_rad_s
                + n.rate_random_walk_rad_s
                + n.white_rad_s;
            self.held[i] = saturate_quantize(y, t.range_rad_s, t.resolution_rad_s);
        }
        self.held
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The peak of the closed-form GM Allan variance, found by golden-section search
    /// (independent of the constants above).
    #[test]
    fn gauss_markov_constants_are_the_peak_of_the_closed_form() {
        let (mut a, mut b) = (0.5, 5.0);
        let g = (5f64.sqrt() - 1.0) / 2.0;
        for _ in 0..200 {
            let c = b - g * (b - a);
            let d = a + g * (b - a);
            if gauss_markov_allan_variance(c) > gauss_markov_allan_variance(d) {
                b = d;
            } else {
                a = c;
            }
        }
        let x = 0.5 * (a + b);
        assert!((x - GM_PEAK_TAU_PER_CORRELATION_TIME).abs() < 1e-6, "{x}");
        let peak = gauss_markov_allan_variance(x).sqrt();
        assert!((peak - GM_PEAK_ALLAN_PER_SIGMA).abs() < 1e-12, "{peak}");
        let flicker = (2.0 * 2f64.ln() / PI).sqrt();
        assert!((flicker - FLICKER_FLOOR_PER_INSTABILITY).abs() < 1e-15);
        // The series branch joins the closed form where they switch (x = 0.01: the
        // series' truncation ~x^4/15 relative, the closed form's rounding ~1e-12).
        let (series, closed) = (gm_allan_series(1e-2), gm_allan_closed(1e-2));
        assert!((series - closed).abs() < 1e-8 * series, "{series} {closed}");
    }

    #[test]
    fn conversions_are_exact() {
        // 1 deg/sqrt(h) = 1 deg / sqrt(3600 s) = (pi/180)/60 rad/sqrt(s).
        assert_eq!(RAD_S_RT_HZ_PER_DEG_RT_HR, (PI / 180.0) / 3600f64.sqrt());
        let k = (PI / 180.0) / 3600.0 / 3600f64.sqrt();
        assert!((RAD_S_RT_S_PER_DEG_HR_RT_HR - k).abs() < 1e-24);
    }

    #[test]
    fn saturate_quantize_rounds_and_clamps() {
        assert_eq!(saturate_quantize(0.26, 10.0, 0.5), 0.5);
        assert_eq!(saturate_quantize(0.24, 10.0, 0.5), 0.0);
        assert_eq!(saturate_quantize(-0.26, 10.0, 0.5), -0.5);
        assert_eq!(saturate_quantize(12.0, 10.0, 0.5), 10.0);
        // A range that is not a multiple of the LSB saturates on the top code.
        assert_eq!(saturate_quantize(12.0, 10.2, 0.5), 10.0);
        assert_eq!(saturate_quantize(-3.0, 2.0, 0.0), -2.0);
        assert!(saturate_quantize(f64::NAN, 2.0, 0.1).is_nan());
    }
}
