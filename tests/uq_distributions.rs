//! The five input families through their isoprobabilistic map to U(-1, 1)
//! (`pulsescope::uq::distribution`): moments against closed forms, and Sobol' indices of the
//! Legendre chaos on Gauss-Patterson sparse grids against exact ones.
//!
//! Each model's indices are exact closed forms (Sobol' 1993; Saltelli et al. 2008 §4.1). The
//! tolerances state what the transform costs: spectral convergence for uniform inputs, and an
//! algebraic one for normal, lognormal and beta inputs, whose maps `F^-1((1 + xi)/2)` are
//! singular at xi = ±1.

use faer::MatRef;
use pulsescope::uq::{Basis, Distribution, OutputStatistics, Projector, Rule, SparseGrid};
use std::f64::consts::PI;

/// The chaos statistics of `f(x)` with `x_j = d_j(xi_j)` on the level-`l` GP grid, order `p`.
fn stats(ds: &[Distribution], l: usize, p: usize, f: &dyn Fn(&[f64]) -> f64) -> OutputStatistics {
    let g = SparseGrid::new(ds.len(), l, Rule::GaussPatterson).expect("grid");
    let vals: Vec<f64> = (0..g.len())
        .map(|k| {
            let x: Vec<f64> = g
                .point(k)
                .iter()
                .zip(ds)
                .map(|(&z, d)| d.to_physical(z))
                .collect();
            f(&x)
        })
        .collect();
    let pr = Projector::for_grid(Basis::total_degree(ds.len(), p).expect("basis"), &g)
        .expect("projector");
    pr.ensure_resolved().expect("order resolved");
    let pce = pr
        .project(MatRef::from_row_major_slice(&vals, g.len(), 1))
        .expect("projection");
    pce.statistics().remove(0)
}

/// Largest absolute error of the first, total and (0, 1) second-order indices.
fn index_error(st: &OutputStatistics, first: &[f64], total: &[f64], s01: f64) -> f64 {
    let f = first.iter().zip(&st.first).map(|(a, b)| (a - b).abs());
    let t = total.iter().zip(&st.total).map(|(a, b)| (a - b).abs());
    let e = f.chain(t).fold((st.second[0][1] - s01).abs(), f64::max);
    eprintln!("largest index error {e:.3e}");
    e
}

/// Mean and std of each family against its closed form, by the 127-point Gauss-Patterson
/// rule through `to_physical` (E g(X) = (1/2) int g(X(xi)) dxi); and the map round trip.
#[test]
fn moments_and_round_trip() {
    let rule = pulsescope::uq::quadrature::gauss_patterson(7).expect("rule");
    let cases = [
        (Distribution::uniform(2.0, 5.0).expect("u"), 1e-14),
        (Distribution::normal(1.0, 0.1).expect("n"), 2e-4),
        (
            Distribution::truncated_normal(1.0, 0.2, 0.8, 1.5).expect("t"),
            1e-10,
        ),
        (Distribution::lognormal_mean_std(1.0, 0.2).expect("l"), 2e-4),
        (Distribution::beta(2.0, 5.0, 0.5, 1.5).expect("b"), 1e-6),
    ];
    for (d, tol) in cases {
        let m = 0.5 * rule.integrate(|z| d.to_physical(z));
        let m2 = 0.5 * rule.integrate(|z| (d.to_physical(z) - d.mean()).powi(2));
        eprintln!(
            "{}: mean error {:.2e}, std error {:.2e}",
            d.family(),
            (m - d.mean()).abs() / d.mean().abs(),
            (m2.sqrt() / d.std() - 1.0).abs()
        );
        assert!(
            (m - d.mean()).abs() < tol * d.mean().abs(),
            "{d:?}: mean {m} vs {}",
            d.mean()
        );
        assert!(
            (m2.sqrt() / d.std() - 1.0).abs() < 20.0 * tol,
            "{d:?}: std {} vs {}",
            m2.sqrt(),
            d.std()
        );
        for xi in [-0.99, -0.5, 0.0, 0.3, 0.97] {
            let back = d.to_reference(d.to_physical(xi));
            assert!((back - xi).abs() < 1e-10, "{d:?} at {xi}: {back}");
        }
    }
    // Truncated normal mean, the closed form m + s (phi(a) - phi(b)) / Z with a = -1, b = 2.5
    // standardised: 0.2 * (0.2419707245 - 0.0175283005) / (0.9937903347 - 0.1586552539).
    let t = Distribution::truncated_normal(1.0, 0.2, 0.8, 1.5).expect("t");
    assert!((t.mean() - (1.0 + 0.2 * 0.224_442_424 / 0.835_135_081)).abs() < 1e-8);
}

/// Ishigami with x_j ~ U(-pi, pi) (Ishigami & Homma 1990): S1, S2, S3 = 0, S13 closed form.
#[test]
fn ishigami_uniform() {
    let (a, b) = (7.0, 0.1);
    let var = a * a / 8.0 + b * PI.powi(4) / 5.0 + b * b * PI.powi(8) / 18.0 + 0.5;
    let s1 = (b * PI.powi(4) / 5.0 + b * b * PI.powi(8) / 50.0 + 0.5) / var;
    let s2 = a * a / 8.0 / var;
    let s13 = (b * b * PI.powi(8) / 18.0 - b * b * PI.powi(8) / 50.0) / var;
    let u = Distribution::uniform(-PI, PI).expect("u");
    let f = |x: &[f64]| x[0].sin() + a * x[1].sin().powi(2) + b * x[2].powi(4) * x[0].sin();
    let st = stats(&[u, u, u], 6, 8, &f);
    let err = index_error(&st, &[s1, s2, 0.0], &[s1 + s13, s2, s13], 0.0);
    // Observed 1.1e-4 in tests/uq_pce.rs on the same grid and order.
    assert!(err < 3e-4, "{err}");
}

/// y = a1 x1 + a2 x2 + a3 x3 + a12 x1 x2, x_j ~ N(m_j, s_j^2). With z_j = x_j - m_j:
/// V1 = (a1 + a12 m2)^2 s1^2, V2 = (a2 + a12 m1)^2 s2^2, V3 = a3^2 s3^2, V12 = a12^2 s1^2 s2^2.
#[test]
fn linear_with_interaction_normal() {
    let (m, s): ([f64; 3], [f64; 3]) = ([1.0, 2.0, -1.0], [0.3, 0.5, 0.2]);
    let (a1, a2, a3, a12): (f64, f64, f64, f64) = (1.0, -0.5, 2.0, 1.5);
    let v1 = ((a1 + a12 * m[1]) * s[0]).powi(2);
    let v2 = ((a2 + a12 * m[0]) * s[1]).powi(2);
    let v3 = (a3 * s[2]).powi(2);
    let v12 = (a12 * s[0] * s[1]).powi(2);
    let v = v1 + v2 + v3 + v12;
    let ds: Vec<Distribution> = (0..3)
        .map(|j| Distribution::normal(m[j], s[j]).expect("n"))
        .collect();
    let f = |x: &[f64]| a1 * x[0] + a2 * x[1] + a3 * x[2] + a12 * x[0] * x[1];
    let mut last = f64::INFINITY;
    // The transform's algebraic convergence: (level, order, tolerance on the indices);
    // observed 7.2e-4 and 1.3e-4.
    for (l, p, tol) in [(5, 5, 2e-3), (6, 8, 4e-4)] {
        let st = stats(&ds, l, p, &f);
        let err = index_error(
            &st,
            &[v1 / v, v2 / v, v3 / v],
            &[(v1 + v12) / v, (v2 + v12) / v, v3 / v],
            v12 / v,
        );
        assert!(err < tol && err < last, "level {l} order {p}: {err}");
        last = err;
        let mean = a1 * m[0] + a2 * m[1] + a3 * m[2] + a12 * m[0] * m[1];
        assert!(
            (st.mean - mean).abs() < 1e-3 * v.sqrt(),
            "mean {} vs {mean}",
            st.mean
        );
    }
}

/// y = exp(c z) w, z ~ N(0, 1), w lognormal: a product of independent lognormals
/// U1 = exp(c z) ~ LN(0, c^2), U2 = w ~ LN(mu, sigma^2), whose terms are products:
/// with e_j = exp(sigma_j^2) - 1, S1 = e1 / D, S2 = e2 / D, S12 = e1 e2 / D, D = (1+e1)(1+e2) - 1.
#[test]
fn product_of_exponentials_normal_and_lognormal() {
    let c: f64 = 0.3;
    let w = Distribution::lognormal_mean_std(1.0, 0.2).expect("l");
    let Distribution::Lognormal { sigma, .. } = w else {
        panic!("lognormal");
    };
    let (e1, e2) = ((c * c).exp_m1(), (sigma * sigma).exp_m1());
    let d = (1.0 + e1) * (1.0 + e2) - 1.0;
    let z = Distribution::normal(0.0, 1.0).expect("n");
    let f = |x: &[f64]| (c * x[0]).exp() * x[1];
    let st = stats(&[z, w], 6, 10, &f);
    let err = index_error(
        &st,
        &[e1 / d, e2 / d],
        &[(e1 + e1 * e2) / d, (e2 + e1 * e2) / d],
        e1 * e2 / d,
    );
    // Observed 3.8e-4 (indices) and 9.4e-6 (mean).
    assert!(err < 1e-3, "{err}");
    let mean = (0.5 * c * c).exp();
    eprintln!("mean error {:.2e}", (st.mean / mean - 1.0).abs());
    assert!((st.mean / mean - 1.0).abs() < 3e-5, "{} vs {mean}", st.mean);
}

/// y = x1 x2 + x3^2 with x_j ~ Beta(p_j, q_j) on [0, 1]; moments E x^k = prod_{i<k} (p+i)/(p+q+i):
/// V1 = Var x1 (E x2)^2, V2 = Var x2 (E x1)^2, V12 = Var x1 Var x2, V3 = E x3^4 - (E x3^2)^2.
#[test]
fn beta_polynomial() {
    let shapes = [(2.0, 5.0), (3.0, 3.0), (1.5, 2.0)];
    let mom = |(p, q): (f64, f64), k: i32| -> f64 {
        (0..k)
            .map(|i| (p + i as f64) / (p + q + i as f64))
            .product()
    };
    let var = |s: (f64, f64)| mom(s, 2) - mom(s, 1).powi(2);
    let v1 = var(shapes[0]) * mom(shapes[1], 1).powi(2);
    let v2 = var(shapes[1]) * mom(shapes[0], 1).powi(2);
    let v12 = var(shapes[0]) * var(shapes[1]);
    let v3 = mom(shapes[2], 4) - mom(shapes[2], 2).powi(2);
    let v = v1 + v2 + v12 + v3;
    let ds: Vec<Distribution> = shapes
        .iter()
        .map(|&(p, q)| Distribution::beta(p, q, 0.0, 1.0).expect("b"))
        .collect();
    let f = |x: &[f64]| x[0] * x[1] + x[2] * x[2];
    let st = stats(&ds, 6, 8, &f);
    let err = index_error(
        &st,
        &[v1 / v, v2 / v, v3 / v],
        &[(v1 + v12) / v, (v2 + v12) / v, v3 / v],
        v12 / v,
    );
    assert!(err < 2e-3, "{err}");
}
