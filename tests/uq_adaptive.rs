//! Dimension-adaptive sparse grids (Gerstner & Griebel 2003): the isotropic set against the
//! Smolyak grid, the chaos of an index set, refinement of an anisotropic function against its
//! exact Sobol' indices, determinism, the budget and bad parameters.

#[path = "common/close.rs"]
mod close;

use close::assert_close;
use pulsescope::uq::adaptive::{AdaptiveGrid, AdaptiveSettings, Batch, IndexSet, Stop};
use pulsescope::uq::pce::GRAM_TOLERANCE;
use pulsescope::uq::quadrature::gp_node;
use pulsescope::uq::{Basis, Projector, Rule, SparseGrid, UqError};

/// `f = exp(b . xi)` on [-1, 1]^6: smooth, anisotropic, with interactions.
const B: [f64; 6] = [2.0, 1.0, 0.5, 0.2, 0.1, 0.05];

fn exp_product(xi: &[f64]) -> f64 {
    xi.iter().zip(&B).map(|(x, b)| x * b).sum::<f64>().exp()
}

/// Exact first-order and total indices of `exp(b . xi)`, `xi_j ~ U(-1, 1)` independent (the
/// Sobol'-Hoeffding decomposition of a product, Sobol' 1993): with `M_j = E[e^{b_j xi}] =
/// sinh(b_j) / b_j` and `Q_j = E[e^{2 b_j xi}] = sinh(2 b_j) / (2 b_j)`,
/// `V = prod Q - prod M^2`, `V_j = (Q_j - M_j^2) prod_{i != j} M_i^2` and
/// `S_Tj = 1 - M_j^2 (prod_{i != j} Q_i - prod_{i != j} M_i^2) / V`.
fn exact_indices() -> (Vec<f64>, Vec<f64>) {
    let m: Vec<f64> = B.iter().map(|b| b.sinh() / b).collect();
    let q: Vec<f64> = B.iter().map(|b| (2.0 * b).sinh() / (2.0 * b)).collect();
    let others = |j: usize, f: &dyn Fn(usize) -> f64| -> f64 {
        (0..B.len()).filter(|&i| i != j).map(f).product()
    };
    let v = q.iter().product::<f64>() - m.iter().map(|m| m * m).product::<f64>();
    let first = (0..B.len())
        .map(|j| (q[j] - m[j] * m[j]) * others(j, &|i| m[i] * m[i]) / v)
        .collect();
    let total = (0..B.len())
        .map(|j| 1.0 - m[j] * m[j] * (others(j, &|i| q[i]) - others(j, &|i| m[i] * m[i])) / v)
        .collect();
    (first, total)
}

fn exp_batch(batch: &Batch<'_>) -> Result<Vec<Vec<f64>>, UqError> {
    Ok(batch
        .points
        .chunks_exact(6)
        .map(|x| vec![exp_product(x)])
        .collect())
}

/// Largest error of the first-order and total indices against the exact ones.
fn index_error(first: &[f64], total: &[f64]) -> f64 {
    let (f0, t0) = exact_indices();
    first
        .iter()
        .zip(&f0)
        .chain(total.iter().zip(&t0))
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}

/// The isotropic grid as a study fits it (`study::stats`): level `l`, the largest total order
/// whose discrete Gram matrix is the identity to `GRAM_TOLERANCE`; its runs and index error.
fn isotropic_error(level: usize) -> (usize, f64) {
    let g = SparseGrid::new(6, level, Rule::GaussPatterson).expect("valid grid");
    let values: Vec<f64> = g.points().chunks_exact(6).map(exp_product).collect();
    let pr = (0..=8)
        .rev()
        .map(|p| Projector::for_grid(Basis::total_degree(6, p).expect("order"), &g))
        .find_map(|pr| pr.ok().filter(|pr| pr.gram_deviation() <= GRAM_TOLERANCE))
        .expect("order 0 is resolved");
    let pce = pr
        .project(faer::MatRef::from_column_major_slice(&values, g.len(), 1))
        .expect("shape");
    let s = pce.output_statistics(0);
    (g.len(), index_error(&s.first, &s.total))
}

/// Reference: Smolyak's formula (`SparseGrid::new(d, l, GaussPatterson)`, itself tested
/// against exact Legendre moments in `uq_sparse_grid.rs`). The downward-closed set
/// `{ |k| - d + 1 <= l }` has the same points (keys and coordinates) and, to 1e-14, the same
/// combination weights.
#[test]
fn isotropic_set_is_the_smolyak_grid() {
    for (d, l) in [(1, 6), (2, 5), (3, 5), (4, 4), (6, 4)] {
        let set = IndexSet::isotropic(d, l).expect("valid set");
        let keys = set.keys();
        let weights = set.weights_of(&keys).expect("every point among the keys");
        let grid = SparseGrid::new(d, l, Rule::GaussPatterson).expect("valid grid");
        assert_eq!(keys.len(), grid.len(), "d = {d}, l = {l}");
        assert_eq!(set.point_count(), grid.len());
        let index = grid.key_index();
        for (key, w) in keys.iter().zip(&weights) {
            let k = index[key];
            assert_close(*w, grid.weights()[k], 0.0, 1e-14);
            for (&node, &x) in key.as_slice().iter().zip(grid.point(k)) {
                assert_eq!(gp_node(node), Some(x), "key {key}");
            }
        }
        let sum: f64 = weights.iter().sum();
        assert_close(sum, 1.0, 0.0, 1e-13);
    }
}

/// Reference: the combination coefficients of the Smolyak formula,
/// `(-1)^q C(d - 1, q)` for `q = l + d - 1 - |k| <= d - 1`, 0 otherwise (Wasilkowski &
/// Wozniakowski 1995).
#[test]
fn isotropic_combination_coefficients() {
    let (d, l) = (4usize, 4usize);
    let set = IndexSet::isotropic(d, l).expect("valid set");
    let binom = |n: i64, k: i64| (0..k).fold(1i64, |a, i| a * (n - i) / (i + 1));
    for (k, c) in set.combination_coefficients() {
        let q = (l + d - 1 - k.iter().map(|&v| usize::from(v)).sum::<usize>()) as i64;
        let expected = if q % 2 == 0 { 1 } else { -1 } * binom(d as i64 - 1, q);
        assert_eq!(c, expected, "k = {k:?}");
    }
}

/// Reference: exactness of the sparse pseudo-spectral projection on its basis's span
/// (Constantine, Eldred & Phipps 2012): on an anisotropic set the chaos of
/// `u = sum_alpha b_alpha Phi_alpha` over the basis returns every `b_alpha` to 1e-12, while a
/// degree one beyond the box in dimension 1 is not in the basis.
#[test]
fn chaos_reproduces_its_basis() {
    let set = IndexSet::from_indices(
        2,
        &[vec![1, 1], vec![2, 1], vec![3, 1], vec![1, 2], vec![2, 2]],
    )
    .expect("downward closed");
    let basis = set.basis().expect("basis");
    // boxes: (3, 1) -> alpha_1 <= 5; (2, 2) -> alpha <= (2, 2); (1, 2) -> alpha_2 <= 2
    assert!(basis.position(&[5, 0]).is_some() && basis.position(&[2, 2]).is_some());
    assert!(basis.position(&[6, 0]).is_none() && basis.position(&[3, 1]).is_none());
    let keys = set.keys();
    let b: Vec<f64> = (0..basis.len()).map(|t| 1.0 / (1.0 + t as f64)).collect();
    let values: Vec<f64> = keys
        .iter()
        .map(|key| {
            let x: Vec<f64> = key
                .as_slice()
                .iter()
                .map(|&i| gp_node(i).expect("node"))
                .collect();
            basis.evaluate(&x).iter().zip(&b).map(|(p, c)| p * c).sum()
        })
        .collect();
    let pce = set.project(&keys, &values, 1).expect("projection");
    for (t, &bt) in b.iter().enumerate() {
        assert_close(pce.coefficients()[(t, 0)], bt, 0.0, 1e-12);
    }
}

/// Reference: the exact Sobol' indices of `exp(b . xi)`, b = (2, 1, 0.5, 0.2, 0.1, 0.05)
/// (see `exact_indices`). The adaptive grid refines dimension 1 furthest and the last least,
/// and reaches every first-order and total index within 0.01 with fewer runs than the
/// isotropic grid fitted as a study fits it. From this test's output (`--nocapture`):
/// adaptive 117 runs (tolerance 3e-3, index error 6.1e-3); isotropic level 3, 97 runs: error
/// 5.8e-2; level 4, 545 runs: 6.6e-3, the first to reach 0.01.
#[test]
fn anisotropic_function_refines_the_important_direction() {
    let settings = AdaptiveSettings::new(3e-3, 2000).expect("settings");
    let grid = AdaptiveGrid::run(6, settings, exp_batch).expect("refinement");
    let s = grid.pce().expect("chaos").output_statistics(0);
    let err = index_error(&s.first, &s.total);
    let levels = grid.index_set().max_levels();
    println!(
        "adaptive: {} runs, {} generations, stop {:?}, estimate {:.2e}, max levels {levels:?}, \
         index error {err:.2e}",
        grid.len(),
        grid.generations().len(),
        grid.stop(),
        grid.error_estimate()
    );
    let (iso_runs, iso_err) = (1..=5)
        .map(isotropic_error)
        .inspect(|(n, e)| println!("isotropic: {n} runs, index error {e:.2e}"))
        .find(|&(_, e)| e <= 0.01)
        .expect("an isotropic level reaches 0.01");
    assert!(err <= 0.01, "adaptive index error {err}");
    assert!(iso_err <= 0.01);
    assert!(
        grid.len() < iso_runs,
        "adaptive {} runs, isotropic {iso_runs}",
        grid.len()
    );
    assert!(levels.windows(2).all(|w| w[0] >= w[1]), "levels {levels:?}");
    assert!(levels[0] > levels[5], "levels {levels:?}");
    // more indices of the set refine dimension 1 than dimension 6
    let per_dim = |j: usize| grid.index_set().iter().filter(|k| k[j] > 1).count();
    assert!(
        per_dim(0) > per_dim(5),
        "indices {} vs {}",
        per_dim(0),
        per_dim(5)
    );
    assert_eq!(grid.stop(), Some(Stop::Tolerance));
    // the chaos's mean is the sparse rule's (its weights on the recorded values)
    let quad: f64 = grid
        .weights()
        .iter()
        .zip(grid.values())
        .map(|(w, v)| w * v)
        .sum();
    assert_close(s.mean, quad, 1e-13, 0.0);
}

/// Three outputs of different scale and smoothness, so that the indicator's maximum over
/// outputs matters.
fn three_outputs(x: &[f64]) -> Vec<f64> {
    vec![
        exp_product(x),
        1e3 * (0.7 * x[0] + 0.2 * x[1]).exp(),
        (x[2] * x[3]).sin() * 1e-3 + x[1] * x[1],
    ]
}

/// Reference: the in-order refinement of `AdaptiveGrid::run`. Recording each generation's
/// points in a shuffled order, computed on 4 threads, gives the same bits: keys, generations,
/// weights, indicators and every chaos coefficient.
#[test]
fn shuffled_parallel_evaluation_gives_identical_bits() {
    let settings = AdaptiveSettings::new(1e-3, 600).expect("settings");
    let reference = AdaptiveGrid::run(6, settings, |b: &Batch<'_>| {
        Ok::<_, UqError>(b.points.chunks_exact(6).map(three_outputs).collect())
    })
    .expect("refinement");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(4)
        .build()
        .expect("pool");
    let mut rng = pulsescope::uq::rng::SplitMix64::new(7);
    let mut grid = AdaptiveGrid::start(6, settings).expect("start");
    while let Some(batch) = grid.pending() {
        let mut order: Vec<usize> = (0..batch.len()).collect();
        for i in (1..order.len()).rev() {
            let j = (rng.next_u64() % (i as u64 + 1)) as usize;
            order.swap(i, j);
        }
        let first = batch.first;
        let rows: Vec<(usize, Vec<f64>)> = pool.install(|| {
            use rayon::prelude::*;
            order
                .par_iter()
                .map(|&i| (first + i, three_outputs(&batch.points[i * 6..(i + 1) * 6])))
                .collect()
        });
        for (p, row) in rows {
            grid.record(p, &row).expect("record");
        }
    }
    assert!(reference.generations().len() > 5, "a real refinement");
    assert_eq!(grid.keys(), reference.keys());
    assert_eq!(grid.generations(), reference.generations());
    assert_eq!(grid.stop(), reference.stop());
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(grid.weights()), bits(reference.weights()));
    let eta = |g: &AdaptiveGrid| g.active().values().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(eta(&grid), eta(&reference));
    assert_eq!(
        grid.error_estimate().to_bits(),
        reference.error_estimate().to_bits()
    );
    let (a, b) = (grid.pce().expect("chaos"), reference.pce().expect("chaos"));
    assert_eq!(a.basis(), b.basis());
    for o in 0..3 {
        let ca: Vec<f64> = a.coefficients().col(o).iter().copied().collect();
        let cb: Vec<f64> = b.coefficients().col(o).iter().copied().collect();
        assert_eq!(bits(&ca), bits(&cb), "output {o}");
    }
}

/// Reference: the budget is a hard limit on runs. With an unreachable tolerance the
/// refinement stops for the budget, at most that many points, and each earlier generation's
/// points are a prefix, ordered by key within a generation.
#[test]
fn budget_is_respected_and_generations_are_prefixes() {
    for budget in [1, 2, 40, 333] {
        let settings = AdaptiveSettings::new(1e-12, budget).expect("settings");
        let grid = AdaptiveGrid::run(6, settings, exp_batch).expect("refinement");
        assert_eq!(grid.stop(), Some(Stop::Budget), "budget {budget}");
        assert!(
            grid.len() <= budget,
            "{} runs > budget {budget}",
            grid.len()
        );
        let mut end = 0;
        for g in grid.generations() {
            assert_eq!(g.points.start, end);
            end = g.points.end;
            let keys = &grid.keys()[g.points.clone()];
            assert!(keys.windows(2).all(|w| w[0] < w[1]));
        }
        assert_eq!(end, grid.len());
        assert_eq!(grid.weights().len(), grid.len());
    }
}

/// Reference: the refinement is a deterministic sequence, so a stop for a smaller budget or a
/// looser tolerance is a prefix of the longer refinement: the same generations and keys (what
/// a study resumed with a larger budget or a tighter tolerance relies on).
#[test]
fn smaller_budget_or_looser_tolerance_is_a_prefix() {
    let run = |tolerance: f64, budget: usize| {
        let settings = AdaptiveSettings::new(tolerance, budget).expect("settings");
        AdaptiveGrid::run(6, settings, exp_batch).expect("refinement")
    };
    let long = run(1e-4, 1000);
    for short in [run(1e-4, 60), run(1e-2, 1000)] {
        let n = short.generations().len();
        assert!(n > 3 && n < long.generations().len(), "{n} generations");
        // the short run's last generation is complete in both
        assert_eq!(short.generations(), &long.generations()[..n]);
        assert_eq!(short.keys(), &long.keys()[..short.len()]);
    }
}

/// Reference: the error convention of the UQ layer (the field, the value, what is allowed).
#[test]
fn bad_parameters_are_errors_naming_field_and_value() {
    for t in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let e = AdaptiveSettings::new(t, 100).expect_err("bad tolerance");
        let msg = e.to_string();
        assert!(
            msg.contains("tolerance") && msg.contains(&t.to_string()),
            "{msg}"
        );
        assert!(msg.contains("> 0"), "{msg}");
    }
    for b in [0usize, 1_000_001] {
        let msg = AdaptiveSettings::new(1e-3, b)
            .expect_err("bad budget")
            .to_string();
        assert!(
            msg.contains("budget") && msg.contains(&b.to_string()),
            "{msg}"
        );
    }
    // settings built field by field are checked again
    let raw = AdaptiveSettings {
        tolerance: -2.0,
        budget: 10,
    };
    let msg = AdaptiveGrid::start(3, raw)
        .expect_err("checked")
        .to_string();
    assert!(msg.contains("tolerance") && msg.contains("-2"), "{msg}");
    let ok = AdaptiveSettings::new(1e-3, 10).expect("settings");
    assert!(AdaptiveGrid::start(0, ok).is_err());
    // records outside the pending generation, twice, with the wrong shape or not finite
    let mut grid = AdaptiveGrid::start(2, ok).expect("start");
    assert!(grid.record(1, &[1.0]).is_err());
    assert!(grid.record(0, &[f64::NAN]).is_err());
    grid.record(0, &[1.0, 2.0]).expect("first record");
    let pending = grid.pending().expect("second generation").first;
    assert_eq!(pending, 1);
    let msg = grid.record(1, &[1.0]).expect_err("shape").to_string();
    assert!(msg.contains("expected 2, found 1"), "{msg}");
    assert!(grid.record(0, &[1.0, 2.0]).is_err(), "already recorded");
    // a set that is not downward closed names the index
    let msg = IndexSet::from_indices(2, &[vec![1, 1], vec![1, 3]])
        .expect_err("not closed")
        .to_string();
    assert!(
        msg.contains("[1, 3]") && msg.contains("downward-closed"),
        "{msg}"
    );
    // a basis of any terms needs the constant term, each term once
    let msg = Basis::from_terms(2, &[vec![1, 0]])
        .expect_err("no constant")
        .to_string();
    assert!(msg.contains("constant term"), "{msg}");
    let msg = Basis::from_terms(2, &[vec![0, 0], vec![0, 1], vec![0, 1]])
        .expect_err("twice")
        .to_string();
    assert!(msg.contains("[0, 1] twice"), "{msg}");
}

/// While a generation is pending, the chaos is that of the evaluated generations: for
/// f = 1 + x_1 + x_2^2 on [-1, 1]^2 (uniform), after the root and its neighbours (2, 1),
/// (1, 2) — rules exact to degree 5 in each direction — the mean is 1 + 1/3 and the variance
/// Var(x_1) + Var(x_2^2) = 1/3 + 4/45, exactly (1e-12), with the next generation's points
/// still without values; the same projection through [`Projector::from_map`] of the
/// [`IndexSet::projection_matrix`] gives the same coefficients' statistics.
#[test]
fn chaos_of_the_evaluated_generations_while_one_is_pending() {
    let settings = AdaptiveSettings::new(1e-12, 100).expect("settings");
    let mut grid = AdaptiveGrid::start(2, settings).expect("grid");
    let f = |x: &[f64]| 1.0 + x[0] + x[1] * x[1];
    for _ in 0..2 {
        let batch = grid.pending().expect("pending");
        let (first, rows): (usize, Vec<f64>) =
            (batch.first, batch.points.chunks_exact(2).map(f).collect());
        for (i, v) in rows.iter().enumerate() {
            grid.record(first + i, &[*v]).expect("record");
        }
    }
    assert!(grid.pending().is_some(), "a third generation is pending");
    let n = grid.weights().len();
    assert_eq!(
        n, 5,
        "the root and the 2 + 2 new points of (2, 1) and (1, 2)"
    );
    let st = &grid.pce().expect("chaos").statistics()[0];
    assert_close(st.mean, 4.0 / 3.0, 1e-12, 1e-12);
    assert_close(st.variance, 1.0 / 3.0 + 4.0 / 45.0, 1e-12, 1e-12);
    let evaluated: Vec<Vec<u8>> = vec![vec![1, 1], vec![2, 1], vec![1, 2]];
    let set = IndexSet::from_indices(2, &evaluated).expect("evaluated set");
    let (basis, map) = set.projection_matrix(&grid.keys()[..n]).expect("map");
    let pr = Projector::from_map(basis, map, &grid.points()[..2 * n]).expect("projector");
    assert!(
        pr.gram_deviation() <= GRAM_TOLERANCE,
        "{}",
        pr.gram_deviation()
    );
    let values: Vec<f64> = grid.points()[..2 * n].chunks_exact(2).map(f).collect();
    let pce = pr
        .project(faer::MatRef::from_row_major_slice(&values, n, 1))
        .expect("project");
    let st2 = &pce.statistics()[0];
    assert_close(st2.mean, st.mean, 1e-12, 1e-12);
    assert_close(st2.variance, st.variance, 1e-12, 1e-12);
}
