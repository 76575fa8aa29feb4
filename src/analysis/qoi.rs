//! Quantities of interest at one point and over a network (SPEC §5; Brault et al. 2017, §4.1).
//!
//! Over the last computed cycle, at one point:
//!
//! ```text
//! pbar  = (1/T) int_0^T p dt                 cycle-mean pressure (trapezoid rule)
//! P_sys = max_t p,   P_dia = min_t p,   PP = P_sys - P_dia
//! A_sys = max_t A,   A_dia = min_t A,   AD = (A_sys - A_dia) / A_dia
//! RM    = P_b / P_f                          (wave separation, see super::wave_separation)
//! AF_PP = PP_i / PP_ref                      ref = artery of user id 5 (right common carotid)
//! ```
//!
//! A_sys and A_dia are the extrema of the area over the cycle. At a fixed point the tube law
//! `A = ((p - p_ext)/beta + sqrt(A0))^2` is strictly increasing in p, so these are also the
//! areas at the instants of P_sys and P_dia: the two readings of the paper's definition agree
//! exactly (and so they do here, sample for sample).

use super::wave_separation::separate;
use super::{max_min, time_mean};
use crate::network::Network;
use crate::solver::simulate::PointSeries;
use crate::solver::Simulation;
use crate::units::PA_PER_MMHG;
use serde::{Deserialize, Serialize};
use std::fmt;

/// A quantity of interest per artery (SPEC §5), at the midpoint over the last cycle: which of
/// the fields of [`Quantities`] a study keeps. Its [`Qoi::name`] is the word used in case
/// presets, reports and the study store (`p_mean`, `pp`, `ad`, `rm`, `af`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Qoi {
    /// Cycle-mean pressure [Pa].
    PMean,
    /// Pulse pressure P_sys - P_dia [Pa].
    Pp,
    /// Area distensibility (A_sys - A_dia) / A_dia.
    Ad,
    /// Reflection magnitude P_b / P_f (Parker & Jones wave separation).
    Rm,
    /// Pulse-pressure amplification PP / PP(artery 5, right common carotid).
    Af,
}

impl Qoi {
    /// Every quantity, in the default order.
    pub const ALL: [Qoi; 5] = [Qoi::PMean, Qoi::Pp, Qoi::Ad, Qoi::Rm, Qoi::Af];

    /// The name used in presets, reports and the store.
    pub fn name(self) -> &'static str {
        match self {
            Qoi::PMean => "p_mean",
            Qoi::Pp => "pp",
            Qoi::Ad => "ad",
            Qoi::Rm => "rm",
            Qoi::Af => "af",
        }
    }

    /// Parses a name of [`Qoi::name`].
    pub fn from_name(s: &str) -> Option<Qoi> {
        Qoi::ALL.into_iter().find(|q| q.name() == s)
    }

    /// SI unit of the stored values.
    pub fn si_unit(self) -> &'static str {
        match self {
            Qoi::PMean | Qoi::Pp => "Pa",
            _ => "1",
        }
    }

    /// Unit shown in reports, and the factor from SI to it (pressures in mmHg).
    pub fn report_unit(self) -> (&'static str, f64) {
        match self {
            Qoi::PMean | Qoi::Pp => ("mmHg", 1.0 / PA_PER_MMHG),
            _ => ("1", 1.0),
        }
    }
}

impl fmt::Display for Qoi {
    /// The [`Qoi::name`].
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// User id of the reference artery of the amplification factor AF_PP (right common carotid in
/// the 55-artery network of Sherwin et al. 2003).
pub const AF_REFERENCE_ID: u32 = 5;

/// Quantities of interest at one point over one cycle, SI units.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Quantities {
    /// Cycle-mean pressure [Pa].
    pub p_mean: f64,
    /// Systolic (largest) pressure [Pa].
    pub p_sys: f64,
    /// Diastolic (smallest) pressure [Pa].
    pub p_dia: f64,
    /// Pulse pressure P_sys - P_dia [Pa].
    pub pp: f64,
    /// Largest area over the cycle [m^2] (the area at P_sys).
    pub a_sys: f64,
    /// Smallest area over the cycle [m^2] (the area at P_dia).
    pub a_dia: f64,
    /// Area distensibility (A_sys - A_dia) / A_dia.
    pub ad: f64,
    /// Cycle-mean flow [m^3/s].
    pub q_mean: f64,
    /// Amplitude of the separated forward wave [Pa].
    pub p_forward: f64,
    /// Amplitude of the separated backward wave [Pa].
    pub p_backward: f64,
    /// Reflection magnitude P_b / P_f.
    pub rm: f64,
}

/// The quantities of interest of one artery, at its midpoint.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ArteryQuantities {
    /// Index in [`Network::vessels`].
    pub vessel: usize,
    /// User id (1..55 in the 55-artery network).
    pub id: u32,
    pub name: String,
    /// Name of the artery's report group.
    pub group: String,
    /// Quantities at the midpoint.
    pub midpoint: Quantities,
    /// Pulse-pressure amplification PP / PP_ref relative to the midpoint of the artery of id
    /// [`AF_REFERENCE_ID`]; `None` when the network has no such artery (or its PP is zero).
    pub af_pp: Option<f64>,
}

/// The quantities of interest of one point series over the cycle sampled at times `t` [s]
/// (all series of a [`Simulation`] share `sim.t`); `rho` is the blood density [kg/m^3].
pub fn point_quantities(t: &[f64], s: &PointSeries, rho: f64) -> Quantities {
    let (p_sys, p_dia) = max_min(&s.p);
    let (a_sys, a_dia) = max_min(&s.a);
    let sep = separate(t, &s.p, &s.u, &s.c, rho);
    Quantities {
        p_mean: time_mean(t, &s.p),
        p_sys,
        p_dia,
        pp: p_sys - p_dia,
        a_sys,
        a_dia,
        ad: (a_sys - a_dia) / a_dia,
        q_mean: time_mean(t, &s.q()),
        p_forward: sep.forward_amplitude,
        p_backward: sep.backward_amplitude,
        rm: sep.reflection_magnitude(),
    }
}

/// The quantities of interest at the midpoint of every artery, in network order, with the
/// amplification factor relative to the artery of id [`AF_REFERENCE_ID`] when present.
pub fn network_quantities(sim: &Simulation, net: &Network) -> Vec<ArteryQuantities> {
    let rho = net.blood.rho;
    let mids: Vec<Quantities> = sim
        .midpoints
        .iter()
        .map(|s| point_quantities(&sim.t, s, rho))
        .collect();
    let pp_ref = net
        .index_of(AF_REFERENCE_ID)
        .and_then(|i| mids.get(i))
        .map(|q| q.pp)
        .filter(|pp| *pp > 0.0);
    net.vessels
        .iter()
        .zip(mids)
        .enumerate()
        .map(|(i, (v, q))| ArteryQuantities {
            vessel: i,
            id: v.id,
            name: v.name.clone(),
            group: net.group_name(i),
            af_pp: pp_ref.map(|r| q.pp / r),
            midpoint: q,
        })
        .collect()
}
