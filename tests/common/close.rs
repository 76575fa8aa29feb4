//! `assert_close`: the one float comparison of the integration tests. Included by
//! `tests/common/mod.rs` and, in the tests that do not take the whole of `common`, with
//! `#[path = "common/close.rs"]`.
#![allow(dead_code)]

/// Whether `a` is within `atol + rtol * |b|` of the reference `b` (both finite, or both the
/// same infinity; NaN is close to nothing).
pub fn is_close(a: f64, b: f64, rtol: f64, atol: f64) -> bool {
    if a.is_infinite() || b.is_infinite() {
        return a == b;
    }
    (a - b).abs() <= atol + rtol * b.abs()
}

/// Asserts that `a` is within `atol + rtol * |b|` of the reference `b`, printing both, their
/// difference and the tolerance otherwise (at the caller's line).
#[track_caller]
pub fn assert_close(a: f64, b: f64, rtol: f64, atol: f64) {
    assert!(
        is_close(a, b, rtol, atol),
        "{a} is not close to {b}: |difference| {:e} > {:e} (rtol {rtol:e}, atol {atol:e})",
        (a - b).abs(),
        atol + rtol * b.abs()
    );
}
