//! Read access to the studies for the criteria, recording which (study, quantity, artery)
//! each finding reads, so that its convergence column checks exactly those.
//!
//! Notation of PAPER_FINDINGS.md: E(q,a) = [`View::mean`], sd(q,a) = [`View::sd`], S_X(q,a) =
//! [`View::s`], ρ_X(q,a) = [`View::rho`], I(q,a) = 1 - Σ_X S_X(q,a) = [`View::interaction`];
//! a group mean is ⟨E⟩ over the group, a group std ⟨sd⟩ over it, the pooled group std
//! sqrt(⟨sd²⟩_g + var_g(E)) (population variance); v_nom = the surrogate at every input's mean.

use super::check::{mean, population_variance, Scored, Unscorable};
use super::data::{Level, Stat, Studies, Study, Tag};
use super::sets::Group;
use crate::analysis::Qoi;
use crate::study::case::Parameter;
use std::cell::RefCell;
use std::collections::BTreeSet;

/// An input of the paper, by its role (found in a study through its parameter).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum X {
    T,
    Qmean,
    Qmax,
    /// KL variable xi_k, k = 1, 2, 3.
    Xi(usize),
}

impl X {
    pub const INFLOW: [X; 3] = [X::T, X::Qmean, X::Qmax];
    pub const MODES: [X; 3] = [X::Xi(1), X::Xi(2), X::Xi(3)];

    pub fn label(self) -> String {
        match self {
            X::T => "T".into(),
            X::Qmean => "Qmean".into(),
            X::Qmax => "Qmax".into(),
            X::Xi(k) => format!("xi{k}"),
        }
    }

    /// Whether the study input with parameter `p` is this input.
    pub fn is(self, p: &Parameter) -> bool {
        match p {
            Parameter::Period => self == X::T,
            Parameter::QMean => self == X::Qmean,
            Parameter::QMax => self == X::Qmax,
            Parameter::C0 { .. } | Parameter::Setting(_) => false,
            Parameter::KlMode { mode } => self == X::Xi(mode + 1),
        }
    }
}

/// A group statistic: the group mean ⟨E⟩ or the group std ⟨sd⟩.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GroupStat {
    Mean,
    Std,
}

impl GroupStat {
    pub fn of(self, v: &View, q: Qoi, g: Group) -> Scored<f64> {
        match self {
            GroupStat::Mean => v.group_mean(q, g),
            GroupStat::Std => v.group_std(q, g),
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            GroupStat::Mean => "⟨E⟩",
            GroupStat::Std => "⟨sd⟩",
        }
    }
}

/// One statistic read: which study, quantity and artery.
pub type Used = (Tag, Qoi, u32);

/// The studies with a record of what was read.
pub struct Scope<'a> {
    pub studies: &'a Studies,
    used: RefCell<BTreeSet<Used>>,
}

impl<'a> Scope<'a> {
    pub fn new(studies: &'a Studies) -> Self {
        Scope {
            studies,
            used: RefCell::new(BTreeSet::new()),
        }
    }

    /// The study `t` at its scoring level.
    pub fn view(&self, t: Tag) -> Scored<View<'_>> {
        let study = self.studies.get(t).ok_or_else(|| {
            Unscorable::new(format!("no {} study ({}) given", t.name(), t.case()))
        })?;
        Ok(View {
            used: &self.used,
            tag: t,
            study,
            level: study.scoring(),
        })
    }

    /// What was read since the last call, and a fresh record.
    pub fn take_used(&self) -> Vec<Used> {
        std::mem::take(&mut *self.used.borrow_mut())
            .into_iter()
            .collect()
    }
}

/// One study at one level.
#[derive(Clone, Copy)]
pub struct View<'a> {
    used: &'a RefCell<BTreeSet<Used>>,
    pub tag: Tag,
    pub study: &'a Study,
    pub level: &'a Level,
}

impl<'a> View<'a> {
    /// The statistics of `q` at artery `id` (recorded as read).
    pub fn stat(&self, q: Qoi, id: u32) -> Scored<&'a Stat> {
        let a = self.level.artery(id).ok_or_else(|| {
            Unscorable::new(format!("the {} study has no artery {id}", self.tag.name()))
        })?;
        let s = a.stat(q).ok_or_else(|| {
            Unscorable::new(format!(
                "the {} study does not keep {} (case [output] quantities)",
                self.tag.name(),
                q.name()
            ))
        })?;
        self.used.borrow_mut().insert((self.tag, q, id));
        Ok(s)
    }

    pub fn mean(&self, q: Qoi, id: u32) -> Scored<f64> {
        Ok(self.stat(q, id)?.mean)
    }

    pub fn sd(&self, q: Qoi, id: u32) -> Scored<f64> {
        Ok(self.stat(q, id)?.std)
    }

    /// CV = sd / |E|.
    pub fn cv(&self, q: Qoi, id: u32) -> Scored<f64> {
        let s = self.stat(q, id)?;
        Ok(s.std / s.mean.abs())
    }

    /// Index of input `x` in the study's input order.
    pub fn input(&self, x: X) -> Scored<usize> {
        self.study
            .inputs
            .iter()
            .position(|i| x.is(&i.parameter))
            .ok_or_else(|| {
                Unscorable::new(format!(
                    "the {} study has no input {}",
                    self.tag.name(),
                    x.label()
                ))
            })
    }

    /// S_X(q, a), the first-order index.
    pub fn s(&self, x: X, q: Qoi, id: u32) -> Scored<f64> {
        let i = self.input(x)?;
        Ok(self.stat(q, id)?.first[i])
    }

    /// ρ_X(q, a), the correlation with input X.
    pub fn rho(&self, x: X, q: Qoi, id: u32) -> Scored<f64> {
        let i = self.input(x)?;
        Ok(self.stat(q, id)?.correlation[i])
    }

    /// I(q, a) = 1 - Σ_X S_X(q, a).
    pub fn interaction(&self, q: Qoi, id: u32) -> Scored<f64> {
        Ok(1.0 - self.stat(q, id)?.first.iter().sum::<f64>())
    }

    /// The first-order indices of every input with its name.
    pub fn firsts(&self, q: Qoi, id: u32) -> Scored<Vec<(String, f64)>> {
        let s = self.stat(q, id)?;
        Ok(self
            .study
            .inputs
            .iter()
            .zip(&s.first)
            .map(|(i, v)| (i.name.clone(), *v))
            .collect())
    }

    /// Ids of every artery, in the level's order.
    pub fn all(&self) -> Vec<u32> {
        self.level.arteries.iter().map(|a| a.id).collect()
    }

    /// Ids of group `g`'s members (the study's own grouping).
    pub fn group(&self, g: Group) -> Scored<Vec<u32>> {
        let ids: Vec<u32> = self
            .level
            .arteries
            .iter()
            .filter(|a| a.group == g.name())
            .map(|a| a.id)
            .collect();
        if ids.is_empty() {
            return Err(Unscorable::new(format!(
                "the {} study's network has no group `{}`",
                self.tag.name(),
                g.name()
            )));
        }
        Ok(ids)
    }

    /// ⟨f⟩ over the arteries `ids`.
    pub fn set_mean(&self, ids: &[u32], f: impl Fn(u32) -> Scored<f64>) -> Scored<f64> {
        let v = ids.iter().map(|&a| f(a)).collect::<Scored<Vec<f64>>>()?;
        Ok(mean(&v))
    }

    /// Group mean ⟨E(q)⟩_g.
    pub fn group_mean(&self, q: Qoi, g: Group) -> Scored<f64> {
        self.set_mean(&self.group(g)?, |a| self.mean(q, a))
    }

    /// Group std ⟨sd(q)⟩_g (the mean of the members' stds).
    pub fn group_std(&self, q: Qoi, g: Group) -> Scored<f64> {
        self.set_mean(&self.group(g)?, |a| self.sd(q, a))
    }

    /// Pooled group std sqrt(⟨sd²⟩_g + var_g(E)).
    pub fn pooled_std(&self, q: Qoi, g: Group) -> Scored<f64> {
        let ids = self.group(g)?;
        let sd2 = self.set_mean(&ids, |a| Ok(self.sd(q, a)?.powi(2)))?;
        let e = ids
            .iter()
            .map(|&a| self.mean(q, a))
            .collect::<Scored<Vec<f64>>>()?;
        Ok((sd2 + population_variance(&e)).sqrt())
    }

    /// ⟨path distance⟩ over `ids` [m].
    pub fn path(&self, id: u32) -> Scored<f64> {
        self.level
            .artery(id)
            .map(|a| a.path_distance_m)
            .ok_or_else(|| Unscorable::new(format!("no artery {id}")))
    }

    pub fn generation(&self, id: u32) -> Scored<usize> {
        self.level
            .artery(id)
            .map(|a| a.generation)
            .ok_or_else(|| Unscorable::new(format!("no artery {id}")))
    }

    /// The surrogate at inputs `x` (study order and units): `q` at artery `id`.
    pub fn predict(&self, x: &[f64], q: Qoi, id: u32) -> Scored<f64> {
        self.stat(q, id)?;
        let p = self.study.predictor.as_ref().ok_or_else(|| {
            Unscorable::new(format!("the {} study has no surrogate", self.tag.name()))
        })?;
        let values = p.predict(x).map_err(Unscorable::new)?;
        let k = self
            .level
            .arteries
            .iter()
            .position(|a| a.id == id)
            .ok_or_else(|| Unscorable::new(format!("no artery {id}")))?;
        values
            .iter()
            .find(|(k, _)| *k == q)
            .map(|(_, v)| v[k])
            .ok_or_else(|| Unscorable::new(format!("the surrogate has no {}", q.name())))
    }

    /// Every input at its mean.
    pub fn centre(&self) -> Vec<f64> {
        self.study.inputs.iter().map(|i| i.mean).collect()
    }

    /// v_nom: the surrogate at the grid centre.
    pub fn nominal(&self, q: Qoi, id: u32) -> Scored<f64> {
        self.predict(&self.centre(), q, id)
    }

    /// ⟨v_nom⟩ over `ids`.
    pub fn nominal_mean(&self, q: Qoi, ids: &[u32]) -> Scored<f64> {
        self.set_mean(ids, |a| self.nominal(q, a))
    }

    /// E(q, a | T = t) at each t of `ts`: the average of the surrogate over the 2^(d-1)
    /// corners of the other inputs, each at its 2-point Gauss-Legendre nodes
    /// mean ± half-width/√3 (exact for a chaos of total order up to 3).
    pub fn conditional_on_t(&self, q: Qoi, id: u32, ts: &[f64]) -> Scored<Vec<f64>> {
        let it = self.input(X::T)?;
        let inputs = &self.study.inputs;
        let others: Vec<usize> = (0..inputs.len()).filter(|&i| i != it).collect();
        let corners = 1usize << others.len();
        let mut out = Vec::with_capacity(ts.len());
        for &t in ts {
            let mut sum = 0.0;
            for c in 0..corners {
                let mut x = self.centre();
                x[it] = t;
                for (bit, &i) in others.iter().enumerate() {
                    let h = (inputs[i].high - inputs[i].low) / 2.0 / 3f64.sqrt();
                    x[i] = inputs[i].mean + if c >> bit & 1 == 1 { h } else { -h };
                }
                sum += self.predict(&x, q, id)?;
            }
            out.push(sum / corners as f64);
        }
        Ok(out)
    }
}
