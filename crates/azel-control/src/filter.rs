//! Linear filters of the loops: biquad notch, second-order low-pass and lead-lag,
//! discretized by the bilinear (Tustin) transform with frequency prewarping, run
//! in direct form II transposed.
//!
//! # Continuous prototypes
//!
//! ```text
//! notch     H(s) = (s^2 + 2 zeta_z w0 s + w0^2) / (s^2 + 2 zeta_p w0 s + w0^2)
//!           zeta_p = width_hz / (2 centre_hz),  zeta_z = zeta_p 10^(-depth_db/20)
//! low-pass  H(s) = w0^2 / (s^2 + 2 zeta w0 s + w0^2)
//! lead-lag  H(s) = (s/w_z + 1) / (s/w_p + 1)
//! ```
//!
//! The notch's gain at `w0` is `zeta_z / zeta_p`, i.e. `-depth_db`; its width is
//! the -3 dB bandwidth `2 zeta_p w0` of the infinitely deep notch (Hz in the
//! field). All three have unit gain at DC; the notch and the lead-lag (at
//! `w_p/w_z`) also far above their frequencies.
//!
//! # Discretization
//!
//! `s = K (z - 1)/(z + 1)` with `K = w_w / tan(w_w T / 2)`: the discrete response at
//! the prewarp frequency `w_w` equals the continuous one at `w_w` exactly
//! (bilinear with prewarping). The prewarp frequency is the notch's centre, the
//! low-pass's cut-off and the lead-lag's geometric mean `sqrt(w_z w_p)` (its
//! point of largest phase); so the notch's discrete attenuation at its centre is
//! its design depth exactly, and its gain is exactly 1 at DC and at Nyquist. Every
//! frequency must lie below Nyquist (`0.5 / T`).
//!
//! # Run time
//!
//! [`Biquad::step`] is five multiplications and four additions, no heap, no
//! branch on the data; a non-finite input is replaced by 0 and a state that
//! overflows is reset (the platform's fallback holds non-finite measurements
//! before they get here). [`Biquad::settle`] sets the state to the steady state
//! of a constant input (unit DC gain: the output equals the input), so a filter
//! switched in on a running loop does not kick.

use crate::error::{ConfigError, positive};
use crate::num::{lit, tame};
use num_traits::Float;

/// The most stages of one [`FilterChain`].
pub const MAX_STAGES: usize = 3;

/// A filter's design, in the units of the field names.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)
)]
pub enum FilterKind<T> {
    /// Biquad notch: centre, depth (attenuation at the centre, > 0 dB) and
    /// -3 dB width of the pole pair, Hz.
    Notch {
        /// `f0`, Hz; `0 < f0 < 0.5 / T`.
        centre_hz: T,
        /// Attenuation at the centre, dB; `> 0`.
        depth_db: T,
        /// `2 zeta_p f0`, Hz; `> 0`.
        width_hz: T,
    },
    /// Second-order low-pass of unit DC gain.
    LowPass {
        /// `f0`, Hz; `0 < f0 < 0.5 / T`.
        cutoff_hz: T,
        /// `zeta`; `> 0` (0.707: Butterworth).
        damping: T,
    },
    /// First-order lead (`zero_hz < pole_hz`) or lag (`zero_hz > pole_hz`) of
    /// unit DC gain.
    LeadLag {
        /// `f_z`, Hz; `0 < f_z < 0.5 / T`.
        zero_hz: T,
        /// `f_p`, Hz; `0 < f_p < 0.5 / T`.
        pole_hz: T,
    },
}

/// Coefficients of `H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BiquadCoeffs<T> {
    /// Numerator `[b0, b1, b2]`.
    pub b: [T; 3],
    /// Denominator `[a1, a2]` (`a0 = 1`).
    pub a: [T; 2],
}

impl<T: Float> BiquadCoeffs<T> {
    /// The pass-through `H(z) = 1`.
    pub fn identity() -> Self {
        BiquadCoeffs {
            b: [T::one(), T::zero(), T::zero()],
            a: [T::zero(), T::zero()],
        }
    }

    /// The bilinear transform, prewarped at `prewarp_rad_s`, of the continuous
    /// `(n2 s^2 + n1 s + n0) / (d2 s^2 + d1 s + d0)`.
    fn bilinear(num: [T; 3], den: [T; 3], prewarp_rad_s: T, sample_time_s: T) -> Self {
        let two = lit::<T>(2.0);
        let k = prewarp_rad_s / (prewarp_rad_s * sample_time_s / two).tan();
        let k2 = k * k;
        let map = |[c2, c1, c0]: [T; 3]| {
            [
                c2 * k2 + c1 * k + c0,
                two * (c0 - c2 * k2),
                c2 * k2 - c1 * k + c0,
            ]
        };
        let n = map(num);
        let d = map(den);
        BiquadCoeffs {
            b: [n[0] / d[0], n[1] / d[0], n[2] / d[0]],
            a: [d[1] / d[0], d[2] / d[0]],
        }
    }

    /// Designs `kind` for sample time `sample_time_s` (module docs). Errors name
    /// the field (`centre_hz`, ...) and the allowed range.
    pub fn design(kind: &FilterKind<T>, sample_time_s: T) -> Result<Self, ConfigError> {
        let ts = positive(sample_time_s, "sample_time_s")?;
        let nyquist = lit::<T>(0.5) / ts;
        let below_nyquist = |f: T, name: &'static str| {
            if f.is_finite() && f > T::zero() && f < nyquist {
                Ok(f)
            } else {
                Err(ConfigError::new(
                    name,
                    "finite, > 0 and below the Nyquist frequency 0.5 / sample_time_s",
                ))
            }
        };
        let tau = lit::<T>(core::f64::consts::TAU);
        let one = T::one();
        let zero = T::zero();
        let two = lit::<T>(2.0);
        Ok(match *kind {
            FilterKind::Notch {
                centre_hz,
                depth_db,
                width_hz,
            } => {
                let f0 = below_nyquist(centre_hz, "centre_hz")?;
                let depth = positive(depth_db, "depth_db")?;
                let width = positive(width_hz, "width_hz")?;
                let w0 = tau * f0;
                let zp = width / (two * f0);
                let zz = zp * lit::<T>(10.0).powf(-depth / lit(20.0));
                Self::bilinear(
                    [one, two * zz * w0, w0 * w0],
                    [one, two * zp * w0, w0 * w0],
                    w0,
                    ts,
                )
            }
            FilterKind::LowPass { cutoff_hz, damping } => {
                let f0 = below_nyquist(cutoff_hz, "cutoff_hz")?;
                let z = positive(damping, "damping")?;
                let w0 = tau * f0;
                Self::bilinear([zero, zero, w0 * w0], [one, two * z * w0, w0 * w0], w0, ts)
            }
            FilterKind::LeadLag { zero_hz, pole_hz } => {
                let fz = below_nyquist(zero_hz, "zero_hz")?;
                let fp = below_nyquist(pole_hz, "pole_hz")?;
                let (wz, wp) = (tau * fz, tau * fp);
                Self::bilinear(
                    [zero, one / wz, one],
                    [zero, one / wp, one],
                    (wz * wp).sqrt(),
                    ts,
                )
            }
        })
    }

    /// The response at `z = e^{j theta}` (`theta = w T`, rad) as `(re, im)`.
    pub fn response(&self, theta_rad: T) -> (T, T) {
        let (s1, c1) = theta_rad.sin_cos();
        let (s2, c2) = (theta_rad + theta_rad).sin_cos();
        // e^{-j theta} = c1 - j s1.
        let nr = self.b[0] + self.b[1] * c1 + self.b[2] * c2;
        let ni = -(self.b[1] * s1 + self.b[2] * s2);
        let dr = T::one() + self.a[0] * c1 + self.a[1] * c2;
        let di = -(self.a[0] * s1 + self.a[1] * s2);
        let d = dr * dr + di * di;
        ((nr * dr + ni * di) / d, (ni * dr - nr * di) / d)
    }

    /// The gain `|H(e^{j w T})|` at `frequency_hz` for sample time `sample_time_s`.
    pub fn gain(&self, frequency_hz: T, sample_time_s: T) -> T {
        let (re, im) =
            self.response(lit::<T>(core::f64::consts::TAU) * frequency_hz * sample_time_s);
        re.hypot(im)
    }
}

/// One biquad section with its state (direct form II transposed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Biquad<T> {
    coeffs: BiquadCoeffs<T>,
    s: [T; 2],
}

impl<T: Float> Biquad<T> {
    /// A section at rest with the given coefficients.
    pub fn new(coeffs: BiquadCoeffs<T>) -> Self {
        Biquad {
            coeffs,
            s: [T::zero(); 2],
        }
    }

    /// The coefficients.
    pub fn coeffs(&self) -> &BiquadCoeffs<T> {
        &self.coeffs
    }

    /// One sample.
    #[inline]
    pub fn step(&mut self, x: T) -> T {
        let x = tame(x);
        let c = &self.coeffs;
        let y = c.b[0] * x + self.s[0];
        if !y.is_finite() {
            // Overflow: start again from the input's steady state.
            self.settle(x);
            return x;
        }
        self.s[0] = c.b[1] * x - c.a[0] * y + self.s[1];
        self.s[1] = c.b[2] * x - c.a[1] * y;
        y
    }

    /// Sets the state to the steady state of the constant input `x` (whose
    /// output is `g x`, `g` the DC gain, 1 for every [`FilterKind`]).
    pub fn settle(&mut self, x: T) {
        let c = &self.coeffs;
        let g = (c.b[0] + c.b[1] + c.b[2]) / (T::one() + c.a[0] + c.a[1]);
        let y = tame(g * tame(x));
        self.s[1] = c.b[2] * x - c.a[1] * y;
        self.s[0] = c.b[1] * x - c.a[0] * y + self.s[1];
    }

    /// Back to rest.
    pub fn reset(&mut self) {
        self.s = [T::zero(); 2];
    }
}

/// Up to [`MAX_STAGES`] filters in series, as a configuration: `None` stages
/// pass the signal through. With the `serde` feature it reads and writes as a
/// list of the present stages (`[]` for none; formats such as TOML have no
/// "none" to write).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilterChainConfig<T> {
    /// The stages, applied in order.
    pub stages: [Option<FilterKind<T>>; MAX_STAGES],
}

#[cfg(feature = "serde")]
impl<T: serde::Serialize> serde::Serialize for FilterChainConfig<T> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeSeq;
        let n = self.stages.iter().flatten().count();
        let mut seq = serializer.serialize_seq(Some(n))?;
        for k in self.stages.iter().flatten() {
            seq.serialize_element(k)?;
        }
        seq.end()
    }
}

#[cfg(feature = "serde")]
impl<'de, T: serde::Deserialize<'de>> serde::Deserialize<'de> for FilterChainConfig<T> {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Stages<T>(core::marker::PhantomData<T>);
        impl<'de, T: serde::Deserialize<'de>> serde::de::Visitor<'de> for Stages<T> {
            type Value = FilterChainConfig<T>;
            fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                write!(f, "a list of at most {MAX_STAGES} filters")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<Self::Value, A::Error> {
                let mut out = FilterChainConfig::default();
                for slot in out.stages.iter_mut() {
                    match seq.next_element()? {
                        Some(k) => *slot = Some(k),
                        None => return Ok(out),
                    }
                }
                if seq.next_element::<serde::de::IgnoredAny>()?.is_some() {
                    return Err(serde::de::Error::invalid_length(MAX_STAGES + 1, &self));
                }
                Ok(out)
            }
        }
        deserializer.deserialize_seq(Stages(core::marker::PhantomData))
    }
}

impl<T> Default for FilterChainConfig<T> {
    fn default() -> Self {
        FilterChainConfig {
            stages: [None, None, None],
        }
    }
}

impl<T: Float> FilterChainConfig<T> {
    /// Whether every stage passes the signal through.
    pub fn is_empty(&self) -> bool {
        self.stages.iter().all(Option::is_none)
    }

    /// The product of the stages' responses at `z = e^{j theta}` as `(re, im)`.
    ///
    /// # Errors
    /// As [`BiquadCoeffs::design`].
    pub fn response(&self, theta_rad: T, sample_time_s: T) -> Result<(T, T), ConfigError> {
        let mut out = (T::one(), T::zero());
        for k in self.stages.iter().flatten() {
            let (r, i) = BiquadCoeffs::design(k, sample_time_s)?.response(theta_rad);
            out = (out.0 * r - out.1 * i, out.0 * i + out.1 * r);
        }
        Ok(out)
    }
}

/// A chain of biquads with its state (built from a [`FilterChainConfig`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilterChain<T> {
    stages: [Biquad<T>; MAX_STAGES],
    len: usize,
}

impl<T: Float> FilterChain<T> {
    /// Designs every stage for `sample_time_s`.
    ///
    /// # Errors
    /// As [`BiquadCoeffs::design`], naming the stage's field.
    pub fn new(config: &FilterChainConfig<T>, sample_time_s: T) -> Result<Self, ConfigError> {
        let mut stages = [Biquad::new(BiquadCoeffs::identity()); MAX_STAGES];
        let mut len = 0;
        // Iterators, not indexing: no bounds check to panic on.
        for (stage, kind) in stages.iter_mut().zip(config.stages.iter().flatten()) {
            *stage = Biquad::new(BiquadCoeffs::design(kind, sample_time_s)?);
            len += 1;
        }
        Ok(FilterChain { stages, len })
    }

    /// Whether the chain has no stage.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// One sample through every stage.
    #[inline]
    pub fn step(&mut self, x: T) -> T {
        let mut y = x;
        for s in self.stages.iter_mut().take(self.len) {
            y = s.step(y);
        }
        y
    }

    /// Every stage at the steady state of the constant input `x` (unit DC gain).
    pub fn settle(&mut self, x: T) {
        for s in self.stages.iter_mut().take(self.len) {
            s.settle(x);
        }
    }

    /// Every stage back to rest.
    pub fn reset(&mut self) {
        for s in self.stages.iter_mut().take(self.len) {
            s.reset();
        }
    }
}

/// The filters of the platform: per axis `[azimuth, elevation]`, a chain on the
/// gyro signal (before the controller reads it) and a chain on the controller's
/// output (in the rate loop, before the amplifier limit).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound(
        serialize = "T: serde::Serialize + num_traits::Float",
        deserialize = "T: serde::Deserialize<'de> + num_traits::Float"
    ))
)]
pub struct PlatformFilters<T> {
    /// On each axis's gyro rate.
    pub gyro: [FilterChainConfig<T>; 2],
    /// On each axis's command.
    pub command: [FilterChainConfig<T>; 2],
}

impl<T> Default for PlatformFilters<T> {
    fn default() -> Self {
        PlatformFilters {
            gyro: [FilterChainConfig::default(), FilterChainConfig::default()],
            command: [FilterChainConfig::default(), FilterChainConfig::default()],
        }
    }
}
