//! Polynomial chaos on sparse grids against functions with known moments and Sobol' indices.
#![allow(clippy::needless_range_loop)] // index notation mirrors the formulas

use faer::{Mat, MatRef};
use pulsescope::uq::pce::required_level;
use pulsescope::uq::{Basis, Density, Pce, Projector, Rule, SparseGrid, UqError};
use std::f64::consts::PI;

fn gp(d: usize, l: usize) -> SparseGrid {
    SparseGrid::new(d, l, Rule::GaussPatterson).expect("valid grid")
}

fn project(g: &SparseGrid, order: usize, values: &[f64], n_out: usize) -> Pce {
    let p = Projector::for_grid(Basis::total_degree(g.dim(), order).expect("valid"), g)
        .expect("shapes match");
    p.ensure_resolved().expect("order resolved");
    p.project(MatRef::from_row_major_slice(values, g.len(), n_out))
        .expect("shapes match")
}

// ---------------------------------------------------------------------------------------------
// Ishigami: f = sin x1 + a sin^2 x2 + b x3^4 sin x1, x_i ~ U(-pi, pi), a = 7, b = 0.1
// (Ishigami & Homma 1990; Sobol' 1993 for the indices):
//   E f = a/2,  V = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2
//   S1 = (b pi^4/5 + b^2 pi^8/50 + 1/2)/V,  S2 = (a^2/8)/V,  S3 = 0,  S13 = (b^2 pi^8/18 - b^2 pi^8/50)/V
//   S12 = S23 = 0,  ST1 = S1 + S13,  ST2 = S2,  ST3 = S13
//   Cov(f, x1) = E[x1 sin x1] (1 + b E x3^4) = 1 + b pi^4/5  (E[x sin x] = 1 on U(-pi, pi)),
//   rho1 = (1 + b pi^4/5) / (std_f pi/sqrt 3),  rho2 = rho3 = 0
//   E[f | x1 = t] = sin t (1 + b pi^4/5) + a/2
// ---------------------------------------------------------------------------------------------
const A: f64 = 7.0;
const B: f64 = 0.1;

fn ishigami(xi: &[f64]) -> f64 {
    let (x1, x2, x3) = (PI * xi[0], PI * xi[1], PI * xi[2]);
    x1.sin() + A * x2.sin().powi(2) + B * x3.powi(4) * x1.sin()
}

struct Reference {
    mean: f64,
    var: f64,
    first: [f64; 3],
    s13: f64,
    total: [f64; 3],
    rho1: f64,
}

fn ishigami_reference() -> Reference {
    let var = A * A / 8.0 + B * PI.powi(4) / 5.0 + B * B * PI.powi(8) / 18.0 + 0.5;
    let s1 = (B * PI.powi(4) / 5.0 + B * B * PI.powi(8) / 50.0 + 0.5) / var;
    let s2 = A * A / 8.0 / var;
    let s13 = (B * B * PI.powi(8) / 18.0 - B * B * PI.powi(8) / 50.0) / var;
    Reference {
        mean: A / 2.0,
        var,
        first: [s1, s2, 0.0],
        s13,
        total: [s1 + s13, s2, s13],
        rho1: (1.0 + B * PI.powi(4) / 5.0) / (var.sqrt() * PI / 3f64.sqrt()),
    }
}

/// Errors of mean, variance (relative) and of all indices and correlations (absolute) on GP
/// grids of growing level with the largest order each resolves.
#[test]
fn ishigami_converges() {
    let r = ishigami_reference();
    // (level, order, tolerance on relative variance, tolerance on indices); the observed
    // errors are 0.15 / 0.09, 3.4e-4 / 1.1e-4, 1.9e-6 / 6e-7.
    let cases = [(5, 5, 0.2, 0.1), (6, 8, 1e-3, 3e-4), (7, 10, 5e-6, 2e-6)];
    let mut last = f64::INFINITY;
    for (l, p, tol_var, tol_s) in cases {
        let g = gp(3, l);
        let v: Vec<f64> = (0..g.len()).map(|k| ishigami(g.point(k))).collect();
        let s = &project(&g, p, &v, 1).statistics()[0];
        assert!((s.mean - r.mean).abs() < 1e-12, "l {l}: mean {}", s.mean);
        let var_err = (s.variance / r.var - 1.0).abs();
        assert!(var_err < tol_var, "l {l} p {p}: variance error {var_err:e}");
        assert!(
            var_err < last,
            "variance error must decrease with level and order"
        );
        last = var_err;
        for i in 0..3 {
            assert!((s.first[i] - r.first[i]).abs() < tol_s, "l {l}: S{}", i + 1);
            assert!(
                (s.total[i] - r.total[i]).abs() < tol_s,
                "l {l}: ST{}",
                i + 1
            );
        }
        assert!((s.second[0][2] - r.s13).abs() < tol_s, "l {l}: S13");
        assert_eq!(s.second[0][2], s.second[2][0]);
        assert!(s.second[0][1].abs() < tol_s && s.second[1][2].abs() < tol_s);
        assert!((s.correlation[0] - r.rho1).abs() < tol_s, "l {l}: rho1");
        assert!(s.correlation[1].abs() < 1e-12 && s.correlation[2].abs() < 1e-12);
        assert!((s.closed_second(0, 2) - (r.first[0] + r.s13)).abs() < 2.0 * tol_s);
    }
}

#[test]
fn ishigami_conditional_mean() {
    let g = gp(3, 7);
    let v: Vec<f64> = (0..g.len()).map(|k| ishigami(g.point(k))).collect();
    let pce = project(&g, 10, &v, 1);
    let ts = [-0.9, -0.5, 0.0, 0.3, 0.8];
    let cm = pce.conditional_mean(0, 0, &ts);
    for (t, c) in ts.iter().zip(cm) {
        let exact = (PI * t).sin() * (1.0 + B * PI.powi(4) / 5.0) + A / 2.0;
        // order-10 Legendre truncation of sin(pi t) errs by ~1e-4 at most on [-1, 1]
        assert!((c - exact).abs() < 1e-3, "t {t}: {c} vs {exact}");
    }
    // conditioning on x3: E[f | x3] = a/2 (sin x1 has zero mean)
    for c in pce.conditional_mean(0, 2, &ts) {
        assert!((c - A / 2.0).abs() < 1e-10);
    }
}

// ---------------------------------------------------------------------------------------------
// Product of exponentials: f = prod_j exp(c_j xi_j), xi_j ~ U(-1, 1), c = (1, 0.6, 0.3).
// With g_j = exp(c_j xi_j):  m_j = E g_j = sinh(c_j)/c_j,  s_j = E g_j^2 = sinh(2 c_j)/(2 c_j),
// v_j = s_j - m_j^2. For a product of independent factors the Sobol'-Hoeffding terms are
// products (Sobol' 1993; Saltelli et al. 2008 §4.1):
//   V = prod s_j - prod m_j^2,   S_u = prod_{j in u} v_j prod_{j not in u} m_j^2 / V
//   S_i = v_i prod_{j != i} m_j^2 / V,   S_ij = v_i v_j m_k^2 / V,   S_Ti = v_i prod_{j != i} s_j / V
//   Cov(f, xi_i) = E[xi e^{c xi}]_i prod_{j != i} m_j,  E[xi e^{c xi}] = (c cosh c - sinh c)/c^2
//   rho_i = Cov / (std_f / sqrt 3);   E[f | xi_i = t] = e^{c_i t} prod_{j != i} m_j
// ---------------------------------------------------------------------------------------------
const C: [f64; 3] = [1.0, 0.6, 0.3];

fn expo(xi: &[f64]) -> f64 {
    xi.iter().zip(C).map(|(x, c)| (c * x).exp()).product()
}

#[test]
fn exponential_product_converges() {
    let m: Vec<f64> = C.iter().map(|c| c.sinh() / c).collect();
    let s: Vec<f64> = C.iter().map(|c| (2.0 * c).sinh() / (2.0 * c)).collect();
    let v: Vec<f64> = (0..3).map(|j| s[j] - m[j] * m[j]).collect();
    let mean: f64 = m.iter().product();
    let var = s.iter().product::<f64>() - mean * mean;
    let others =
        |i: usize, f: &dyn Fn(usize) -> f64| -> f64 { (0..3).filter(|&j| j != i).map(f).product() };
    let first: Vec<f64> = (0..3)
        .map(|i| v[i] * others(i, &|j| m[j] * m[j]) / var)
        .collect();
    let total: Vec<f64> = (0..3).map(|i| v[i] * others(i, &|j| s[j]) / var).collect();
    let s01 = v[0] * v[1] * m[2] * m[2] / var;
    let rho: Vec<f64> = (0..3)
        .map(|i| {
            let c = C[i];
            let cov = (c * c.cosh() - c.sinh()) / (c * c) * others(i, &|j| m[j]);
            cov / (var.sqrt() / 3f64.sqrt())
        })
        .collect();
    // (level, order, tolerance): spectral convergence; observed errors well below these
    let mut last = f64::INFINITY;
    for (l, p, tol) in [(3, 2, 5e-2), (4, 3, 5e-3), (5, 5, 1e-5), (6, 8, 1e-9)] {
        let g = gp(3, l);
        let vals: Vec<f64> = (0..g.len()).map(|k| expo(g.point(k))).collect();
        let st = &project(&g, p, &vals, 1).statistics()[0];
        let err = [
            (st.mean - mean).abs() / mean,
            (st.variance - var).abs() / var,
            (0..3)
                .map(|i| (st.first[i] - first[i]).abs())
                .fold(0.0, f64::max),
            (0..3)
                .map(|i| (st.total[i] - total[i]).abs())
                .fold(0.0, f64::max),
            (st.second[0][1] - s01).abs(),
            (0..3)
                .map(|i| (st.correlation[i] - rho[i]).abs())
                .fold(0.0, f64::max),
        ];
        let worst = err.iter().copied().fold(0.0, f64::max);
        assert!(worst < tol, "l {l} p {p}: errors {err:?}");
        assert!(worst < last);
        last = worst;
    }
}

/// Many outputs at once: the projection is linear and column-wise.
#[test]
fn multi_output_projection_and_surrogate() {
    let g = gp(3, 6);
    let n = g.len();
    let mut vals = Vec::with_capacity(n * 3);
    for k in 0..n {
        let f = expo(g.point(k));
        vals.extend_from_slice(&[f, 2.0 * f + 1.0, ishigami(g.point(k))]);
    }
    let pce = project(&g, 8, &vals, 3);
    assert_eq!(pce.n_outputs(), 3);
    let st = pce.statistics();
    assert!((st[1].mean - (2.0 * st[0].mean + 1.0)).abs() < 1e-12);
    assert!((st[1].variance - 4.0 * st[0].variance).abs() < 1e-12);
    assert!((st[1].first[0] - st[0].first[0]).abs() < 1e-12);
    // the column-major layout gives the same coefficients
    let col_major = Mat::<f64>::from_fn(n, 3, |k, o| vals[k * 3 + o]);
    let p = Projector::for_grid(Basis::total_degree(3, 8).expect("valid"), &g).expect("ok");
    let pce2 = p.project(col_major.as_ref()).expect("ok");
    assert!((pce2.coefficients()[(5, 2)] - pce.coefficients()[(5, 2)]).abs() < 1e-15);
    // surrogate of the exponential product: Legendre truncation error at order 8 ~ 1e-8
    let pts = [0.1, -0.7, 0.9, -1.0, 1.0, 0.0, 0.55, 0.2, -0.33];
    let y = pce.evaluate(&pts);
    for r in 0..3 {
        let x = &pts[r * 3..r * 3 + 3];
        assert!((y[(r, 0)] - expo(x)).abs() < 1e-6, "{x:?}");
        assert!((pce.evaluate_output(0, x) - y[(r, 0)]).abs() < 1e-13);
    }
    // conditional mean of the exponential product
    let m: Vec<f64> = C.iter().map(|c| c.sinh() / c).collect();
    for (t, c) in [-0.5, 0.5]
        .iter()
        .zip(pce.conditional_mean(0, 1, &[-0.5, 0.5]))
    {
        let exact = (C[1] * t).exp() * m[0] * m[2];
        assert!((c - exact).abs() < 1e-8);
    }
}

/// Sampling is reproducible and matches the moments; densities have unit area.
#[test]
fn sampling_and_density() {
    let g = gp(3, 5);
    let vals: Vec<f64> = (0..g.len()).map(|k| expo(g.point(k))).collect();
    let pce = project(&g, 5, &vals, 1);
    let st = &pce.statistics()[0];
    let a = pce.sample(0, 20_000, 7);
    assert_eq!(a, pce.sample(0, 20_000, 7));
    assert_ne!(a, pce.sample(0, 20_000, 8));
    let n = a.len() as f64;
    let mean = a.iter().sum::<f64>() / n;
    let sd = (a.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
    // standard error of the mean: std/sqrt(n) ~ 0.007 st.std; 5 sigma
    assert!(
        (mean - st.mean).abs() < 0.04 * st.std,
        "{mean} vs {}",
        st.mean
    );
    assert!((sd / st.std - 1.0).abs() < 0.03);
    for d in [Density::kde(&a, 200), Density::histogram(&a, 50)] {
        let h = d.x[1] - d.x[0];
        let area: f64 = d.density.iter().sum::<f64>() * h;
        assert!((area - 1.0).abs() < 1e-2, "area {area}");
    }
    assert!(Density::kde(&[1.0], 10).x.is_empty());
}

/// The Gram criterion: order 3 in 3 variables needs level 4; level 3 is rejected and the error
/// names the level.
#[test]
fn unresolved_order_is_reported() {
    assert_eq!(required_level(3, 3), Some(4));
    assert_eq!(required_level(6, 3), Some(4));
    assert_eq!(required_level(1, 1), Some(2));
    let g = gp(3, 3);
    let p = Projector::for_grid(Basis::total_degree(3, 3).expect("valid"), &g).expect("ok");
    assert!(p.gram_deviation() > 1e-3);
    match p.ensure_resolved() {
        Err(e @ UqError::OrderNotResolved { .. }) => {
            let msg = e.to_string();
            assert!(msg.contains("needs level 4 (111 points)"), "{msg}");
        }
        other => panic!("expected OrderNotResolved, got {other:?}"),
    }
    let ok = Projector::for_grid(Basis::total_degree(3, 3).expect("valid"), &gp(3, 5)).expect("ok");
    assert!(ok.gram_deviation() < 1e-13);
    ok.ensure_resolved().expect("level 5 resolves order 3");
    assert!(ok
        .project(MatRef::from_row_major_slice(&[1.0; 10], 10, 1))
        .is_err());
}
