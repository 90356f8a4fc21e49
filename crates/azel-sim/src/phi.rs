//! The `phi` functions of exponential integrators, for a real argument `x <= 0`:
//! `phi_1(x) = (e^x - 1)/x`, `phi_2(x) = (e^x - 1 - x)/x^2`,
//! `phi_3(x) = (e^x - 1 - x - x^2/2)/x^3`, with `phi_k(0) = 1/k!`.
//!
//! Near zero the closed forms cancel catastrophically, so for `|x| < 0.5` they are
//! summed from their Taylor series `phi_k(x) = sum_j x^j / (j + k)!` (18 terms:
//! truncation below 1e-20); beyond, the closed forms lose at most ~1e-15 relative.

/// `1/(j+3)!` for `j = 0..18`.
const INV_FACT_FROM_3: [f64; 18] = {
    let mut t = [0.0; 18];
    let mut f = 1.0 / 6.0;
    let mut j = 0;
    while j < 18 {
        t[j] = f;
        f /= (j + 4) as f64;
        j += 1;
    }
    t
};

/// `phi_1`, `phi_2`, `phi_3` at `x`.
#[inline]
pub fn phi123(x: f64) -> [f64; 3] {
    phi123_with_expm1(x, x.exp_m1())
}

/// As [`phi123`], given `em1 = e^x - 1` (used only for `|x| >= 0.5`), so a caller
/// that already has it pays for no exponential here.
#[inline]
pub fn phi123_with_expm1(x: f64, em1: f64) -> [f64; 3] {
    if x.abs() < 0.5 {
        // Horner on the series of phi_3; phi_2 = 1/2 + x phi_3, phi_1 = 1 + x phi_2.
        let mut p3 = 0.0;
        for c in INV_FACT_FROM_3.iter().rev() {
            p3 = p3 * x + c;
        }
        let p2 = 0.5 + x * p3;
        let p1 = 1.0 + x * p2;
        [p1, p2, p3]
    } else {
        let p1 = em1 / x;
        let p2 = (em1 - x) / (x * x);
        let p3 = (em1 - x - 0.5 * x * x) / (x * x * x);
        [p1, p2, p3]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_closed_forms_and_limits() {
        assert_eq!(phi123(0.0), [1.0, 0.5, 1.0 / 6.0]);
        for x in [-0.49, -0.51, -1.0, -3.0, -30.0, -1e3] {
            let [p1, p2, p3] = phi123(x);
            // Recurrence phi_{k+1} = (phi_k - 1/k!)/x, evaluated in higher-precision-friendly order.
            assert!((p1 - x.exp_m1() / x).abs() < 1e-15);
            assert!((p2 - (p1 - 1.0) / x).abs() < 1e-13, "{x}");
            assert!((p3 - (p2 - 0.5) / x).abs() < 1e-12, "{x}");
        }
        // Continuity across the switch at |x| = 0.5.
        let a = phi123(-0.5 + 1e-15);
        let b = phi123(-0.5 - 1e-15);
        for k in 0..3 {
            assert!(
                (a[k] - b[k]).abs() < 1e-13,
                "phi_{}: {} vs {}",
                k + 1,
                a[k],
                b[k]
            );
        }
    }
}
