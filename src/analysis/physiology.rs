//! The network's operating summary at a run: is the model an adult's?
//!
//! Every number is taken at the *operating pressure* of each vessel, the cycle-mean pressure
//! `pbar_v` of the run at the vessel's midpoint (the `p mmHg` column of `pulsescope run`), with
//! the tube law `p = p_ext + beta (sqrt(A) - sqrt(A0))` of Sherwin et al. (2003, §2):
//!
//! ```text
//! A(p)       = (sqrt(A0) + (p - p_ext)/beta)^2          area at pressure p        [m^2]
//! c(A)       = sqrt(beta sqrt(A) / (2 rho))             wave speed                [m/s]
//! D_root     = 2 sqrt(A(pbar_root) / pi)                root (ascending-aorta) diameter
//! Z_root     = rho c(A) / A  at pbar_root               root characteristic impedance [Pa s/m^3]
//! C_1D       = sum_v int_0^L dA/dp dx,  dA/dp = 2 sqrt(A(pbar_v)) / beta(x)   [m^3/Pa]
//! C_total    = C_1D + sum_k C_k                          (C_k: windkessel compliances)
//! Rt_eff,k   = (R1 + R2 - Z_op,k) / (R1 + R2 + Z_op,k)  terminal k; Z_op,k = rho c/A at the
//!              outlet (x = L) at pbar of the terminal segment (a reflection outlet: its Rt)
//! PP_root    = max p - min p  at the root midpoint over the last cycle
//! ```
//!
//! `Rt_eff` is the linear reflection coefficient of the outlet's steady resistance seen from
//! the terminal segment as it actually is at the operating pressure. The built-in outlet rule
//! derives the resistance from the table's Rt with `Z0 = rho c0/A0` at A0 instead,
//! `R_T = Z0 (1 + Rt)/(1 - Rt)`, then scales it to the target mean pressure (presets/README.md),
//! so Rt_eff differs from the table's Rt by both; the two impedances agree when the tube law
//! reaches A0 at the operating pressure (`p_ext` = the mean pressure). The table's mean Rt is
//! 0.849; the built-in networks' mean Rt_eff is 0.796 (`network55`) and 0.663
//! (`network55-paper-beta`), and 0.759 / 0.642 with Z0 at A0 in place of Z_op.
//!
//! **Carotid-femoral PWV** (cf-PWV), foot to foot, as measured: the feet of the pressure waves
//! at the midpoints of artery [`CAROTID_ID`] (right common carotid) and artery [`FEMORAL_ID`]
//! (right femoral) are found by the intersecting-tangent algorithm (the tangent at the largest
//! dp/dt of the systolic upstroke meets the horizontal through the minimum before it), and
//!
//! ```text
//! cf-PWV     = d / (t_foot,femoral - t_foot,carotid),
//! d          = s(femoral midpoint) - s(carotid midpoint)   (subtracted path length)
//! ```
//!
//! with `s` the path length from the network inlet along the tree. This is the definition of
//! the adult reference values (Reference Values for Arterial Stiffness' Collaboration 2010:
//! intersecting tangents; their 0.8 x direct distance stands in for the arterial path length,
//! which the model knows exactly), so the number compares with the adult range as it is.
//! Beside it, the linear-wave value at the operating pressure, `d / (tau_femoral -
//! tau_carotid)` with `tau = int ds / c(A(pbar))` along the same paths (no run needed beyond
//! the mean pressures; along a single path `d / tau` is the path-length-weighted harmonic mean
//! of c, here the two paths' difference). The two need not agree: the foot is the diastolic state (lower c), and
//! reflected waves reshape the upstrokes. On `network55` at the nominal inflow the foot-to-foot
//! value is 5.47 m/s against 5.28 m/s (5.21 m/s with c at each vessel's diastolic pressure):
//! root to femoral the feet travel at 5.22 m/s against 5.07 m/s linear at diastole, but root to
//! carotid (0.14 m) at 4.25 m/s against 4.49 m/s, the carotid's foot arriving about 4 ms late.
//!
//! Adult ranges ([`AdultRange`]): root PP 35-60 mmHg, ascending-aorta diameter 2.5-3.5 cm,
//! cf-PWV 5-10 m/s (the README's rule for the tube-law reading), total arterial compliance
//! 1-2 ml/mmHg; each constant names its source.

use super::{max_min, time_mean};
use crate::network::{Network, Outlet, Start, Vessel, VesselIdx};
use crate::solver::tube_law::Wall;
use crate::solver::Simulation;
use crate::units::PA_PER_MMHG;
use serde::Serialize;

/// User id of the carotid site of the cf-PWV: the right common carotid of the 55-artery
/// network (the reference artery of AF too, [`super::AF_REFERENCE_ID`]).
pub const CAROTID_ID: u32 = super::AF_REFERENCE_ID;
/// User id of the femoral site of the cf-PWV: the right femoral of the 55-artery network
/// (same side as [`CAROTID_ID`]).
pub const FEMORAL_ID: u32 = 52;

/// An adult reference range, SI units, with its source.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdultRange {
    pub low: f64,
    pub high: f64,
    /// Where the range comes from.
    pub source: &'static str,
}

impl AdultRange {
    /// Whether `x` lies in `[low, high]`.
    pub fn contains(&self, x: f64) -> bool {
        (self.low..=self.high).contains(&x)
    }

    /// Where `x` lies: `adult`, `below` or `above` the range (`n/a` for NaN).
    pub fn verdict(&self, x: f64) -> &'static str {
        if x < self.low {
            "below"
        } else if x > self.high {
            "above"
        } else if self.contains(x) {
            "adult"
        } else {
            "n/a"
        }
    }
}

/// Aortic-root (central) pulse pressure of adults, 35-60 mmHg [Pa].
pub const ROOT_PP_ADULT: AdultRange = AdultRange {
    low: 35.0 * PA_PER_MMHG,
    high: 60.0 * PA_PER_MMHG,
    source: "central PP reference values of healthy adults by age, Herbert et al. 2014, Eur Heart J 35:3122, doi:10.1093/eurheartj/ehu293",
};

/// Ascending-aorta diameter of adults, 2.5-3.5 cm [m].
pub const AORTIC_DIAMETER_ADULT: AdultRange = AdultRange {
    low: 0.025,
    high: 0.035,
    source: "ascending aorta 3.2 cm (men) / 3.0 cm (women) on average, Biaggi et al. 2009, J Am Soc Echocardiogr 22:720, doi:10.1016/j.echo.2009.03.012; CT normal limits, Wolak et al. 2008, JACC Cardiovasc Imaging 1:200",
};

/// Carotid-femoral PWV of adults, 5-10 m/s [m/s].
pub const CF_PWV_ADULT: AdultRange = AdultRange {
    low: 5.0,
    high: 10.0,
    source: "normal values by age decade (intersecting tangents), Reference Values for Arterial Stiffness' Collaboration 2010, Eur Heart J 31:2338, doi:10.1093/eurheartj/ehq165; 10 m/s threshold, Van Bortel et al. 2012, J Hypertens 30:445",
};

/// Total arterial compliance of adults, 1-2 ml/mmHg [m^3/Pa].
pub const COMPLIANCE_ADULT: AdultRange = AdultRange {
    low: 1.0e-6 / PA_PER_MMHG,
    high: 2.0e-6 / PA_PER_MMHG,
    source: "about 1.5 ml/mmHg in healthy middle-aged adults, Chemla et al. 1998, Am J Physiol 274:H500; Stergiopulos, Segers & Westerhof 1999, Am J Physiol 276:H424",
};

/// The carotid-femoral pulse wave velocity of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct CfPwv {
    /// Subtracted path length d between the two midpoints [m].
    pub path_m: f64,
    /// Foot-to-foot transit time [s].
    pub transit_s: f64,
    /// `d / transit_s` [m/s].
    pub foot_to_foot_m_s: f64,
    /// Linear-wave transit time at the operating pressure, `tau_femoral - tau_carotid` [s].
    pub wave_speed_transit_s: f64,
    /// `d / wave_speed_transit_s` [m/s].
    pub wave_speed_m_s: f64,
}

/// The effective reflection coefficient of one terminal.
#[derive(Clone, Debug, PartialEq)]
pub struct TerminalReflection {
    /// User id of the terminal artery.
    pub id: u32,
    /// Characteristic impedance of the terminal segment at its outlet at the operating
    /// pressure [Pa s/m^3].
    pub z_op: f64,
    /// `(R1 + R2 - Z_op)/(R1 + R2 + Z_op)`, or the reflection outlet's Rt.
    pub rt_eff: f64,
}

/// A network's operating summary at one run (SI units; see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Physiology {
    /// User id and name of the root vessel (the ascending aorta in the 55-artery network).
    pub root_id: u32,
    pub root_name: String,
    /// Cycle-mean pressure at the root midpoint [Pa].
    pub mean_pressure: f64,
    /// Pulse pressure at the root midpoint [Pa].
    pub root_pp: f64,
    /// Root diameter at the mean pressure [m].
    pub root_diameter: f64,
    /// Root characteristic impedance at the mean pressure [Pa s/m^3].
    pub root_impedance: f64,
    /// The 1D vessels' volume compliance at their operating pressures [m^3/Pa].
    pub compliance_1d: f64,
    /// The outlets' compliance [m^3/Pa].
    pub compliance_peripheral: f64,
    /// `None` without the two sites (arteries [`CAROTID_ID`], [`FEMORAL_ID`] named carotid
    /// and femoral), or when a foot cannot be found.
    pub cf_pwv: Option<CfPwv>,
    /// Every terminal's effective reflection coefficient, in outlet order.
    pub terminals: Vec<TerminalReflection>,
}

impl Physiology {
    /// Total arterial compliance, 1D plus peripheral [m^3/Pa].
    pub fn compliance_total(&self) -> f64 {
        self.compliance_1d + self.compliance_peripheral
    }

    /// Mean of the terminals' effective reflection coefficients (`None` without terminals).
    pub fn mean_effective_rt(&self) -> Option<f64> {
        let n = self.terminals.len();
        (n > 0).then(|| self.terminals.iter().map(|t| t.rt_eff).sum::<f64>() / n as f64)
    }
}

/// The operating summary of `net` at the run `sim` (of the same network).
pub fn physiology(net: &Network, sim: &Simulation) -> Physiology {
    let rho = net.blood.rho;
    let p_op = operating_pressures(sim);
    let root = &net.vessels[net.root];
    let root_series = &sim.midpoints[net.root];
    let (p_max, p_min) = max_min(&root_series.p);
    let wall = Wall::at(root, 0.5 * root.length_m, rho);
    let p_root = p_op[net.root];
    Physiology {
        root_id: root.id,
        root_name: root.name.clone(),
        mean_pressure: p_root,
        root_pp: p_max - p_min,
        root_diameter: diameter(&wall, p_root),
        root_impedance: impedance(&wall, p_root, rho),
        compliance_1d: compliance_1d(net, &p_op),
        compliance_peripheral: net.peripheral_compliance(),
        cf_pwv: cf_pwv(net, sim, &p_op),
        terminals: effective_reflection(net, &p_op),
    }
}

/// The cycle-mean pressure of every vessel's midpoint over the run's last cycle [Pa].
pub fn operating_pressures(sim: &Simulation) -> Vec<f64> {
    sim.midpoints
        .iter()
        .map(|s| time_mean(&sim.t, &s.p))
        .collect()
}

/// Lumen diameter `2 sqrt(A(p)/pi)` [m] at pressure `p` [Pa] (NaN below collapse).
pub fn diameter(wall: &Wall, p: f64) -> f64 {
    2.0 * (wall.area(p) / std::f64::consts::PI).sqrt()
}

/// Characteristic impedance `rho c(A)/A` [Pa s/m^3] at pressure `p` [Pa].
pub fn impedance(wall: &Wall, p: f64, rho: f64) -> f64 {
    let a = wall.area(p);
    rho * wall.wave_speed(a) / a
}

/// Composite Simpson rule of `g` over `[0, l]` with `n` (even) intervals.
fn simpson(l: f64, n: usize, g: impl Fn(f64) -> f64) -> f64 {
    let h = l / n as f64;
    let inner: f64 = (1..n)
        .map(|i| if i % 2 == 1 { 4.0 } else { 2.0 } * g(i as f64 * h))
        .sum();
    (g(0.0) + g(l) + inner) * h / 3.0
}

/// Volume compliance `int_0^L dA/dp dx` of vessel `v` at pressure `p` [m^3/Pa], with
/// `dA/dp = 2 sqrt(A(p))/beta` (exact for a uniform vessel; Simpson on 64 intervals else).
pub fn vessel_compliance(v: &Vessel, p: f64, rho: f64) -> f64 {
    simpson(v.length_m, 64, |x| {
        let w = Wall::at(v, x, rho);
        2.0 * w.area(p).sqrt() / w.beta
    })
}

/// The 1D network's volume compliance, every vessel at its pressure `p_op[v]` [m^3/Pa].
pub fn compliance_1d(net: &Network, p_op: &[f64]) -> f64 {
    net.vessels
        .iter()
        .zip(p_op)
        .map(|(v, &p)| vessel_compliance(v, p, net.blood.rho))
        .sum()
}

/// Every terminal's effective reflection coefficient with its segment at `p_op` (outlet
/// order; see the module docs).
pub fn effective_reflection(net: &Network, p_op: &[f64]) -> Vec<TerminalReflection> {
    let rho = net.blood.rho;
    net.outlets
        .iter()
        .map(|(i, o)| {
            let v = &net.vessels[*i];
            let z_op = impedance(&Wall::at(v, v.length_m, rho), p_op[*i], rho);
            // The steady (zero-frequency) resistance against the segment's impedance.
            let eff = |r: f64| (r - z_op) / (r + z_op);
            let rt_eff = match o {
                Outlet::Windkessel { r1, r2, .. } => eff(r1 + r2),
                Outlet::Windkessel4 { r2, .. } => eff(*r2),
                Outlet::Resistance { r, .. } => eff(*r),
                Outlet::Reflection { rt } => *rt,
            };
            TerminalReflection {
                id: v.id,
                z_op,
                rt_eff,
            }
        })
        .collect()
}

/// The vessels from the root to `v`'s parent, root first ([`Network::path_to`]); `None` when
/// a junction on the way has more than one incoming vessel (the path is not unique).
pub fn ancestors(net: &Network, v: VesselIdx) -> Option<Vec<VesselIdx>> {
    let mut path = net.path_to(v);
    let merging = |u: VesselIdx| match net.vessels[u].start {
        Start::Inlet => false,
        Start::Junction(j) => net.junctions.get(j).is_none_or(|j| j.incoming.len() != 1),
    };
    if path.iter().any(|&u| merging(u)) {
        return None;
    }
    path.pop();
    Some(path)
}

/// Path length [m] and linear-wave travel time [s] from the network inlet to `x` [m] along
/// vessel `v`, every vessel at its pressure `p_op`: `int ds` and `int ds / c(A(pbar))`.
pub fn path_from_root(net: &Network, v: VesselIdx, x: f64, p_op: &[f64]) -> Option<(f64, f64)> {
    let rho = net.blood.rho;
    let slow = |u: VesselIdx, l: f64| {
        let ves = &net.vessels[u];
        simpson(l, 64, |s| {
            let w = Wall::at(ves, s, rho);
            1.0 / w.wave_speed(w.area(p_op[u]))
        })
    };
    let up = ancestors(net, v)?;
    let length = up.iter().map(|&u| net.vessels[u].length_m).sum::<f64>() + x;
    let tau = up
        .iter()
        .map(|&u| slow(u, net.vessels[u].length_m))
        .sum::<f64>()
        + slow(v, x);
    Some((length, tau))
}

/// The foot of a pressure wave over one cycle by the intersecting-tangent algorithm: the
/// tangent at the largest dp/dt meets the horizontal through the smallest pressure of the
/// half cycle before it. `t` from 0 to `period` [s]; the foot is returned in `[0, period)`.
/// `None` for fewer than 3 samples or a pressure that never rises.
pub fn foot_time(t: &[f64], p: &[f64], period: f64) -> Option<f64> {
    let n = t.len().min(p.len());
    if n < 3 || !(period > 0.0) {
        return None;
    }
    let (mut k_best, mut slope) = (0, 0.0);
    for k in 0..n - 1 {
        let dt = t[k + 1] - t[k];
        if dt > 0.0 {
            let s = (p[k + 1] - p[k]) / dt;
            if s > slope {
                (k_best, slope) = (k, s);
            }
        }
    }
    if !(slope > 0.0) {
        return None;
    }
    let t_m = 0.5 * (t[k_best] + t[k_best + 1]);
    let p_m = 0.5 * (p[k_best] + p[k_best + 1]);
    let before = |k: usize| (t_m - t[k]).rem_euclid(period) <= 0.5 * period;
    let p_min = (0..n)
        .filter(|&k| before(k))
        .map(|k| p[k])
        .fold(p_m, f64::min);
    Some((t_m - (p_m - p_min) / slope).rem_euclid(period))
}

/// Foot-to-foot transit time [s] from the wave at `from` to the wave at `to` (same time
/// samples `t` over one cycle of `period`): `(foot_to - foot_from) mod period`.
pub fn transit_time(t: &[f64], from: &[f64], to: &[f64], period: f64) -> Option<f64> {
    let a = foot_time(t, from, period)?;
    let b = foot_time(t, to, period)?;
    Some((b - a).rem_euclid(period))
}

/// The cf-PWV of the run (module docs): `None` without arteries [`CAROTID_ID`] and
/// [`FEMORAL_ID`] named as a carotid and a femoral, a unique path to them, or a foot.
fn cf_pwv(net: &Network, sim: &Simulation, p_op: &[f64]) -> Option<CfPwv> {
    let site = |id: u32, word: &str| {
        net.index_of(id)
            .filter(|&i| net.vessels[i].name.to_ascii_lowercase().contains(word))
    };
    let (car, fem) = (site(CAROTID_ID, "carotid")?, site(FEMORAL_ID, "femoral")?);
    let mid = |i: VesselIdx| 0.5 * net.vessels[i].length_m;
    let (s_car, tau_car) = path_from_root(net, car, mid(car), p_op)?;
    let (s_fem, tau_fem) = path_from_root(net, fem, mid(fem), p_op)?;
    let path_m = s_fem - s_car;
    let transit_s = transit_time(
        &sim.t,
        &sim.midpoints[car].p,
        &sim.midpoints[fem].p,
        sim.period_s,
    )?;
    let wave_speed_transit_s = tau_fem - tau_car;
    Some(CfPwv {
        path_m,
        transit_s,
        foot_to_foot_m_s: path_m / transit_s,
        wave_speed_transit_s,
        wave_speed_m_s: path_m / wave_speed_transit_s,
    })
}

/// One line of the summary in display units (mmHg, cm, m/s, ml/mmHg, mmHg s/ml), the form
/// both front ends print and `pulsescope run --format json` carries.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SummaryRow {
    /// Stable key, with the unit (`root_pp_mmhg`, ...).
    pub key: &'static str,
    pub label: String,
    /// `None` when it cannot be computed (the note says why).
    pub value: Option<f64>,
    pub unit: &'static str,
    /// Decimals to print.
    #[serde(skip)]
    pub digits: usize,
    /// The adult range in the same unit, if the summary compares with one.
    pub adult: Option<[f64; 2]>,
    /// `adult`, `below`, `above`, or `null` without a range or a value.
    pub verdict: Option<&'static str>,
    /// The range's source, if any.
    pub source: Option<&'static str>,
    pub note: String,
}

/// A range end in display units, rounded to 1e-9 (35 mmHg, not 34.99999999999999).
fn display(x: f64) -> f64 {
    (x * 1e9).round() / 1e9
}

/// mmHg s/ml per Pa s/m^3.
const MMHG_S_PER_ML: f64 = 1e-6 / PA_PER_MMHG;
/// ml/mmHg per m^3/Pa.
const ML_PER_MMHG: f64 = 1e6 * PA_PER_MMHG;

impl SummaryRow {
    /// A row without an adult range: `value` in `unit`, printed with `digits` decimals.
    fn new(
        key: &'static str,
        label: &str,
        value: Option<f64>,
        unit: &'static str,
        digits: usize,
    ) -> Self {
        SummaryRow {
            key,
            label: label.to_string(),
            value,
            unit,
            digits,
            adult: None,
            verdict: None,
            source: None,
            note: String::new(),
        }
    }

    /// The row beside `range` (SI), whose ends are `factor` x SI in the row's unit.
    fn beside(mut self, range: &AdultRange, factor: f64) -> Self {
        self.adult = Some([display(range.low * factor), display(range.high * factor)]);
        self.verdict = self.value.map(|v| range.verdict(v / factor));
        self.source = Some(range.source);
        self
    }

    fn note(mut self, note: String) -> Self {
        self.note = note;
        self
    }
}

impl Physiology {
    /// The summary lines in display units, each beside its adult range where there is one.
    pub fn rows(&self) -> Vec<SummaryRow> {
        let cf = self.cf_pwv.as_ref();
        let cf_note = cf.map_or_else(
            || format!("needs arteries {CAROTID_ID} (a carotid) and {FEMORAL_ID} (a femoral) and a wave foot at each"),
            |c| format!("arteries {CAROTID_ID} -> {FEMORAL_ID}, path {:.3} m, transit {:.1} ms", c.path_m, 1e3 * c.transit_s),
        );
        let (c1, cp) = (
            self.compliance_1d * ML_PER_MMHG,
            self.compliance_peripheral * ML_PER_MMHG,
        );
        let mmhg = 1.0 / PA_PER_MMHG;
        vec![
            SummaryRow::new(
                "root_pp_mmhg",
                "root PP",
                Some(self.root_pp * mmhg),
                "mmHg",
                1,
            )
            .beside(&ROOT_PP_ADULT, mmhg),
            SummaryRow::new(
                "root_diameter_cm",
                "root diameter at mean pressure",
                Some(100.0 * self.root_diameter),
                "cm",
                2,
            )
            .beside(&AORTIC_DIAMETER_ADULT, 100.0)
            .note("tube law A(pbar)".into()),
            SummaryRow::new(
                "cf_pwv_m_s",
                "cf-PWV, foot to foot",
                cf.map(|c| c.foot_to_foot_m_s),
                "m/s",
                2,
            )
            .beside(&CF_PWV_ADULT, 1.0)
            .note(cf_note),
            SummaryRow::new(
                "cf_pwv_linear_m_s",
                "cf-PWV, linear waves at mean p",
                cf.map(|c| c.wave_speed_m_s),
                "m/s",
                2,
            )
            .note("path / int ds/c(A(pbar)), same path".into()),
            SummaryRow::new(
                "compliance_total_ml_per_mmhg",
                "total arterial compliance",
                Some(c1 + cp),
                "ml/mmHg",
                2,
            )
            .beside(&COMPLIANCE_ADULT, ML_PER_MMHG)
            .note(format!("1D {c1:.2} + peripheral {cp:.2}")),
            SummaryRow::new(
                "root_impedance_mmhg_s_per_ml",
                "root impedance rho c/A",
                Some(self.root_impedance * MMHG_S_PER_ML),
                "mmHg s/ml",
                4,
            ),
            SummaryRow::new(
                "mean_pressure_mmhg",
                "root mean pressure",
                Some(self.mean_pressure * mmhg),
                "mmHg",
                1,
            ),
            SummaryRow::new(
                "effective_rt_mean",
                "mean effective Rt",
                self.mean_effective_rt(),
                "",
                3,
            )
            .note(format!(
                "(R1 + R2 - Z_op)/(R1 + R2 + Z_op) over {} terminals",
                self.terminals.len()
            )),
        ]
    }
}
