//! The speed-dependent integral gain of the outer inertial loop in the
//! small-reference region (Section 3.2, Fig. 7): a table of
//! `(speed_rad_s, ki_per_s)` points, interpolated piecewise-linearly and clamped
//! at the ends, so `ki(|q_dot|)` is continuous in the axis speed.
//!
//! Fixed capacity of [`MAX_KI_POINTS`] points, no heap. With the `serde`
//! feature the table (de)serializes as a plain list of
//! `{ speed_rad_s, ki_per_s }` points, validated on the way in.

use crate::error::{ConfigError, non_negative};
use num_traits::Float;

/// Capacity of a [`KiSchedule`].
pub const MAX_KI_POINTS: usize = 8;

/// One point of the Fig. 7 table.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct KiPoint<T> {
    /// Axis speed `|q_dot|` (rad/s, from the tachometer), `>= 0`.
    pub speed_rad_s: T,
    /// Outer-loop integral gain at that speed (1/s), `>= 0`.
    pub ki_per_s: T,
}

/// Piecewise-linear `ki(speed)` table (Fig. 7): 1..=8 points, speeds strictly
/// increasing and `>= 0`, gains `>= 0`. Below the first speed the first gain
/// holds; above the last, the last.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KiSchedule<T> {
    points: [KiPoint<T>; MAX_KI_POINTS],
    len: usize,
}

impl<T: Float> KiSchedule<T> {
    /// Builds a table from `(speed_rad_s, ki_per_s)` pairs.
    ///
    /// Errors (`parameter` in brackets): empty or more than 8 points
    /// (`ki_schedule`), a speed that is negative or not finite
    /// (`ki_schedule.speed_rad_s`), speeds not strictly increasing
    /// (`ki_schedule.speed_rad_s`), a gain negative or not finite
    /// (`ki_schedule.ki_per_s`).
    pub fn from_points(points: &[(T, T)]) -> Result<Self, ConfigError> {
        if points.is_empty() || points.len() > MAX_KI_POINTS {
            return Err(ConfigError::new("ki_schedule", "a list of 1 to 8 points"));
        }
        let zero = KiPoint {
            speed_rad_s: T::zero(),
            ki_per_s: T::zero(),
        };
        let mut table = [zero; MAX_KI_POINTS];
        for (i, &(speed, ki)) in points.iter().enumerate() {
            non_negative(speed, "ki_schedule.speed_rad_s")?;
            non_negative(ki, "ki_schedule.ki_per_s")?;
            if i > 0 && speed <= table[i - 1].speed_rad_s {
                return Err(ConfigError::new(
                    "ki_schedule.speed_rad_s",
                    "strictly increasing from point to point",
                ));
            }
            table[i] = KiPoint {
                speed_rad_s: speed,
                ki_per_s: ki,
            };
        }
        Ok(Self {
            points: table,
            len: points.len(),
        })
    }

    /// A table with one point: a constant gain.
    pub fn constant(ki_per_s: T) -> Result<Self, ConfigError> {
        Self::from_points(&[(T::zero(), ki_per_s)])
    }

    /// The points, in increasing speed.
    pub fn points(&self) -> &[KiPoint<T>] {
        &self.points[..self.len.min(MAX_KI_POINTS)]
    }

    /// The largest gain in the table (1/s).
    pub fn max_ki(&self) -> T {
        self.points()
            .iter()
            .fold(T::zero(), |m, p| m.max(p.ki_per_s))
    }

    /// `ki` at axis speed `speed_rad_s` (its magnitude is used): linear between
    /// points, clamped at the ends. NaN gives the first gain.
    #[inline]
    pub fn ki_at(&self, speed_rad_s: T) -> T {
        let pts = self.points();
        let s = speed_rad_s.abs();
        let (first, last) = match (pts.first(), pts.last()) {
            (Some(f), Some(l)) => (f, l),
            _ => return T::zero(),
        };
        if s.is_nan() || s <= first.speed_rad_s {
            return first.ki_per_s;
        }
        if s >= last.speed_rad_s {
            return last.ki_per_s;
        }
        for w in pts.windows(2) {
            let (a, b) = (w[0], w[1]);
            if s < b.speed_rad_s {
                let frac = (s - a.speed_rad_s) / (b.speed_rad_s - a.speed_rad_s);
                return a.ki_per_s + (b.ki_per_s - a.ki_per_s) * frac;
            }
        }
        last.ki_per_s
    }
}

#[cfg(feature = "serde")]
mod serde_impl {
    use super::{KiPoint, KiSchedule, MAX_KI_POINTS};
    use core::fmt;
    use core::marker::PhantomData;
    use num_traits::Float;
    use serde::de::{self, SeqAccess, Visitor};
    use serde::ser::SerializeSeq;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    impl<T: Float + Serialize> Serialize for KiSchedule<T> {
        fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
            let mut seq = serializer.serialize_seq(Some(self.points().len()))?;
            for p in self.points() {
                seq.serialize_element(p)?;
            }
            seq.end()
        }
    }

    struct ScheduleVisitor<T>(PhantomData<T>);

    impl<'de, T: Float + Deserialize<'de>> Visitor<'de> for ScheduleVisitor<T> {
        type Value = KiSchedule<T>;

        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str("a list of 1 to 8 { speed_rad_s, ki_per_s } points")
        }

        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
            let mut pairs = [(T::zero(), T::zero()); MAX_KI_POINTS];
            let mut len = 0;
            while let Some(p) = seq.next_element::<KiPoint<T>>()? {
                if len == MAX_KI_POINTS {
                    return Err(de::Error::invalid_length(len + 1, &self));
                }
                pairs[len] = (p.speed_rad_s, p.ki_per_s);
                len += 1;
            }
            KiSchedule::from_points(&pairs[..len]).map_err(de::Error::custom)
        }
    }

    impl<'de, T: Float + Deserialize<'de>> Deserialize<'de> for KiSchedule<T> {
        fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
            deserializer.deserialize_seq(ScheduleVisitor(PhantomData))
        }
    }
}
