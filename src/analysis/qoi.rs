//! Quantities of interest at one point and over a network (SPEC §5; Brault et al. 2017, §4.1).
//!
//! Over the last computed cycle, at one point:
//!
//! ```text
//! pbar  = (1/T) int_0^T p dt                 cycle-mean pressure (trapezoid rule)
//! P_sys = max_t p,   P_dia = min_t p,   PP = P_sys - P_dia
//! A_sys = max_t A,   A_dia = min_t A,   AD = (A_sys - A_dia) / A_dia
//! RM    = P_b / P_f                          (wave separation, see super::wave_separation)
//! RM_rms = rms(P_b - <P_b>) / rms(P_f - <P_f>)   smooth reading of RM, an option (`rm_rms`)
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
use crate::units::pa_to_mmhg;
use serde::{Deserialize, Serialize};
use std::fmt;

/// A quantity of interest per artery (SPEC §5), at the midpoint over the last cycle: which of
/// the values of [`ArteryQuantities`] a study keeps, with everything its readers ask of it —
/// the name in files ([`Qoi::name`]), the units ([`Qoi::unit`]), the labels of screens and
/// figures ([`Qoi::label`], [`Qoi::axis_name`], [`Qoi::description`]), the precision shown
/// ([`Qoi::decimals`]) and the value of a run ([`Qoi::value`]). Every `match` over it is
/// exhaustive, so a new variant makes the compiler list every place to decide; the front ends
/// add only their own display choices (the workbench's key, `tui::keys`).
///
/// A case keeps the quantities its `[output] quantities` names, and the case text is the
/// study's identity: adding a quantity to a case changes its hash, so a store written before
/// is refused as a study of another case (the built-in cases gained `p_sys` and `p_dia` this
/// way). A case that names none keeps [`Qoi::DEFAULT`], which stays fixed for that reason.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Qoi {
    /// Cycle-mean pressure [Pa].
    PMean,
    /// Pulse pressure P_sys - P_dia [Pa].
    Pp,
    /// Area distensibility (A_sys - A_dia) / A_dia [1].
    Ad,
    /// Reflection magnitude P_b / P_f (Parker & Jones wave separation) [1].
    Rm,
    /// Pulse-pressure amplification PP / PP(artery 5, right common carotid) [1].
    Af,
    /// Systolic (largest) pressure over the cycle [Pa].
    PSys,
    /// Diastolic (smallest) pressure over the cycle [Pa].
    PDia,
    /// Reflection magnitude, smooth reading [1]: the ratio of the separated waves' RMS
    /// amplitudes about their cycle means
    /// ([`super::wave_separation::Separation::rms_reflection_magnitude`]; why it exists:
    /// docs/convergence.md). An option a case names (`"rm_rms"`): the paper's RM stays
    /// [`Qoi::Rm`], the default, and no built-in case keeps it. Its value needs the separated
    /// waves, which [`ArteryQuantities`] does not keep: a run's values come from
    /// [`run_values`].
    RmRms,
}

/// The unit a quantity is shown in, with its SI unit and the factor between them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unit {
    /// A pressure: Pa inside, mmHg shown (1 mmHg = [`crate::units::PA_PER_MMHG`] Pa).
    Mmhg,
    /// A dimensionless ratio shown as a percentage (AD): 1 inside, % shown.
    Percent,
    /// A dimensionless ratio shown as it is (RM, AF).
    One,
}

impl Unit {
    /// The unit's symbol as shown: `mmHg`, `%`, `1`.
    pub fn symbol(self) -> &'static str {
        match self {
            Unit::Mmhg => "mmHg",
            Unit::Percent => "%",
            Unit::One => "1",
        }
    }

    /// The SI unit of the stored values: `Pa` or `1`.
    pub fn si_symbol(self) -> &'static str {
        match self {
            Unit::Mmhg => "Pa",
            Unit::Percent | Unit::One => "1",
        }
    }

    /// The suffix of a machine-readable column name (`pp_mmhg`, `ad_percent`); `None` for a
    /// plain ratio (`rm`).
    pub fn column_suffix(self) -> Option<&'static str> {
        match self {
            Unit::Mmhg => Some("mmhg"),
            Unit::Percent => Some("percent"),
            Unit::One => None,
        }
    }

    /// An SI value (or a difference, or a standard deviation: the map is linear) in this
    /// unit.
    pub fn from_si(self, si: f64) -> f64 {
        match self {
            Unit::Mmhg => pa_to_mmhg(si),
            Unit::Percent => 100.0 * si,
            Unit::One => si,
        }
    }
}

impl Qoi {
    /// Every quantity, in the default order (the order of [`PerQoi`]'s slots, of the
    /// command-line choices and of the workbench's keys).
    pub const ALL: [Qoi; 8] = [
        Qoi::PMean,
        Qoi::Pp,
        Qoi::Ad,
        Qoi::Rm,
        Qoi::Af,
        Qoi::PSys,
        Qoi::PDia,
        Qoi::RmRms,
    ];

    /// The number of quantities.
    pub const COUNT: usize = Qoi::ALL.len();

    /// The quantities of a case whose `[output]` names none: the paper's five. Kept fixed
    /// when quantities are added, so that such a case (whose text, hence identity, does not
    /// change) still reads the stores it wrote.
    pub const DEFAULT: [Qoi; 5] = [Qoi::PMean, Qoi::Pp, Qoi::Ad, Qoi::Rm, Qoi::Af];

    /// Position in [`Qoi::ALL`].
    pub const fn index(self) -> usize {
        match self {
            Qoi::PMean => 0,
            Qoi::Pp => 1,
            Qoi::Ad => 2,
            Qoi::Rm => 3,
            Qoi::Af => 4,
            Qoi::PSys => 5,
            Qoi::PDia => 6,
            Qoi::RmRms => 7,
        }
    }

    /// The name used in presets, reports, the store and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Qoi::PMean => "p_mean",
            Qoi::Pp => "pp",
            Qoi::Ad => "ad",
            Qoi::Rm => "rm",
            Qoi::Af => "af",
            Qoi::PSys => "p_sys",
            Qoi::PDia => "p_dia",
            Qoi::RmRms => "rm_rms",
        }
    }

    /// Parses a name of [`Qoi::name`].
    pub fn from_name(s: &str) -> Option<Qoi> {
        Qoi::ALL.into_iter().find(|q| q.name() == s)
    }

    /// Every name, for the messages that list what is allowed: `p_mean, pp, ...`.
    pub fn names() -> String {
        Qoi::ALL.map(Qoi::name).join(", ")
    }

    /// What the quantity is, in words (help texts, captions).
    pub fn description(self) -> &'static str {
        match self {
            Qoi::PMean => "cycle-mean pressure",
            Qoi::Pp => "pulse pressure",
            Qoi::Ad => "area distensibility",
            Qoi::Rm => "reflection magnitude",
            Qoi::Af => "pulse-pressure amplification",
            Qoi::PSys => "systolic pressure",
            Qoi::PDia => "diastolic pressure",
            Qoi::RmRms => "reflection magnitude, RMS reading (smooth)",
        }
    }

    /// The short label of screens and tables (`PP`, `AD`, `Psys`, ...).
    pub fn label(self) -> &'static str {
        match self {
            Qoi::PMean => "Pmean",
            Qoi::Pp => "PP",
            Qoi::Ad => "AD",
            Qoi::Rm => "RM",
            Qoi::Af => "AF",
            Qoi::PSys => "Psys",
            Qoi::PDia => "Pdia",
            Qoi::RmRms => "RMrms",
        }
    }

    /// How the quantity is named on a figure's axis (with its definition where it is short).
    pub fn axis_name(self) -> &'static str {
        match self {
            Qoi::PMean => "mean pressure",
            Qoi::Pp => "PP",
            Qoi::Ad => "AD",
            Qoi::Rm => "RM = Pb/Pf",
            Qoi::Af => "AF = PP/PP(A5)",
            Qoi::PSys => "systolic pressure",
            Qoi::PDia => "diastolic pressure",
            Qoi::RmRms => "RM_rms = rms(Pb)/rms(Pf)",
        }
    }

    /// The unit the quantity is shown in (every front end: screen, reports, figures).
    pub fn unit(self) -> Unit {
        match self {
            Qoi::PMean | Qoi::Pp | Qoi::PSys | Qoi::PDia => Unit::Mmhg,
            Qoi::Ad => Unit::Percent,
            Qoi::Rm | Qoi::Af | Qoi::RmRms => Unit::One,
        }
    }

    /// SI unit of the stored values.
    pub fn si_unit(self) -> &'static str {
        self.unit().si_symbol()
    }

    /// An SI value (or a difference or standard deviation) in the unit shown.
    pub fn to_display(self, si: f64) -> f64 {
        self.unit().from_si(si)
    }

    /// Decimals of a value shown on screen (mmHg and % to 0.1, ratios to 0.01).
    pub fn decimals(self) -> usize {
        match self.unit() {
            Unit::Mmhg | Unit::Percent => 1,
            Unit::One => 2,
        }
    }

    /// A value in the unit shown, with [`Qoi::decimals`] (`–` for a missing value).
    pub fn format(self, si: f64) -> String {
        let v = self.to_display(si);
        if !v.is_finite() {
            return "–".into();
        }
        format!("{v:.*}", self.decimals())
    }

    /// The name of a machine-readable column of this quantity in its unit: `pp_mmhg`,
    /// `ad_percent`, `rm`.
    pub fn column_name(self) -> String {
        match self.unit().column_suffix() {
            Some(s) => format!("{}_{s}", self.name()),
            None => self.name().to_string(),
        }
    }

    /// The value of a run at one artery's midpoint, SI units (`None`: AF of a network
    /// without the reference artery, and RM_rms, which [`ArteryQuantities`] does not keep:
    /// [`run_values`] has it).
    pub fn value(self, a: &ArteryQuantities) -> Option<f64> {
        let m = &a.midpoint;
        match self {
            Qoi::PMean => Some(m.p_mean),
            Qoi::Pp => Some(m.pp),
            Qoi::Ad => Some(m.ad),
            Qoi::Rm => Some(m.rm),
            Qoi::Af => a.af_pp,
            Qoi::PSys => Some(m.p_sys),
            Qoi::PDia => Some(m.p_dia),
            Qoi::RmRms => None,
        }
    }
}

impl fmt::Display for Qoi {
    /// The [`Qoi::name`].
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One value per quantity, indexed by [`Qoi`] (`per[Qoi::Pp]`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PerQoi<T>([T; Qoi::COUNT]);

impl<T> PerQoi<T> {
    /// The value `f(q)` of each quantity.
    pub fn from_fn(mut f: impl FnMut(Qoi) -> T) -> Self {
        PerQoi(std::array::from_fn(|i| f(Qoi::ALL[i])))
    }

    /// Each quantity with its value, in [`Qoi::ALL`]'s order.
    pub fn iter(&self) -> impl Iterator<Item = (Qoi, &T)> {
        Qoi::ALL.into_iter().zip(self.0.iter())
    }
}

impl<T> std::ops::Index<Qoi> for PerQoi<T> {
    type Output = T;
    fn index(&self, q: Qoi) -> &T {
        &self.0[q.index()]
    }
}

impl<T> std::ops::IndexMut<Qoi> for PerQoi<T> {
    fn index_mut(&mut self, q: Qoi) -> &mut T {
        &mut self.0[q.index()]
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

/// The values of quantity `q` at the midpoint of every artery of a run (network order, SI
/// units, NaN where undefined): what a study's record keeps. `aq` is
/// [`network_quantities`] of the same run; RM_rms is computed from the separated waves of
/// each midpoint over the run's last cycle (the same separation as RM's, every time step).
pub fn run_values(q: Qoi, sim: &Simulation, net: &Network, aq: &[ArteryQuantities]) -> Vec<f64> {
    match q {
        Qoi::RmRms => sim
            .midpoints
            .iter()
            .map(|s| {
                separate(&sim.t, &s.p, &s.u, &s.c, net.blood.rho).rms_reflection_magnitude(&sim.t)
            })
            .collect(),
        Qoi::PMean | Qoi::Pp | Qoi::Ad | Qoi::Rm | Qoi::Af | Qoi::PSys | Qoi::PDia => {
            aq.iter().map(|a| q.value(a).unwrap_or(f64::NAN)).collect()
        }
    }
}
