//! Per-artery and per-group statistics of a study, level by level.
//!
//! Each finished sample gives one output vector: for every kept quantity of interest q (in the
//! case's order) its value at every artery's midpoint, then the group averages:
//!
//! ```text
//! y = [ q_1(artery_1..artery_N), ..., q_K(artery_1..artery_N),
//!       q_1(group_1..group_G),   ..., q_K(group_1..group_G) ]
//! group value  q(g) = (1/|g|) sum_{a in g} q(a)          (per sample, then projected)
//! ```
//!
//! At level l the first `n_l` samples (the level-l grid is a prefix of the target grid) are
//! projected on the orthonormal Legendre basis of total order `P_l`: the case's order, or the
//! largest order the level-l grid resolves (discrete Gram matrix = identity to 1e-10) if that
//! is lower, so that low levels still give honest (lower-order) estimates. Mean, std, Sobol'
//! first/second/total indices and input correlations follow from the coefficients
//! ([`crate::uq::sobol`]). The level-to-level change is [`StatisticsDiff`] between the previous
//! complete level and this one.
//!
//! A group's statistics are those of the group-averaged quantity (so its Sobol' indices are
//! proper indices of one output); `artery_std_mean` is the plain average of the arteries' own
//! standard deviations, the other reading of "std averaged over a group".

use super::id::{FailedPoint, StudyId};
use crate::analysis::Qoi;
use crate::network::Network;
use crate::uq::adaptive::IndexSet;
use crate::uq::pce::{Projector, GRAM_TOLERANCE};
use crate::uq::quadrature::gp_degree;
use crate::uq::{Basis, OutputStatistics, Pce, Rule, SparseGrid, StatisticsDiff, UqError};
use serde::{Deserialize, Serialize};

/// Where an artery sits in the tree, for plots along arterial paths.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArteryInfo {
    /// Index in the network's vessels.
    pub vessel: usize,
    /// User id (1..55 in network55).
    pub id: u32,
    pub name: String,
    pub group: String,
    /// Distance along the tree from the aortic root (inlet) to the artery's midpoint [m]:
    /// the lengths of every ancestor plus half its own.
    pub path_distance_m: f64,
    /// Bifurcation generation: number of junctions between the root and the artery.
    pub generation: usize,
}

/// Path distance and generation of every artery (network order). A vessel fed by a junction
/// with several incoming vessels follows the first one.
pub fn artery_info(net: &Network) -> Vec<ArteryInfo> {
    let n = net.vessels.len();
    let mut start_dist = vec![0.0; n];
    let mut generation = vec![0usize; n];
    // Topological order: parents come first.
    for i in 0..n {
        if let Some(p) = net.parent(i) {
            start_dist[i] = start_dist[p] + net.vessels[p].length_m;
            generation[i] = generation[p] + 1;
        }
    }
    net.vessels
        .iter()
        .enumerate()
        .map(|(i, v)| ArteryInfo {
            vessel: i,
            id: v.id,
            name: v.name.clone(),
            group: net.group_name(i),
            path_distance_m: start_dist[i] + 0.5 * v.length_m,
            generation: generation[i],
        })
        .collect()
}

/// Statistics of one quantity at one artery or group (SI units of [`Qoi::si_unit`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct QoiStatistics {
    pub qoi: Qoi,
    /// Mean, variance, std, Sobol' first / second / total, correlations with the inputs.
    #[serde(flatten)]
    pub stats: OutputStatistics,
    /// Change against the previous complete level (`None` at the first one).
    pub change: Option<StatisticsDiff>,
}

/// Statistics of one artery.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ArteryStatistics {
    #[serde(flatten)]
    pub info: ArteryInfo,
    /// One entry per kept quantity, in the case's order.
    pub quantities: Vec<QoiStatistics>,
}

/// Statistics of one group's averaged quantities.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GroupStatistics {
    pub name: String,
    /// User ids of the member arteries.
    pub arteries: Vec<u32>,
    pub quantities: Vec<QoiStatistics>,
    /// Per quantity (case order): the average of the member arteries' standard deviations.
    pub artery_std_mean: Vec<f64>,
}

/// The statistics of a study at one (complete) level.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LevelStatistics {
    pub study: StudyId,
    /// Level of the grid these statistics use.
    pub level: usize,
    /// Grid points (= samples) used.
    pub points: usize,
    /// Total order of the polynomial chaos used at this level (the case's order unless the
    /// grid cannot resolve it).
    pub order: usize,
    /// Input names, the order of Sobol' and correlation vectors.
    pub inputs: Vec<String>,
    /// Level the change is measured against (the previous complete level).
    pub change_from_level: Option<usize>,
    pub arteries: Vec<ArteryStatistics>,
    pub groups: Vec<GroupStatistics>,
}

/// Completion of one level of the grid.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LevelStatus {
    pub level: usize,
    /// Points of the level-l grid (cumulative).
    pub points: usize,
    /// Of those, finished without failure.
    pub ok: usize,
    /// Of those, failed.
    pub failed: usize,
    /// Every point finished without failure.
    pub complete: bool,
    /// PCE order this level's grid resolves (capped by the case's).
    pub order: usize,
}

/// Everything a report shows: per-level completion and the statistics of the last complete
/// level (with its change from the previous complete level).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StudyStatistics {
    pub study: StudyId,
    pub target_level: usize,
    pub levels: Vec<LevelStatus>,
    /// Every point of the target grid finished (ok or failed).
    pub finished: bool,
    pub failures: Vec<FailedPoint>,
    /// Statistics of the last complete level, if any.
    pub statistics: Option<LevelStatistics>,
}

/// What the statistics are computed from: the layout of the output vectors and the grid.
#[derive(Clone, Debug)]
pub struct StatsContext {
    pub study: StudyId,
    pub inputs: Vec<String>,
    pub quantities: Vec<Qoi>,
    pub arteries: Vec<ArteryInfo>,
    /// Group names and member vessel indices (groups without members are left out).
    pub groups: Vec<(String, Vec<usize>)>,
    /// Case PCE order.
    pub order: usize,
    /// The target grid (of an adaptive study: its points so far, generation `g` as level
    /// `g + 1`, [`crate::uq::adaptive::AdaptiveGrid::as_grid`]).
    pub grid: SparseGrid,
    /// An adaptive study's index sets: those each generation added (`None`: the isotropic
    /// grid). Its level `l` is then the set of generations `0..l`, projected by the sparse
    /// pseudo-spectral map of [`crate::uq::adaptive`], of the order of its terms.
    pub adaptive: Option<Vec<Vec<Vec<u8>>>>,
}

/// A level's projection.
#[derive(Clone, Debug)]
pub struct LevelFit {
    pub level: usize,
    pub order: usize,
    pub points: usize,
    pub pce: Pce,
}

impl StatsContext {
    /// Builds the context; groups from the network's report groups.
    pub fn new(
        study: StudyId,
        inputs: Vec<String>,
        quantities: Vec<Qoi>,
        net: &Network,
        order: usize,
        grid: SparseGrid,
    ) -> Self {
        let groups = net
            .groups
            .iter()
            .enumerate()
            .map(|(g, grp)| {
                let members: Vec<usize> = net
                    .vessels
                    .iter()
                    .enumerate()
                    .filter(|(_, v)| v.group == g)
                    .map(|(i, _)| i)
                    .collect();
                (grp.name.clone(), members)
            })
            .filter(|(_, m)| !m.is_empty())
            .collect();
        StatsContext {
            study,
            inputs,
            quantities,
            arteries: artery_info(net),
            groups,
            order,
            grid,
            adaptive: None,
        }
    }

    /// Length of an output vector.
    pub fn n_outputs(&self) -> usize {
        self.quantities.len() * (self.arteries.len() + self.groups.len())
    }

    /// The case index of quantity `qoi` (the `q` of the columns), if the case keeps it.
    pub fn quantity_index(&self, qoi: Qoi) -> Option<usize> {
        self.quantities.iter().position(|&x| x == qoi)
    }

    /// Output column of quantity `q` (case index) at artery `a` (vessel index).
    pub fn artery_column(&self, q: usize, a: usize) -> usize {
        q * self.arteries.len() + a
    }

    /// Output column of quantity `q` (case index) for group `g`.
    pub fn group_column(&self, q: usize, g: usize) -> usize {
        self.quantities.len() * self.arteries.len() + q * self.groups.len() + g
    }

    /// The output vector of one sample from its per-quantity artery values
    /// (`values[q][a]`, case order, network order).
    pub fn output_vector(&self, values: &[Vec<f64>]) -> Vec<f64> {
        let mut y = Vec::with_capacity(self.n_outputs());
        for v in values {
            y.extend_from_slice(v);
        }
        for v in values {
            for (_, members) in &self.groups {
                let s: f64 = members.iter().map(|&i| v[i]).sum();
                y.push(s / members.len() as f64);
            }
        }
        y
    }

    /// Cumulative grid size at level l (1..=target).
    pub fn points_at(&self, level: usize) -> usize {
        self.grid.new_at_level(level).end
    }

    /// The largest total order `<= self.order` that the level-l grid resolves, and its
    /// projector.
    pub fn projector(&self, level: usize) -> Result<(usize, Projector), UqError> {
        if let Some(set) = self.adaptive_set(level)? {
            let n = self.points_at(level);
            let (basis, map) = set.projection_matrix(&self.grid.keys()[..n])?;
            let order = basis.order();
            let d = self.grid.dim();
            let pr = Projector::from_map(basis, map, &self.grid.points()[..n * d])?;
            return Ok((order, pr));
        }
        let g = SparseGrid::new(self.grid.dim(), level, Rule::GaussPatterson)?;
        let mut last_err = None;
        for p in (0..=self.order).rev() {
            let pr = Projector::for_grid(Basis::total_degree(self.grid.dim(), p)?, &g)?;
            if pr.gram_deviation() <= GRAM_TOLERANCE {
                return Ok((p, pr));
            }
            last_err = Some(pr.ensure_resolved());
        }
        match last_err {
            Some(Err(e)) => Err(e),
            _ => Err(UqError::Invalid {
                what: "grid",
                value: format!("level {level}"),
                allowed: "a grid that resolves at least order 0",
            }),
        }
    }

    /// The index set of an adaptive study's level (generations `0..level`), `None` for an
    /// isotropic study.
    fn adaptive_set(&self, level: usize) -> Result<Option<IndexSet>, UqError> {
        let Some(gens) = &self.adaptive else {
            return Ok(None);
        };
        let added: Vec<Vec<u8>> = gens[..level.min(gens.len())].concat();
        IndexSet::from_indices(self.grid.dim(), &added).map(Some)
    }

    /// The order of the chaos at a level: [`StatsContext::projector`]'s, without projecting
    /// for an adaptive study (the largest total degree of its index set's terms: the box of
    /// index `k` reaches `sum_j floor(p(k_j) / 2)`, `p` the Gauss-Patterson exactness).
    pub fn order_at(&self, level: usize) -> Result<usize, UqError> {
        let Some(gens) = &self.adaptive else {
            return Ok(self.projector(level)?.0);
        };
        let box_order =
            |k: &Vec<u8>| -> usize { k.iter().map(|&l| gp_degree(usize::from(l)) / 2).sum() };
        Ok(gens[..level.min(gens.len())]
            .iter()
            .flatten()
            .map(box_order)
            .max()
            .unwrap_or(0))
    }

    /// Projects the first `points_at(level)` rows (`rows[k]` = output vector of point k).
    pub fn fit(&self, level: usize, rows: &[&[f64]]) -> Result<LevelFit, UqError> {
        let n = self.points_at(level);
        let (order, pr) = self.projector(level)?;
        if rows.len() < n {
            return Err(UqError::Shape {
                what: "finished samples of the level",
                expected: n,
                found: rows.len(),
            });
        }
        let m = self.n_outputs();
        let mat = faer::Mat::<f64>::from_fn(n, m, |k, j| rows[k][j]);
        let pce = pr.project(mat.as_ref())?;
        Ok(LevelFit {
            level,
            order,
            points: n,
            pce,
        })
    }

    /// Statistics of a fit, with the change from the previous complete level's statistics.
    pub fn level_statistics(
        &self,
        fit: &LevelFit,
        previous: Option<(usize, &[OutputStatistics])>,
    ) -> (LevelStatistics, Vec<OutputStatistics>) {
        let all = fit.pce.statistics();
        let entry = |col: usize, q: usize| QoiStatistics {
            qoi: self.quantities[q],
            stats: all[col].clone(),
            change: previous.map(|(_, prev)| StatisticsDiff::between(&prev[col], &all[col])),
        };
        let arteries = self
            .arteries
            .iter()
            .enumerate()
            .map(|(a, info)| ArteryStatistics {
                info: info.clone(),
                quantities: (0..self.quantities.len())
                    .map(|q| entry(self.artery_column(q, a), q))
                    .collect(),
            })
            .collect();
        let groups = self
            .groups
            .iter()
            .enumerate()
            .map(|(g, (name, members))| GroupStatistics {
                name: name.clone(),
                arteries: members.iter().map(|&i| self.arteries[i].id).collect(),
                quantities: (0..self.quantities.len())
                    .map(|q| entry(self.group_column(q, g), q))
                    .collect(),
                artery_std_mean: (0..self.quantities.len())
                    .map(|q| {
                        members
                            .iter()
                            .map(|&i| all[self.artery_column(q, i)].std)
                            .sum::<f64>()
                            / members.len() as f64
                    })
                    .collect(),
            })
            .collect();
        (
            LevelStatistics {
                study: self.study,
                level: fit.level,
                points: fit.points,
                order: fit.order,
                inputs: self.inputs.clone(),
                change_from_level: previous.map(|(l, _)| l),
                arteries,
                groups,
            },
            all,
        )
    }
}

/// What is known of one grid point.
#[derive(Clone, Debug, PartialEq)]
pub enum PointResult {
    /// Not run yet.
    Missing,
    /// The output vector ([`StatsContext::output_vector`]).
    Ok(Vec<f64>),
    Failed(FailedPoint),
}

/// Level completion, the failures, and the statistics of the last complete level (with the
/// change from the complete level before it). `points[k]` is point k of the target grid.
pub fn study_statistics(
    ctx: &StatsContext,
    points: &[PointResult],
) -> Result<StudyStatistics, UqError> {
    let target = ctx.grid.level();
    let mut levels = Vec::new();
    for l in 1..=target {
        let n = ctx.points_at(l);
        let slice = &points[..n.min(points.len())];
        let ok = slice
            .iter()
            .filter(|p| matches!(p, PointResult::Ok(_)))
            .count();
        let failed = slice
            .iter()
            .filter(|p| matches!(p, PointResult::Failed(_)))
            .count();
        levels.push(LevelStatus {
            level: l,
            points: n,
            ok,
            failed,
            complete: ok == n,
            order: ctx.order_at(l)?,
        });
    }
    // The statistics of the last complete level, with the change from the one before it
    // (only these two are fitted: an adaptive study has many levels).
    let complete: Vec<usize> = levels
        .iter()
        .filter(|s| s.complete)
        .map(|s| s.level)
        .collect();
    let mut prev: Option<(usize, Vec<OutputStatistics>)> = None;
    let mut best = None;
    for &l in &complete[complete.len().saturating_sub(2)..] {
        let rows: Vec<&[f64]> = points[..ctx.points_at(l)]
            .iter()
            .filter_map(|p| match p {
                PointResult::Ok(v) => Some(v.as_slice()),
                _ => None,
            })
            .collect();
        let fit = ctx.fit(l, &rows)?;
        let (st, all) = ctx.level_statistics(&fit, prev.as_ref().map(|(l, v)| (*l, &v[..])));
        prev = Some((l, all));
        best = Some(st);
    }
    let failures = points
        .iter()
        .filter_map(|p| match p {
            PointResult::Failed(f) => Some(f.clone()),
            _ => None,
        })
        .collect();
    Ok(StudyStatistics {
        study: ctx.study,
        target_level: target,
        finished: points.iter().all(|p| !matches!(p, PointResult::Missing)),
        levels,
        failures,
        statistics: best,
    })
}
