//! Small numeric helpers shared by the controllers: saturation that maps NaN to a
//! defined value, and taming of terms so that sums of finite products never
//! become `inf - inf = NaN`.
//!
//! Why: the controllers must return a finite command for any finite input, even
//! one near `T::max_value()`. A product such as `kp * e` may overflow to `±inf`;
//! adding two of opposite sign would give NaN. Each term is therefore clamped to
//! `±T::max_value() / 16` ("tamed") before it is summed, so a sum of up to eight
//! terms stays finite; a NaN term (from `0 * inf`) becomes 0.

use num_traits::Float;

/// Converts an `f64` literal to `T` (exact or correctly rounded for `f32`/`f64`;
/// never fails for those types, falls back to 0 for exotic `Float`s).
#[inline]
pub(crate) fn lit<T: Float>(x: f64) -> T {
    T::from(x).unwrap_or_else(T::zero)
}

/// The magnitude beyond which a term is clamped: `T::max_value() / 16`.
#[inline]
pub(crate) fn big<T: Float>() -> T {
    T::max_value() / lit(16.0)
}

/// NaN becomes 0; anything else is clamped to `±big()`.
#[inline]
pub(crate) fn tame<T: Float>(x: T) -> T {
    if x.is_nan() {
        T::zero()
    } else {
        let b = big::<T>();
        x.max(-b).min(b)
    }
}

/// Clamps `x` into `[lo, hi]`; NaN maps to the point of `[lo, hi]` closest to 0.
/// Requires `lo <= hi` (validated at construction by every caller).
#[inline]
pub(crate) fn saturate<T: Float>(x: T, lo: T, hi: T) -> T {
    let x = if x.is_nan() { T::zero() } else { x };
    if x > hi {
        hi
    } else if x < lo {
        lo
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn saturate_maps_nan_and_clamps() {
        assert_eq!(saturate(f64::NAN, -1.0, 2.0), 0.0);
        assert_eq!(saturate(f64::NAN, 0.5, 2.0), 0.5);
        assert_eq!(saturate(f64::INFINITY, -1.0, 2.0), 2.0);
        assert_eq!(saturate(f64::NEG_INFINITY, -1.0, 2.0), -1.0);
        assert_eq!(saturate(1.5_f32, -1.0, 2.0), 1.5);
    }

    #[test]
    fn tame_keeps_sums_finite() {
        let b = big::<f64>();
        assert_eq!(tame(f64::NAN), 0.0);
        assert_eq!(tame(f64::INFINITY), b);
        assert!((tame(f64::INFINITY) * 4.0 + tame(f64::MAX) * 4.0).is_finite());
        assert!((tame(f32::NEG_INFINITY) * 8.0).is_finite());
    }
}
