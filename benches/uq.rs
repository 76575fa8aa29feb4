//! UQ engine benchmarks (targets from the issue: design d = 6 level 5 under 10 ms; order-3
//! projection of 55 x 3 outputs on its 2561 points with all Sobol' indices under 100 ms).
//!
//! Run: `cargo bench --bench uq`.

use divan::{black_box, Bencher};
use faer::MatRef;
use pulsescope::uq::{Basis, KarhunenLoeve, Kernel, Projector, Rule, SparseGrid};

fn main() {
    divan::main();
}

/// Smolyak Gauss-Patterson grid, d = 6, level 5 (2561 points, SPEC §3).
#[divan::bench]
fn design_d6_l5() -> SparseGrid {
    SparseGrid::new(black_box(6), black_box(5), Rule::GaussPatterson).expect("valid")
}

/// d = 3, level 5 (351 points, the inflow case).
#[divan::bench]
fn design_d3_l5() -> SparseGrid {
    SparseGrid::new(black_box(3), black_box(5), Rule::GaussPatterson).expect("valid")
}

/// Synthetic outputs: 55 arteries x 3 quantities, smooth in the 6 inputs.
fn outputs(grid: &SparseGrid, n_out: usize) -> Vec<f64> {
    let mut v = Vec::with_capacity(grid.len() * n_out);
    for k in 0..grid.len() {
        let x = grid.point(k);
        for o in 0..n_out {
            let c = 0.1 + 0.01 * o as f64;
            v.push((c * x[0] + 0.5 * x[1]).exp() * (1.0 + 0.2 * x[2] * x[3]) + x[4] - 0.3 * x[5]);
        }
    }
    v
}

/// Order-3 chaos (84 terms) of 165 outputs on the d = 6, level 5 grid: design matrix, Gram
/// check, one projection matmul, and mean / variance / first, second, total Sobol' indices /
/// correlations of every output.
#[divan::bench]
fn projection_and_sobol_d6_l5_p3_165_outputs(bencher: Bencher) {
    let grid = SparseGrid::new(6, 5, Rule::GaussPatterson).expect("valid");
    let values = outputs(&grid, 165);
    bencher.bench_local(|| {
        let basis = Basis::total_degree(6, 3).expect("valid");
        let p = Projector::for_grid(basis, &grid).expect("shapes");
        p.ensure_resolved().expect("level 5 resolves order 3");
        let pce = p
            .project(MatRef::from_row_major_slice(&values, grid.len(), 165))
            .expect("shapes");
        black_box(pce.statistics())
    });
}

/// The projection alone, on a prepared projector (a study's per-refresh cost).
#[divan::bench]
fn projection_only_d6_l5_p3_165_outputs(bencher: Bencher) {
    let grid = SparseGrid::new(6, 5, Rule::GaussPatterson).expect("valid");
    let values = outputs(&grid, 165);
    let p = Projector::for_grid(Basis::total_degree(6, 3).expect("valid"), &grid).expect("ok");
    bencher.bench_local(|| {
        black_box(
            p.project(MatRef::from_row_major_slice(&values, grid.len(), 165))
                .expect("shapes"),
        )
    });
}

/// Karhunen-Loève of the SPEC §3 kernel with 64 Nyström nodes.
#[divan::bench]
fn kl_gaussian_64_nodes() -> KarhunenLoeve {
    KarhunenLoeve::new(
        Kernel::Gaussian { corr_length: 0.15 },
        0.0,
        0.45,
        black_box(64),
    )
    .expect("valid")
}

/// The study surrogate of the proximal-distal case at level 4 (545 points, 6 inputs, order 3,
/// 5 quantities x (55 arteries + groups)) on synthetic outputs: the fit from the point results
/// (what the workbench does once per completed level) and one prediction (what `predict` and
/// the scan mode do per key press).
mod surrogate {
    use divan::{black_box, Bencher};
    use pulsescope::study::stats::PointResult;
    use pulsescope::study::surrogate::Surrogate;
    use pulsescope::study::{case, Study};

    fn setup() -> (Study, Vec<PointResult>) {
        let c = case::resolve("proximal-distal").expect("case");
        let study = Study::new(c, Some(4)).expect("study");
        let m = study.ctx.n_outputs();
        let pts = (0..study.grid.len())
            .map(|k| {
                let x = study.grid.point(k);
                PointResult::Ok(
                    (0..m)
                        .map(|j| (0.1 * x[0] + 0.01 * j as f64 * x[1]).exp() + x[3] * x[4])
                        .collect(),
                )
            })
            .collect();
        (study, pts)
    }

    #[divan::bench]
    fn fit_pd_l4(bencher: Bencher) {
        let (study, pts) = setup();
        bencher.bench_local(|| Surrogate::from_points(black_box(&study), black_box(&pts)));
    }

    #[divan::bench]
    fn predict_pd_l4(bencher: Bencher) {
        let (study, pts) = setup();
        let sur = Surrogate::from_points(&study, &pts).expect("fit");
        let given = vec![("T".to_string(), 0.8), ("xi1".to_string(), 0.5)];
        bencher.bench_local(|| sur.predict(black_box(&given)));
    }
}
