//! Smolyak Gauss-Patterson grids: counts (SPEC §3), weights, exactness, nesting and keys.
#![allow(clippy::needless_range_loop)] // index notation mirrors the formulas

use pulsescope::uq::legendre::orthonormal_all;
use pulsescope::uq::quadrature::{gp_key_level, gp_node};
use pulsescope::uq::{Distribution, PointKey, Rule, SparseGrid, UqError};

fn gp(d: usize, l: usize) -> SparseGrid {
    SparseGrid::new(d, l, Rule::GaussPatterson).expect("valid grid")
}

/// Neumaier-compensated sum (the weights alternate in sign; a naive sum of the 2561 weights
/// of d = 6, l = 5 loses ~4e-13).
fn compensated_sum(v: &[f64]) -> f64 {
    let (mut s, mut c) = (0.0f64, 0.0f64);
    for &x in v {
        let t = s + x;
        c += if s.abs() >= x.abs() {
            (s - t) + x
        } else {
            (x - t) + s
        };
        s = t;
    }
    s + c
}

/// All multi-indices of total degree exactly `deg` in `d` variables.
fn degree_set(d: usize, deg: usize) -> Vec<Vec<usize>> {
    if d == 1 {
        return vec![vec![deg]];
    }
    let mut out = Vec::new();
    for a in 0..=deg {
        for mut rest in degree_set(d - 1, deg - a) {
            rest.insert(0, a);
            out.push(rest);
        }
    }
    out
}

/// Quadrature of the orthonormal tensor Legendre polynomial Phi_alpha (exact value: 1 for
/// alpha = 0, else 0).
fn quad_phi(g: &SparseGrid, alpha: &[usize]) -> f64 {
    let pmax = alpha.iter().copied().max().unwrap_or(0) + 1;
    let mut phi = vec![0.0; pmax];
    let terms: Vec<f64> = (0..g.len())
        .map(|k| {
            let mut v = g.weights()[k];
            for (j, &a) in alpha.iter().enumerate() {
                orthonormal_all(g.point(k)[j], &mut phi);
                v *= phi[a];
            }
            v
        })
        .collect();
    compensated_sum(&terms)
}

/// SPEC §3 / §4 point counts with level 1 the one-point grid.
#[test]
fn point_counts() {
    for (d, l, n) in [
        (3, 5, 351),
        (4, 5, 769),
        (6, 4, 545),
        (6, 5, 2561),
        (1, 7, 127),
        (3, 1, 1),
        (2, 2, 5),
        (2, 3, 17),
    ] {
        assert_eq!(gp(d, l).len(), n, "d = {d}, l = {l}");
        assert_eq!(SparseGrid::count(d, l, Rule::GaussPatterson), n as u128);
    }
}

#[test]
fn weights_sum_to_one() {
    for (d, l) in [(1, 4), (2, 6), (3, 5), (4, 5), (6, 4), (6, 5)] {
        let g = gp(d, l);
        let s = compensated_sum(g.weights());
        assert!(
            (s - 1.0).abs() < 1e-14,
            "d {d} l {l}: sum w - 1 = {:e}",
            s - 1.0
        );
    }
    // the Smolyak weights can be negative (SPEC §4): d = 3, l = 5 has 111 negative weights
    let neg = gp(3, 5).weights().iter().filter(|&&w| w < 0.0).count();
    assert_eq!(neg, 111);
}

/// d = 3, l = 5 integrates every polynomial of total degree <= 13 exactly and fails at 14
/// (e.g. Phi_(2,6,6), quadrature -1.58 against 0).
#[test]
fn exactness_d3_l5_total_degree_13() {
    let g = gp(3, 5);
    for deg in 0..=13 {
        for a in degree_set(3, deg) {
            let exact = if deg == 0 { 1.0 } else { 0.0 };
            let q = quad_phi(&g, &a);
            assert!((q - exact).abs() < 1e-12, "alpha {a:?}: {q:e}");
        }
    }
    let q = quad_phi(&g, &[2, 6, 6]);
    assert!((q + 1.5828).abs() < 1e-3, "Phi_(2,6,6): {q}");
}

/// The general guarantee: level l integrates total degree 2l - 1 exactly (Novak & Ritter 1999
/// for Smolyak on Gauss-type nested rules).
#[test]
fn exactness_2l_minus_1() {
    for (d, l) in [(2, 3), (2, 5), (4, 3), (6, 3), (6, 4)] {
        let g = gp(d, l);
        for deg in 1..2 * l {
            for a in degree_set(d, deg) {
                let q = quad_phi(&g, &a);
                assert!(q.abs() < 1e-12, "d {d} l {l} alpha {a:?}: {q:e}");
            }
        }
    }
}

/// Level l - 1 is the prefix of level l, bit for bit; keys are unique and index the nodes.
#[test]
fn nesting_and_keys() {
    for (d, lmax) in [(1, 7), (3, 6), (6, 5)] {
        let fine = gp(d, lmax);
        let mut seen = std::collections::HashSet::new();
        for k in 0..fine.len() {
            let key = &fine.keys()[k];
            assert!(seen.insert(key.clone()), "duplicate key {key}");
            for (j, &i) in key.as_slice().iter().enumerate() {
                assert_eq!(gp_node(i), Some(fine.point(k)[j]));
            }
            let level: usize = key
                .as_slice()
                .iter()
                .map(|&i| gp_key_level(i) - 1)
                .sum::<usize>()
                + 1;
            assert_eq!(level, fine.first_levels()[k]);
        }
        for l in 1..lmax {
            let coarse = gp(d, l);
            let n = coarse.len();
            assert_eq!(fine.new_at_level(l).end, n);
            assert_eq!(&fine.keys()[..n], coarse.keys());
            assert_eq!(&fine.points()[..n * d], coarse.points());
            assert_eq!(coarse.new_at_level(l), fine.new_at_level(l));
            let r = fine.new_at_level(l + 1);
            assert!(fine.first_levels()[r].iter().all(|&x| x == l + 1));
        }
        // within a level, points are ordered by key
        for l in 1..=lmax {
            let r = fine.new_at_level(l);
            assert!(fine.keys()[r].windows(2).all(|w| w[0] < w[1]));
        }
    }
    let g = gp(3, 2);
    assert_eq!(g.keys()[0], PointKey::new(&[63, 63, 63]));
    assert_eq!(g.index_of(&PointKey::new(&[31, 63, 63])), Some(1));
    assert_eq!(g.new_at_level(9), 0..0);
    let idx = g.key_index();
    assert!(g.keys().iter().enumerate().all(|(i, k)| idx[k] == i));
}

/// Gauss-Legendre tensor grid: n^d points, exact to degree 2n - 1 in each variable.
#[test]
fn gauss_legendre_tensor() {
    let g = SparseGrid::new(3, 4, Rule::GaussLegendre).expect("valid");
    assert_eq!(g.len(), 64);
    assert!((compensated_sum(g.weights()) - 1.0).abs() < 1e-15);
    assert!(quad_phi(&g, &[7, 7, 7]).abs() < 1e-13);
    assert!(quad_phi(&g, &[8, 0, 0]).abs() > 1e-3);
    assert_eq!(g.new_at_level(4), 0..64);
    assert_eq!(g.new_at_level(3), 0..0);
}

#[test]
fn physical_points_and_errors() {
    let g = gp(2, 2);
    let inputs = [
        Distribution::uniform(0.0, 10.0).expect("valid"),
        Distribution::unit_uniform(),
    ];
    let x = g.physical_points(&inputs).expect("two inputs");
    assert_eq!(&x[..2], &[5.0, 0.0]);
    assert!(g.physical_points(&inputs[..1]).is_err());
    assert!(matches!(
        SparseGrid::new(0, 3, Rule::GaussPatterson),
        Err(UqError::Dimension { .. })
    ));
    assert!(matches!(
        SparseGrid::new(3, 8, Rule::GaussPatterson),
        Err(UqError::Level { max: 7, .. })
    ));
    assert!(matches!(
        SparseGrid::new(3, 0, Rule::GaussPatterson),
        Err(UqError::Level { .. })
    ));
    assert!(matches!(
        SparseGrid::new(18, 7, Rule::GaussPatterson),
        Err(UqError::TooManyPoints { .. })
    ));
    assert!(matches!(
        SparseGrid::new(10, 100, Rule::GaussLegendre),
        Err(UqError::TooManyPoints { .. })
    ));
}
