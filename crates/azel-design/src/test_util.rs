//! Shared test helper: close comparison of floats that prints both values and the tolerance.

/// Panics unless `|actual - expected| <= abs_tol + rel_tol * |expected|`.
#[track_caller]
pub(crate) fn assert_close(what: &str, actual: f64, expected: f64, abs_tol: f64, rel_tol: f64) {
    let tol = abs_tol + rel_tol * expected.abs();
    let err = (actual - expected).abs();
    assert!(
        err <= tol,
        "{what}: actual {actual:.15e}, expected {expected:.15e}, |error| {err:.3e} > tolerance {tol:.3e}"
    );
}
