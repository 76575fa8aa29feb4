//! Every nominal value a case input can refer to, with its name in case files: what
//! `pulsescope run --show-parameters` prints. Factors (`*_factor`) multiply the value listed
//! for their target; absolute inputs replace it.

use super::setting::{OutletFactor, Setting, VesselFactor};
use crate::inflow::Inflow;
use crate::network::{Network, Outlet};
use crate::preset::Scenario;
use crate::units::{m3s_to_mls, pa_to_mmhg, PA_PER_MMHG};
use serde::Serialize;

/// One value an input can refer to.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NominalRow {
    /// The `parameter` names that refer to it (`c0_m_s, c0_factor`).
    pub parameter: String,
    /// The target as written in a case file (`artery = 1`), empty for the network's values.
    pub target: String,
    /// The nominal value, in `unit`.
    pub value: f64,
    pub unit: String,
    /// What it is (the artery's name and group, the outlet model, ...).
    pub note: String,
}

fn row(parameter: &str, target: String, value: f64, unit: &str, note: String) -> NominalRow {
    NominalRow {
        parameter: parameter.into(),
        target,
        value,
        unit: unit.into(),
        note,
    }
}

/// The nominal values of a scenario (a network preset with its solver settings).
pub fn nominal_rows(sc: &Scenario) -> Vec<NominalRow> {
    let mut rows = inflow_rows(&sc.inflow);
    let net = &sc.network;
    rows.extend(network_rows(net));
    rows.extend(artery_rows(net));
    rows.extend(outlet_rows(net));
    for g in &net.groups {
        let ids: Vec<String> = net
            .group_vessels(&g.name)
            .unwrap_or_default()
            .iter()
            .map(|&k| net.vessels[k].id.to_string())
            .collect();
        rows.push(row(
            "(group)",
            format!("group = \"{}\"", g.name),
            ids.len() as f64,
            "arteries",
            format!("arteries {}", ids.join(", ")),
        ));
    }
    rows
}

fn inflow_rows(inflow: &Inflow) -> Vec<NominalRow> {
    let scale = Setting::InflowScale.name();
    let shift = Setting::InflowShift.name();
    match inflow {
        Inflow::Stevens(s) => vec![
            row(
                "period_s",
                String::new(),
                s.period_s,
                "s",
                "Stevens inflow".into(),
            ),
            row(
                "q_mean_ml_s",
                String::new(),
                m3s_to_mls(s.q_mean),
                "ml/s",
                format!("Stevens inflow (also scaled by {scale})"),
            ),
            row(
                "q_max_ml_s",
                String::new(),
                m3s_to_mls(s.q_max),
                "ml/s",
                format!(
                    "Stevens inflow, exponent n = {} (also scaled by {scale})",
                    s.n
                ),
            ),
        ],
        Inflow::Table(_) | Inflow::Fourier(_) => vec![row(
            &format!("{scale}, {shift}"),
            String::new(),
            m3s_to_mls(inflow.mean()),
            "ml/s",
            format!(
                "mean of the inflow table or series, period {} s",
                inflow.period()
            ),
        )],
    }
}

fn network_rows(net: &Network) -> Vec<NominalRow> {
    let mut rows = vec![
        row(
            Setting::BloodDensity.name(),
            String::new(),
            net.blood.rho,
            "kg/m^3",
            "blood density".into(),
        ),
        row(
            Setting::BloodViscosity.name(),
            String::new(),
            1e3 * net.blood.mu,
            "mPa s",
            "blood viscosity".into(),
        ),
        row(
            Setting::PeripheralCompliance.name(),
            String::new(),
            net.peripheral_compliance() * PA_PER_MMHG * 1e6,
            "ml/mmHg",
            "sum of the outlet compliances (c_factor with all = true scales it)".into(),
        ),
    ];
    if let Some(r) = net.total_resistance() {
        rows.push(row(
            OutletFactor::RTotal.name(),
            "all = true".into(),
            pa_to_mmhg(r) * 1e-6,
            "mmHg s/ml",
            "total resistance of the network, arteries and outlets".into(),
        ));
    }
    if let Some(p) = net.outlets.iter().find_map(|(_, o)| o.venous_pressure()) {
        rows.push(row(
            Setting::VenousPressure.name(),
            String::new(),
            pa_to_mmhg(p),
            "mmHg",
            "venous pressure (of the first outlet that has one)".into(),
        ));
    }
    rows
}

fn artery_rows(net: &Network) -> Vec<NominalRow> {
    let rho = net.blood.rho;
    let mut rows = Vec::new();
    for (k, v) in net.vessels.iter().enumerate() {
        let t = format!("artery = {}", v.id);
        let note = format!("{} (group {})", v.name, net.group_name(k));
        let mid = 0.5 * v.length_m;
        rows.push(row(
            &format!("c0_m_s, {}", VesselFactor::C0.name()),
            t.clone(),
            v.c0_at(mid, rho),
            "m/s",
            format!("{note}, at the midpoint"),
        ));
        rows.push(row(
            VesselFactor::Beta.name(),
            t.clone(),
            v.stiffness.beta_at(mid),
            "Pa/m",
            format!("{note}, at the midpoint"),
        ));
        rows.push(row(
            &format!(
                "{}, {}",
                VesselFactor::Radius.name(),
                VesselFactor::A0.name()
            ),
            t.clone(),
            1e3 * v.a0_at(mid).sqrt() / std::f64::consts::PI.sqrt(),
            "mm",
            format!(
                "{note}, reference radius at the midpoint (A0 from {:.3e} to {:.3e} m^2)",
                v.a0_in_m2, v.a0_out_m2
            ),
        ));
        rows.push(row(VesselFactor::Length.name(), t, v.length_m, "m", note));
    }
    rows
}

fn outlet_rows(net: &Network) -> Vec<NominalRow> {
    let mut rows = Vec::new();
    // Resistances in mmHg s/ml, compliances in ml/mmHg.
    let r = |x: f64| pa_to_mmhg(x) * 1e-6;
    let c = |x: f64| x * PA_PER_MMHG * 1e6;
    for (vessel, o) in &net.outlets {
        let t = format!("artery = {}", net.vessels[*vessel].id);
        let name = &net.vessels[*vessel].name;
        let mut add = |f: OutletFactor, value: f64, unit: &str, model: &str| {
            rows.push(row(
                f.name(),
                t.clone(),
                value,
                unit,
                format!("{name}, {model}"),
            ));
        };
        match o {
            Outlet::Windkessel { r1, c: cc, r2, .. } => {
                add(OutletFactor::R1, r(*r1), "mmHg s/ml", "RCR windkessel");
                add(OutletFactor::R2, r(*r2), "mmHg s/ml", "RCR windkessel");
                add(
                    OutletFactor::RTotal,
                    r(r1 + r2),
                    "mmHg s/ml",
                    "R1 + R2 (R1 kept)",
                );
                add(OutletFactor::C, c(*cc), "ml/mmHg", "RCR windkessel");
            }
            Outlet::Windkessel4 { r1, c: cc, r2, .. } => {
                add(
                    OutletFactor::R1,
                    r(*r1),
                    "mmHg s/ml",
                    "four-element windkessel",
                );
                add(
                    OutletFactor::R2,
                    r(*r2),
                    "mmHg s/ml",
                    "four-element windkessel",
                );
                add(
                    OutletFactor::RTotal,
                    r(*r2),
                    "mmHg s/ml",
                    "steady resistance R2",
                );
                add(
                    OutletFactor::C,
                    c(*cc),
                    "ml/mmHg",
                    "four-element windkessel",
                );
            }
            Outlet::Resistance { r: rr, .. } => {
                add(OutletFactor::RTotal, r(*rr), "mmHg s/ml", "pure resistance");
            }
            Outlet::Reflection { .. } => {}
        }
    }
    rows
}
