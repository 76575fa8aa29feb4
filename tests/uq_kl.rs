//! Karhunen-Loève expansion by Nyström on Gauss-Legendre nodes (SPEC §3).
#![allow(clippy::needless_range_loop)] // index notation mirrors the formulas

use pulsescope::uq::quadrature::gauss_legendre_on;
use pulsescope::uq::{KarhunenLoeve, Kernel};

/// SPEC §3 setting: Gaussian kernel on [0, l] with Cl = l / 3; l = 0.45 m (about the length of
/// the ten aortic segments end to end).
const L: f64 = 0.45;

fn spec_kl(n: usize) -> KarhunenLoeve {
    KarhunenLoeve::new(
        Kernel::Gaussian {
            corr_length: L / 3.0,
        },
        0.0,
        L,
        n,
    )
    .expect("valid")
}

/// Eigenfunctions evaluated by Nyström interpolation are orthonormal in L2(0, l) under an
/// independent 200-point Gauss-Legendre rule (reference: delta_ij), to 1e-10.
#[test]
fn eigenfunctions_orthonormal() {
    let kl = spec_kl(32);
    let q = gauss_legendre_on(200, 0.0, L);
    for i in 0..6 {
        for j in 0..=i {
            let ip: f64 = q
                .nodes
                .iter()
                .zip(&q.weights)
                .map(|(&x, &w)| w * kl.eigenfunction(i, x) * kl.eigenfunction(j, x))
                .sum();
            let exact = if i == j { 1.0 } else { 0.0 };
            assert!((ip - exact).abs() < 1e-10, "<r{i}, r{j}> = {ip}");
        }
        // sign convention: positive at the left end
        assert!(kl.eigenfunction(i, 0.0) > 0.0);
    }
}

/// The Nyström eigenvalues sum to the kernel trace int_0^l k(x, x) dx = l (k(x, x) = 1), and
/// are decreasing and non-negative up to round-off.
#[test]
fn eigenvalues_sum_to_trace() {
    for n in [8, 16, 40] {
        let kl = spec_kl(n);
        let sum: f64 = kl.eigenvalues().iter().sum();
        assert!((sum - L).abs() < 1e-13, "n {n}: sum {sum}");
        assert!((kl.trace() - L).abs() < 1e-14);
        assert!(kl.eigenvalues().windows(2).all(|w| w[0] >= w[1]));
        assert!(kl.eigenvalues().iter().all(|&l| l > -1e-14));
        assert!((kl.variance_fraction(n) - 1.0).abs() < 1e-13);
    }
}

/// Doubling the nodes: the first three eigenvalues converge spectrally (smooth kernel). The
/// reference is n = 64; errors at n = 4, 8, 16, 32 must decrease and be below 1e-13 by n = 32.
#[test]
fn eigenvalues_converge_as_nodes_double() {
    let reference = spec_kl(64);
    let mut last = [f64::INFINITY; 3];
    for n in [4, 8, 16, 32] {
        let kl = spec_kl(n);
        for i in 0..3 {
            let err = (kl.eigenvalues()[i] - reference.eigenvalues()[i]).abs();
            assert!(err <= last[i] || err < 1e-15, "n {n} lambda_{i}: {err:e}");
            last[i] = err;
        }
    }
    assert!(last.iter().all(|&e| e < 1e-13), "{last:?}");
    // SPEC §3, m = 3 modes with Cl = l/3: the fraction of variance kept is what the study
    // report prints. n = 64 gives lambda / l = 0.6300, 0.2770, 0.0762 (0.0144 for the fourth),
    // so the fraction is 0.9833.
    let f = reference.variance_fraction(3);
    assert!((f - 0.98328).abs() < 1e-4, "variance fraction {f}");
}

/// Independent check against an analytic spectrum: the exponential kernel exp(-|x - y| / b) on
/// [-a, a] has lambda = 2 b / (1 + omega^2 b^2), the first omega solving 1/b - omega tan(omega a)
/// = 0 on (0, pi/(2a)) and the second omega + tan(omega a)/b = 0 on (pi/(2a), pi/a)
/// (Ghanem & Spanos 1991, §2.3.3). The kink on the diagonal slows Nyström to algebraic
/// convergence: 400 nodes give 3e-5 relative (1.149318 against 1.149350).
#[test]
fn exponential_kernel_matches_analytic_eigenvalues() {
    let (a, b) = (1.0, 1.0);
    let bisect = |f: &dyn Fn(f64) -> f64, mut lo: f64, mut hi: f64| {
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if f(lo).signum() == f(mid).signum() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    };
    let h = std::f64::consts::FRAC_PI_2 / a;
    let w1 = bisect(&|w: f64| 1.0 / b - w * (w * a).tan(), 1e-9, h - 1e-9);
    let w2 = bisect(&|w: f64| w + (w * a).tan() / b, h + 1e-9, 2.0 * h - 1e-9);
    let exact = [
        2.0 * b / (1.0 + w1 * w1 * b * b),
        2.0 * b / (1.0 + w2 * w2 * b * b),
    ];
    let kl = KarhunenLoeve::new(Kernel::Exponential { corr_length: b }, -a, a, 400).expect("ok");
    for i in 0..2 {
        let rel = (kl.eigenvalues()[i] / exact[i] - 1.0).abs();
        assert!(
            rel < 1e-4,
            "lambda_{i}: {} vs {} ({rel:e})",
            kl.eigenvalues()[i],
            exact[i]
        );
    }
}

/// The field mu + sigma sum sqrt(lambda_i) r_i xi_i, and its pointwise truncated variance.
#[test]
fn field_realisation() {
    let kl = spec_kl(32);
    let x = 0.1;
    let (mu, sigma) = (5.0, 0.5);
    let xi = [1.0, -0.5, 0.25];
    let expected = mu
        + sigma
            * (0..3)
                .map(|i| kl.eigenvalues()[i].sqrt() * kl.eigenfunction(i, x) * xi[i])
                .sum::<f64>();
    let got = kl.realise(x, mu, sigma, &xi).expect("3 modes");
    assert!((got - expected).abs() < 1e-15);
    assert_eq!(kl.realise(x, mu, sigma, &[]).expect("0 modes"), mu);
    assert!(kl.realise(x, mu, sigma, &[0.0; 33]).is_err());
    // all modes restore the unit pointwise variance k(x, x) = 1 (Mercer), to 1e-10
    assert!((kl.truncated_variance(x, 32) - 1.0).abs() < 1e-10);
    assert!(kl.truncated_variance(x, 3) < 1.0);
    assert!(KarhunenLoeve::new(Kernel::Gaussian { corr_length: 0.0 }, 0.0, 1.0, 8).is_err());
    assert!(KarhunenLoeve::new(Kernel::Gaussian { corr_length: 1.0 }, 1.0, 0.0, 8).is_err());
}
