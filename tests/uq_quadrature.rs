//! Exactness of the 1D rules.
//!
//! Reference values: exact integrals `int_{-1}^{1} x^k dx = 2/(k+1)` (k even, 0 for k odd) and
//! `int_{-1}^{1} P_k dx = 2 delta_k0`; the "one degree beyond" values are those of the 110-digit
//! generator `src/uq/gauss_patterson_table.py`.
#![allow(clippy::needless_range_loop)] // index notation mirrors the formulas

use pulsescope::uq::quadrature::*;

/// `P_n(x)` from the crate's one Legendre recurrence.
fn legendre(n: usize, x: f64) -> f64 {
    pulsescope::numeric::legendre(n, x).0
}

/// Exactness is tested on Legendre polynomials (bounded by 1 on [-1, 1], so the absolute error
/// is a relative one) and on monomials (relative to 2/(k+1); all GP weights are positive so
/// monomial sums lose nothing to cancellation).
#[test]
fn gauss_patterson_exact_to_its_degree() {
    let degrees = [1, 5, 11, 23, 47, 95, 191];
    for level in 1..=7 {
        let r = gauss_patterson(level).expect("levels 1..=7 exist");
        assert_eq!(r.len(), (1 << level) - 1);
        assert_eq!(gp_degree(level), degrees[level - 1]);
        for k in 0..=degrees[level - 1] {
            let q = r.integrate(|x| legendre(k, x));
            let exact = if k == 0 { 2.0 } else { 0.0 };
            assert!(
                (q - exact).abs() < 1e-13,
                "level {level}: int P_{k} = {q:e}, exact {exact}"
            );
            let qm = r.integrate(|x| x.powi(k as i32));
            let exact_m = if k % 2 == 1 {
                0.0
            } else {
                2.0 / (k as f64 + 1.0)
            };
            let scale = 2.0 / (k as f64 + 1.0);
            assert!(
                (qm - exact_m).abs() < 1e-13 * scale,
                "level {level}: int x^{k} = {qm:e}, exact {exact_m:e}"
            );
        }
    }
}

/// Failure one degree beyond: `Q[P_{deg+1}]` (the exact integral is 0). Expected values from
/// the 110-digit construction; levels 1..6 are resolvable in f64. For the 127-point rule the
/// degree-192 error is 1.62e-21, far below double precision, so its first visible failure is
/// shown at degree 204 (1.58e-9); odd degrees vanish by symmetry.
#[test]
fn gauss_patterson_fails_one_degree_beyond() {
    let beyond = [
        (1, 2, -1.0),
        (2, 6, -0.66),
        (3, 12, 0.18528494824791136),
        (4, 24, 0.010369586443723908),
        (5, 48, 2.3184660375820745e-5),
        (6, 96, 8.824135093953543e-11),
        (7, 204, 1.58e-9),
    ];
    for (level, k, expected) in beyond {
        let r = gauss_patterson(level).expect("levels 1..=7 exist");
        let q = r.integrate(|x| legendre(k, x));
        assert!(
            (q - expected).abs() < 1e-2 * expected.abs(),
            "level {level}: int P_{k} = {q:e}, expected {expected:e}"
        );
        assert!(q.abs() > 1e-11, "level {level} must fail at degree {k}");
    }
    // monomials show the failure too where it is above round-off (levels 1..4)
    for (level, k) in [(1, 2), (2, 6), (3, 12), (4, 24)] {
        let r = gauss_patterson(level).expect("exists");
        let q = r.integrate(|x| x.powi(k));
        let exact = 2.0 / (k as f64 + 1.0);
        assert!(((q - exact) / exact).abs() > 1e-8, "level {level}, x^{k}");
    }
}

/// Patterson (1968), 7-point rule: nodes 0.96049126870802028, 0.43424374934680256 and weights
/// 0.10465622602646727, 0.26848808986833344, 0.40139741477596222, 0.45091653865847414; the
/// 3-point rule is Gauss-Legendre: +-sqrt(3/5), 5/9, 8/9.
#[test]
#[allow(clippy::excessive_precision)] // the published digits, as printed
fn gauss_patterson_published_values() {
    let r3 = gauss_patterson(2).expect("exists");
    assert!((r3.nodes[2] - 0.6f64.sqrt()).abs() < 1e-16);
    assert!((r3.weights[0] - 5.0 / 9.0).abs() < 1e-16);
    assert!((r3.weights[1] - 8.0 / 9.0).abs() < 1e-16);
    let r7 = gauss_patterson(3).expect("exists");
    let nodes = [
        0.96049126870802028,
        0.77459666924148338,
        0.43424374934680256,
        0.0,
    ];
    let weights = [
        0.10465622602646727,
        0.26848808986833344,
        0.40139741477596222,
        0.45091653865847414,
    ];
    for i in 0..4 {
        assert!((r7.nodes[6 - i] - nodes[i]).abs() < 2e-16, "node {i}");
        assert!((r7.weights[6 - i] - weights[i]).abs() < 2e-16, "weight {i}");
    }
}

#[test]
fn gauss_patterson_nested_symmetric_positive() {
    for level in 1..=7 {
        let r = gauss_patterson(level).expect("exists");
        let n = r.len();
        let s: f64 = r.weights.iter().sum();
        assert!((s - 2.0).abs() < 1e-15, "level {level}: sum w = {s}");
        assert!(r.weights.iter().all(|&w| w > 0.0));
        assert!(r.nodes.windows(2).all(|p| p[0] < p[1]));
        for i in 0..n {
            assert_eq!(r.nodes[i], -r.nodes[n - 1 - i]);
            assert_eq!(r.weights[i], r.weights[n - 1 - i]);
        }
        if level > 1 {
            // every node of the previous rule is a node of this one, bit for bit
            let prev = gauss_patterson(level - 1).expect("exists");
            for (j, x) in prev.nodes.iter().enumerate() {
                assert_eq!(r.nodes[2 * j + 1], *x);
            }
        }
        for j in 0..n {
            let key = gp_key(level, j);
            assert_eq!(gp_node(key), Some(r.nodes[j]));
            assert!(gp_key_level(key) <= level);
        }
    }
    assert!(gauss_patterson(0).is_none() && gauss_patterson(8).is_none());
}

/// Gauss-Legendre with n points is exact to degree 2n - 1 and not 2n (Abramowitz & Stegun
/// §25.4.29); the 5-point node 0.9061798459386640 and weight 0.2369268850561891 are from
/// Abramowitz & Stegun Table 25.4.
#[test]
fn gauss_legendre_exactness() {
    for n in 1..=64 {
        let r = gauss_legendre(n);
        for k in 0..2 * n {
            let q = r.integrate(|x| legendre(k, x));
            let exact = if k == 0 { 2.0 } else { 0.0 };
            assert!((q - exact).abs() < 1e-13, "n {n}: int P_{k} = {q:e}");
        }
        let q = r.integrate(|x| legendre(2 * n, x));
        assert!(q.abs() > 1e-3, "n {n} must fail at degree {}", 2 * n);
    }
    let r5 = gauss_legendre(5);
    assert!((r5.nodes[4] - 0.906_179_845_938_664).abs() < 1e-15);
    assert!((r5.weights[4] - 0.236_926_885_056_189_1).abs() < 1e-15);
    let on = gauss_legendre_on(4, 0.0, 3.0);
    assert!((on.integrate(|x| x * x) - 9.0).abs() < 1e-13);
}
