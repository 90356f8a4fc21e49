//! Rate gyro, eq. (4): `G_g(s) = w_g^2 / (s^2 + 2 delta_g w_g s + w_g^2)` on the
//! axis's inertial rate.
//!
//! The gyro is a linear sensor that does not act back on the plant, so it is
//! advanced by its exact discretization rather than by the plant's integrator: over
//! a step of length `h` with the input varying linearly between its end values
//! (first-order hold), the update is exact. Its bandwidth therefore never limits the
//! plant step, and a constant input gives the analytic step response to rounding.
//!
//! Method: with the input `u(t) = u0 + m t`, the particular solution of
//! `y'' + 2 d w y' + w^2 y = w^2 u` is `y_p = u - 2 d m / w`; the deviation
//! `e = y - y_p` obeys the homogeneous equation, whose transition matrix has the
//! closed form below (`beta^2 = w^2 (1 - d^2)`, with `sin(beta h)/beta` continued
//! through `beta = 0` into `sinh` for the overdamped case).
//!
//! The sampled output of eq. (4) then goes through the IEEE Std 952 error model
//! ([`super::gyro_error`]): its parameters are the other fields of [`GyroParams`]
//! (`[sensors.gyro]` in a scenario), in datasheet units, each defaulting to the
//! preset of [`GyroParams::grade`] (`"ideal"`: no error at all).

use serde::{Deserialize, Serialize};

use super::gyro_error::{GyroErrorSpec, GyroGrade};
use crate::ParamError;
use crate::check::positive;

/// Parameters of eq. (4) and of the gyro error model (the same on both axes).
///
/// The error fields are optional: a field left out takes the value of the preset
/// [`grade`](Self::grade) (see [`GyroGrade`]); a field given overrides it.
/// [`GyroParams::error_spec`] resolves them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GyroParams {
    /// `w_g / 2 pi`: natural frequency, Hz.
    pub natural_frequency_hz: f64,
    /// `delta_g`: damping ratio.
    pub damping: f64,
    /// Preset of the error terms: `"ideal"` (default), `"consumer-mems"`,
    /// `"tactical-mems"` or `"fog"`.
    #[serde(default)]
    pub grade: GyroGrade,
    /// `N`: angle random walk (white rate noise), deg/sqrt(h); `>= 0`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle_random_walk_deg_per_rt_hr: Option<f64>,
    /// Constant bias, deg/h (either sign).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias_deg_per_hr: Option<f64>,
    /// `B`: bias instability (the Allan floor is `0.664 B`), deg/h; `>= 0`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias_instability_deg_per_hr: Option<f64>,
    /// Correlation time of the Gauss-Markov bias process, s; `> 0`. The Allan
    /// curve of the bias term peaks at `1.89` times this.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bias_correlation_time_s: Option<f64>,
    /// `K`: rate random walk, deg/h/sqrt(h); `>= 0`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate_random_walk_deg_per_hr_per_rt_hr: Option<f64>,
    /// Scale-factor error, ppm (the output is `(1 + 1e-6 s) w`); `> -1e6`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale_factor_error_ppm: Option<f64>,
    /// Sensitivity of each gyro to the other axis's rate, ppm (1000 ppm is 1 mrad
    /// of misalignment); `|m| < 1e6`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cross_axis_sensitivity_ppm: Option<f64>,
    /// Output resolution (one LSB), rad/s; 0: no quantization.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resolution_rad_s: Option<f64>,
    /// Measurement range (the output saturates at `+-range`), rad/s; `> 0`.
    /// Unset and `"ideal"`: unlimited.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range_rad_s: Option<f64>,
    /// Output data rate of the gyro, Hz, when it differs from the control rate
    /// (the controller reads the latest output: sample and hold); `> 0`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub output_rate_hz: Option<f64>,
}

impl Default for GyroParams {
    fn default() -> Self {
        GyroParams {
            natural_frequency_hz: 30.0,
            damping: 0.7,
            grade: GyroGrade::Ideal,
            angle_random_walk_deg_per_rt_hr: None,
            bias_deg_per_hr: None,
            bias_instability_deg_per_hr: None,
            bias_correlation_time_s: None,
            rate_random_walk_deg_per_hr_per_rt_hr: None,
            scale_factor_error_ppm: None,
            cross_axis_sensitivity_ppm: None,
            resolution_rad_s: None,
            range_rad_s: None,
            output_rate_hz: None,
        }
    }
}

impl GyroParams {
    /// `w_g`, rad/s.
    pub fn natural_frequency_rad_s(&self) -> f64 {
        core::f64::consts::TAU * self.natural_frequency_hz
    }

    /// The error terms in datasheet units: each field given here, else the
    /// preset of [`grade`](Self::grade).
    pub fn error_spec(&self) -> GyroErrorSpec {
        let p = self.grade.preset();
        GyroErrorSpec {
            angle_random_walk_deg_per_rt_hr: self
                .angle_random_walk_deg_per_rt_hr
                .unwrap_or(p.angle_random_walk_deg_per_rt_hr),
            bias_deg_per_hr: self.bias_deg_per_hr.unwrap_or(p.bias_deg_per_hr),
            bias_instability_deg_per_hr: self
                .bias_instability_deg_per_hr
                .unwrap_or(p.bias_instability_deg_per_hr),
            bias_correlation_time_s: self
                .bias_correlation_time_s
                .unwrap_or(p.bias_correlation_time_s),
            rate_random_walk_deg_per_hr_per_rt_hr: self
                .rate_random_walk_deg_per_hr_per_rt_hr
                .unwrap_or(p.rate_random_walk_deg_per_hr_per_rt_hr),
            scale_factor_error_ppm: self
                .scale_factor_error_ppm
                .unwrap_or(p.scale_factor_error_ppm),
            cross_axis_sensitivity_ppm: self
                .cross_axis_sensitivity_ppm
                .unwrap_or(p.cross_axis_sensitivity_ppm),
            resolution_rad_s: self.resolution_rad_s.unwrap_or(p.resolution_rad_s),
            range_rad_s: self.range_rad_s.or(p.range_rad_s),
            output_rate_hz: self.output_rate_hz.or(p.output_rate_hz),
        }
    }

    /// Checks the parameters: eq. (4) and the resolved error terms
    /// ([`GyroErrorSpec::validate`]).
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("natural_frequency_hz", self.natural_frequency_hz)?;
        positive("damping", self.damping)?;
        self.error_spec().validate()
    }
}

/// The exact transition over one step of length `h`, precomputed once per step length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GyroStep {
    phi: [[f64; 2]; 2],
    offset_s: f64,
    /// `2 / w_g^2`, s^2 (the lag of a parabolic input's particular solution).
    lag2_s2: f64,
    step_s: f64,
}

impl GyroStep {
    /// Precomputes the transition of `params` over `step_s` seconds (`> 0`).
    pub fn new(params: &GyroParams, step_s: f64) -> Self {
        let w = params.natural_frequency_rad_s();
        let d = params.damping;
        let sigma = d * w;
        let beta2 = w * w * (1.0 - d * d);
        let h = step_s;
        // s = sin(beta h)/beta and c = cos(beta h), continued analytically in beta^2.
        let x2 = beta2 * h * h;
        let (s, c) = if x2.abs() < 1e-4 {
            // Series in x2 = (beta h)^2: accurate to ~1e-17 relative here.
            let s = h * (1.0 - x2 / 6.0 + x2 * x2 / 120.0 - x2 * x2 * x2 / 5040.0);
            let c = 1.0 - x2 / 2.0 + x2 * x2 / 24.0 - x2 * x2 * x2 / 720.0;
            (s, c)
        } else if beta2 > 0.0 {
            let b = beta2.sqrt();
            ((b * h).sin() / b, (b * h).cos())
        } else {
            let b = (-beta2).sqrt();
            ((b * h).sinh() / b, (b * h).cosh())
        };
        let e = (-sigma * h).exp();
        GyroStep {
            phi: [
                [e * (c + sigma * s), e * s],
                [-w * w * e * s, e * (c - sigma * s)],
            ],
            offset_s: 2.0 * d / w,
            lag2_s2: 2.0 / (w * w),
            step_s: h,
        }
    }

    /// The step length, s.
    pub fn step_s(&self) -> f64 {
        self.step_s
    }
}

/// The state of one gyro: its output (the measured rate) and the output's derivative.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GyroState {
    /// Gyro output, rad/s.
    pub rate_rad_s: f64,
    /// Time derivative of the output, rad/s^2.
    pub rate_dot_rad_s2: f64,
}

impl GyroState {
    /// A gyro settled at a constant input (its DC gain is 1).
    pub fn settled(input_rad_s: f64) -> Self {
        GyroState {
            rate_rad_s: input_rad_s,
            rate_dot_rad_s2: 0.0,
        }
    }

    /// Advances over one step with the input going linearly from `u0` to `u1`, exactly.
    #[inline]
    pub fn advance(&mut self, step: &GyroStep, u0: f64, u1: f64) {
        let m = (u1 - u0) / step.step_s;
        let e0 = self.rate_rad_s - (u0 - step.offset_s * m);
        let ed0 = self.rate_dot_rad_s2 - m;
        let p = &step.phi;
        let e1 = p[0][0] * e0 + p[0][1] * ed0;
        let ed1 = p[1][0] * e0 + p[1][1] * ed0;
        self.rate_rad_s = e1 + u1 - step.offset_s * m;
        self.rate_dot_rad_s2 = ed1 + m;
    }

    /// Advances over one step with the input the parabola through `u0`, `u_mid`
    /// and `u1` at the step's start, middle and end, exactly.
    ///
    /// With `u(t) = u0 + m t + c t^2` the output of eq. (4),
    /// `g'' + 2 d w g' + w^2 g = w^2 u`, has the particular solution
    /// `g_p = p0 + p1 t + c t^2`, `p1 = m - 4 d c / w`, `p0 = u0 - 2 c / w^2 - 2 d p1 / w`;
    /// the rest, `g - g_p`, decays by the step's exact transition. A second-order
    /// hold: its error is that of the parabola, third order in the step where the
    /// input is smooth (the first-order hold of [`GyroState::advance`] is second order).
    #[inline]
    pub fn advance_quadratic(&mut self, step: &GyroStep, u0: f64, u_mid: f64, u1: f64) {
        let h = step.step_s;
        let c = 2.0 * (u1 - 2.0 * u_mid + u0) / (h * h);
        let m = (u1 - u0) / h - c * h;
        let p1 = m - 2.0 * step.offset_s * c;
        let p0 = u0 - step.lag2_s2 * c - step.offset_s * p1;
        let e0 = self.rate_rad_s - p0;
        let ed0 = self.rate_dot_rad_s2 - p1;
        let p = &step.phi;
        let e1 = p[0][0] * e0 + p[0][1] * ed0;
        let ed1 = p[1][0] * e0 + p[1][1] * ed0;
        self.rate_rad_s = e1 + p0 + (p1 + c * h) * h;
        self.rate_dot_rad_s2 = ed1 + p1 + 2.0 * c * h;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The textbook unit-step response of eq. (4), written independently of the update.
    fn analytic_step(w: f64, d: f64, t: f64) -> f64 {
        if d < 1.0 {
            let wd = w * (1.0 - d * d).sqrt();
            1.0 - (-d * w * t).exp() * ((wd * t).cos() + d * w / wd * (wd * t).sin())
        } else if d == 1.0 {
            1.0 - (-w * t).exp() * (1.0 + w * t)
        } else {
            let r = (d * d - 1.0).sqrt();
            let (p1, p2) = (-w * (d - r), -w * (d + r));
            1.0 + (p2 * (p1 * t).exp() - p1 * (p2 * t).exp()) / (p1 - p2)
        }
    }

    #[test]
    fn step_response_is_the_analytic_second_order_response() {
        for d in [0.2, 0.7, 1.0, 1.0 + 1e-9, 2.5] {
            let p = GyroParams {
                natural_frequency_hz: 30.0,
                damping: d,
                ..GyroParams::default()
            };
            let w = p.natural_frequency_rad_s();
            let step = GyroStep::new(&p, 1e-3);
            let mut g = GyroState::default();
            let mut worst: f64 = 0.0;
            for k in 1..=3000 {
                g.advance(&step, 1.0, 1.0);
                let t = k as f64 * 1e-3;
                worst = worst.max((g.rate_rad_s - analytic_step(w, d, t)).abs());
            }
            assert!(worst < 1e-9, "damping {d}: worst error {worst:e}");
            // DC gain 1.
            assert!(
                (g.rate_rad_s - 1.0).abs() < 1e-9,
                "damping {d}: final {}",
                g.rate_rad_s
            );
        }
    }

    /// The gyro's ODE (4), `y'' = w^2 (u - y) - 2 d w y'`, by classical RK4 in `n`
    /// steps from rest at `u(0)`: the independent reference of the hold tests.
    fn reference_rk4(p: &GyroParams, u: &dyn Fn(f64) -> f64, t_end: f64, n: u32) -> [f64; 2] {
        let (w, d) = (p.natural_frequency_rad_s(), p.damping);
        let f = |t: f64, y: [f64; 2]| [y[1], w * w * (u(t) - y[0]) - 2.0 * d * w * y[1]];
        let h = t_end / f64::from(n);
        let mut y = [u(0.0), 0.0];
        for k in 0..n {
            let t = f64::from(k) * h;
            let k1 = f(t, y);
            let k2 = f(
                t + h / 2.0,
                [y[0] + h / 2.0 * k1[0], y[1] + h / 2.0 * k1[1]],
            );
            let k3 = f(
                t + h / 2.0,
                [y[0] + h / 2.0 * k2[0], y[1] + h / 2.0 * k2[1]],
            );
            let k4 = f(t + h, [y[0] + h * k3[0], y[1] + h * k3[1]]);
            for i in 0..2 {
                y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        y
    }

    /// A parabolic input is followed exactly by the second-order hold, and a
    /// smooth input (a sine) with an error falling at third order as the step
    /// halves (the first-order hold: second order): against a fine RK4
    /// integration of the ODE (an independent method).
    #[test]
    fn quadratic_hold_is_exact_for_parabolas_and_third_order_for_sines() {
        let p = GyroParams::default();
        let fine = |u: &dyn Fn(f64) -> f64, t_end: f64| reference_rk4(&p, u, t_end, 400_000)[0];
        let held = |u: &dyn Fn(f64) -> f64, t_end: f64, n: u32, quadratic: bool| {
            let h = t_end / f64::from(n);
            let step = GyroStep::new(&p, h);
            let mut g = GyroState::settled(u(0.0));
            for k in 0..n {
                let t0 = f64::from(k) * h;
                if quadratic {
                    g.advance_quadratic(&step, u(t0), u(t0 + h / 2.0), u(t0 + h));
                } else {
                    g.advance(&step, u(t0), u(t0 + h));
                }
            }
            g.rate_rad_s
        };
        let parabola = |t: f64| 0.2 - 0.5 * t + 3.0 * t * t;
        let want = fine(&parabola, 0.2);
        let got = held(&parabola, 0.2, 50, true);
        assert!((got - want).abs() < 1e-10, "{got} vs {want}");
        let sine = |t: f64| (60.0 * t).sin();
        let want = fine(&sine, 0.2);
        let errs = |q: bool| [25, 50, 100].map(|n| (held(&sine, 0.2, n, q) - want).abs());
        let (e2, e1) = (errs(true), errs(false));
        for k in 0..2 {
            let order2 = (e2[k] / e2[k + 1]).log2();
            let order1 = (e1[k] / e1[k + 1]).log2();
            assert!(order2 > 2.7, "quadratic hold order {order2} ({e2:?})");
            assert!(
                (1.7..2.3).contains(&order1),
                "linear hold order {order1} ({e1:?})"
            );
        }
    }

    /// A ramp input is followed exactly by the first-order-hold update: compare with a
    /// fine RK4 integration of the ODE (an independent method).
    #[test]
    fn ramp_input_matches_fine_rk4() {
        let p = GyroParams::default();
        let slope = 0.37;
        let y = reference_rk4(&p, &|t| slope * t, 0.2, 200_000);
        let step = GyroStep::new(&p, 2e-3);
        let mut g = GyroState::default();
        for k in 0..100 {
            let t0 = k as f64 * 2e-3;
            g.advance(&step, slope * t0, slope * (t0 + 2e-3));
        }
        assert!(
            (g.rate_rad_s - y[0]).abs() < 1e-10,
            "{} vs {}",
            g.rate_rad_s,
            y[0]
        );
        assert!((g.rate_dot_rad_s2 - y[1]).abs() < 1e-8);
    }
}
