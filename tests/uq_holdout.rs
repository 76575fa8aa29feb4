//! Hold-out errors of polynomial chaos on nested Gauss-Patterson grids against functions whose
//! projection error is known: a polynomial in the span of the basis (round-off), |x| (closed
//! form Legendre coefficients), max(x1, x2) (a fine Gauss-Legendre reference) and exp(x).

use pulsescope::study::convergence::{fixed_order_steps, Step};
use pulsescope::uq::holdout::gram_checks;
use pulsescope::uq::{Basis, Rule, SparseGrid};

fn gp(d: usize, l: usize) -> SparseGrid {
    SparseGrid::new(d, l, Rule::GaussPatterson).expect("valid grid")
}

/// `f` at every point of `g`, one output per row.
fn values(g: &SparseGrid, f: impl Fn(&[f64]) -> f64) -> Vec<Vec<f64>> {
    (0..g.len()).map(|k| vec![f(g.point(k))]).collect()
}

fn steps(g: &SparseGrid, vals: &[Vec<f64>], order: usize) -> Vec<Step> {
    let rows: Vec<Option<&[f64]>> = vals.iter().map(|v| Some(v.as_slice())).collect();
    fixed_order_steps(g, &rows, vals[0].len(), order).expect("fits")
}

/// The step into the grid's last level.
fn last(s: &[Step]) -> &Step {
    s.last().expect("at least two levels resolve the order")
}

/// A polynomial of total degree 3 lies in the order-3 basis, which levels 4, 5, 6 of the
/// 3-dimensional grid integrate exactly (Gram test; `pce` docs): the projection is exact, so
/// the hold-out residual and every level change are round-off.
#[test]
fn polynomial_in_the_span_gives_round_off() {
    let g = gp(3, 6);
    let f = |x: &[f64]| 1.0 + 2.0 * x[0] - x[1] * x[2] + 0.5 * x[0].powi(3) + x[0] * x[1] * x[2];
    let s = steps(&g, &values(&g, f), 3);
    assert_eq!(
        s.iter()
            .map(|s| (s.from_level, s.level))
            .collect::<Vec<_>>(),
        vec![(4, 5), (5, 6)],
        "order 3 in 3 dimensions is first integrated exactly at level 4"
    );
    for st in &s {
        let o = &st.outputs[0];
        assert!(
            o.holdout < 1e-12,
            "level {}: hold-out {:e}",
            st.level,
            o.holdout
        );
        assert!(o.holdout_rms < 1e-12);
        assert!(o.change.first < 1e-12 && o.change.total < 1e-12 && o.change.std_relative < 1e-12);
        assert_eq!(st.holdout_points(), g.new_at_level(st.level).len());
    }
}

/// `|x|` on U(-1, 1): its orthonormal Legendre coefficients are `c_0 = 1/2` and
/// `c_2k = sqrt(4k + 1) (-1)^(k+1) (2k - 2)! / (2^(2k) (k - 1)! (k + 1)!)` (from
/// `int_0^1 x P_2k(x) dx`, Abramowitz & Stegun 22.13), odd ones 0; Var = 1/12. The exact
/// order-P projection leaves the variance `1/12 - sum_{2k <= P} c_2k^2`; relative to the
/// chaos std `sqrt(sum c_2k^2)` its L2 error is 0.258, 0.126, 0.078, 0.055 at P = 2, 4, 6, 8.
fn abs_l2_error(order: usize) -> f64 {
    let fact = |n: usize| (1..=n).map(|i| i as f64).product::<f64>();
    let kept: f64 = (1..=order / 2)
        .map(|k| {
            let c = (4.0 * k as f64 + 1.0).sqrt() * fact(2 * k - 2)
                / (4f64.powi(k as i32) * fact(k - 1) * fact(k + 1));
            c * c
        })
        .sum();
    ((1.0 / 12.0 - kept) / kept).sqrt()
}

/// The hold-out error of the kinked |x| is its analytic projection error within 20 % (the RMS
/// is taken over the 64 new points of level 7, denser near the ends than the uniform measure
/// of the L2 norm, and the level-6 projection aliases a little) and falls only algebraically
/// (about 1/P), far from round-off.
#[test]
fn kinked_abs_gives_its_projection_error() {
    let g = gp(1, 7);
    let vals = values(&g, |x| x[0].abs());
    for order in [2, 4, 6, 8] {
        let st = last(&steps(&g, &vals, order)).clone();
        let e = st.outputs[0].holdout;
        let reference = abs_l2_error(order);
        assert!(
            (e / reference - 1.0).abs() < 0.2,
            "order {order}: hold-out {e:.4}, analytic L2 error {reference:.4}"
        );
    }
    let e2 = last(&steps(&g, &vals, 2)).outputs[0].holdout;
    let e8 = last(&steps(&g, &vals, 8)).outputs[0].holdout;
    assert!(e8 / e2 > 0.1, "algebraic decay: e(8)/e(2) = {:.3}", e8 / e2);
}

/// exp(x) is entire: its Legendre coefficients fall like 1/(2^n n!) (modified spherical
/// Bessel functions), so the order-8 hold-out error is below 1e-7 where the kinked |x| keeps
/// 5 %.
#[test]
fn smooth_function_converges_spectrally() {
    let g = gp(1, 7);
    let e = last(&steps(&g, &values(&g, |x| x[0].exp()), 8)).outputs[0].holdout;
    assert!(e < 1e-7, "exp: {e:e}");
    let k = last(&steps(&g, &values(&g, |x| x[0].abs()), 8)).outputs[0].holdout;
    assert!(k > 1e-2, "|x|: {k:e}");
}

/// `max(x1, x2)`, the maximum of two smooth functions with a kink along the diagonal. The
/// reference is the L2 error of its order-P projection computed on a 127 x 127 Gauss-Legendre
/// tensor grid (the kink limits that quadrature to about 1e-4 relative, far below what is
/// compared): the hold-out error must be within 30 % of it (measured: 0.172 against 0.143 at
/// order 2, 0.081 against 0.075 at order 4), and far from round-off.
#[test]
fn max_of_two_smooth_functions_gives_its_projection_error() {
    let f = |x: &[f64]| x[0].max(x[1]);
    let fine = SparseGrid::new(2, 127, Rule::GaussLegendre).expect("tensor grid");
    let g = gp(2, 7);
    let vals = values(&g, f);
    for order in [2, 4] {
        let basis = Basis::total_degree(2, order).expect("basis");
        let (mut kept, mut mean, mut second) = (0.0, 0.0, 0.0);
        let mut c = vec![0.0; basis.len()];
        for k in 0..fine.len() {
            let (x, w) = (fine.point(k), fine.weights()[k]);
            let y = f(x);
            for (ct, phi) in c.iter_mut().zip(basis.evaluate(x)) {
                *ct += w * y * phi;
            }
            mean += w * y;
            second += w * y * y;
        }
        kept += c[1..].iter().map(|v| v * v).sum::<f64>();
        let reference = ((second - mean * mean - kept) / kept).sqrt();
        let e = last(&steps(&g, &vals, order)).outputs[0].holdout;
        assert!(
            (e / reference - 1.0).abs() < 0.3 && e > 1e-3,
            "order {order}: hold-out {e:.4}, L2 reference {reference:.4}"
        );
    }
}

/// With a fixed order the statistics of a smooth function change less from level to level as
/// the levels grow (the aliasing error vanishes; both levels of every step integrate the
/// order-4 basis exactly), while the hold-out error tends to the order-4 truncation error of
/// the function, a constant: it does not fall below 1e-4 of the std.
#[test]
fn level_changes_shrink_for_a_smooth_function() {
    let c = [1.0, 0.6, 0.3];
    let g = gp(3, 7);
    let vals = values(&g, |x| {
        x.iter().zip(c).map(|(x, c)| (c * x).exp()).product()
    });
    let s = steps(&g, &vals, 4);
    assert!(s.len() >= 2);
    let mut last_change = f64::INFINITY;
    for st in &s {
        let o = &st.outputs[0];
        let d = &o.change;
        let worst = d
            .mean_relative
            .max(d.std_relative)
            .max(d.first)
            .max(d.total);
        assert!(
            worst < last_change || worst < 1e-12,
            "level {}: {worst:e}",
            st.level
        );
        assert!(o.holdout > 1e-4, "level {}: {:e}", st.level, o.holdout);
        last_change = worst;
    }
}

/// The 1D Gauss-Patterson rules of 3 and 7 points integrate polynomials of degree 5 and 11
/// exactly (Patterson 1968), so the order-2 and order-5 bases are exact on them and the
/// next orders (degree 6 and 12 products) are not.
#[test]
fn gram_checks_follow_the_rules_degree() {
    let exact = |l: usize, orders| -> Vec<bool> {
        gram_checks(&gp(1, l), orders)
            .expect("checks")
            .iter()
            .map(|c| c.exact)
            .collect()
    };
    assert_eq!(exact(2, 1..=3), vec![true, true, false]);
    assert_eq!(exact(3, 4..=6), vec![true, true, false]);
    let c = gram_checks(&gp(3, 3), 3..=3).expect("checks");
    assert!(!c[0].exact && c[0].deviation > 1e-3 && c[0].terms == 20);
}
