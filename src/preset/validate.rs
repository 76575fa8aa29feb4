//! The validator: checks a raw preset field by field into the model types.

use super::raw::{RawBlood, RawOutlets, RawPreset};
use super::{OutletRule, PresetError, Scenario, TopologyError};
use crate::network::Blood;
use crate::units::{mmhg_to_pa, PA_PER_MMHG};
use std::collections::BTreeSet;
use std::fmt::Display;

pub(super) type Res<T> = Result<T, PresetError>;

/// Compact text of a list of numbers for error messages.
pub(super) fn list<T: Display>(xs: &[T]) -> String {
    let items: Vec<String> = xs.iter().map(|x| x.to_string()).collect();
    format!("[{}]", items.join(", "))
}

/// A value as shown in error messages: numbers in plain notation when that is short,
/// in scientific notation otherwise.
pub(super) trait Shown {
    fn shown(&self) -> String;
}

impl Shown for f64 {
    fn shown(&self) -> String {
        let a = self.abs();
        if a == 0.0 || (1e-4..1e7).contains(&a) || !a.is_finite() {
            format!("{self}")
        } else {
            format!("{self:e}")
        }
    }
}

macro_rules! shown_display {
    ($($t:ty),*) => {$(
        impl Shown for $t {
            fn shown(&self) -> String {
                self.to_string()
            }
        }
    )*};
}
shown_display!(usize, u32, &str, String);

pub(super) struct Validator<'a> {
    pub(super) origin: &'a str,
}

impl Validator<'_> {
    pub(super) fn missing(
        &self,
        field: impl Into<String>,
        expected: impl Into<String>,
    ) -> PresetError {
        PresetError::Missing {
            origin: self.origin.to_string(),
            field: field.into(),
            expected: expected.into(),
        }
    }

    pub(super) fn invalid(
        &self,
        field: impl Into<String>,
        value: impl Shown,
        allowed: impl Into<String>,
    ) -> PresetError {
        PresetError::Invalid {
            origin: self.origin.to_string(),
            field: field.into(),
            value: value.shown(),
            allowed: allowed.into(),
        }
    }

    pub(super) fn topology(
        &self,
        kind: TopologyError,
        field: impl Into<String>,
        value: impl Display,
        problem: impl Into<String>,
    ) -> PresetError {
        PresetError::Topology {
            origin: self.origin.to_string(),
            kind,
            field: field.into(),
            value: value.to_string(),
            problem: problem.into(),
        }
    }

    pub(super) fn req<T>(&self, v: Option<T>, field: &str, expected: &str) -> Res<T> {
        v.ok_or_else(|| self.missing(field, expected))
    }

    /// A name shown on a terminal: refused if it has a control character (an escape sequence
    /// would reach the terminal raw).
    pub(super) fn printable(&self, s: &str, field: &str) -> Res<()> {
        printable(s).map_err(|c| {
            self.invalid(
                field,
                format!("{s:?}"),
                format!(
                    "text without control characters (it has U+{:04X})",
                    c as u32
                ),
            )
        })
    }

    /// A required, finite, strictly positive number.
    pub(super) fn positive(&self, v: Option<f64>, field: &str, what: &str) -> Res<f64> {
        let x = self.req(v, field, what)?;
        self.check_positive(x, field, what)
    }

    pub(super) fn check_positive(&self, x: f64, field: &str, what: &str) -> Res<f64> {
        // `is_normal` also refuses subnormal numbers (< 2.2e-308): no SI quantity of a preset
        // is that small, and derived ones (c0, Z0) would underflow to 0.
        if x.is_normal() && x > 0.0 {
            Ok(x)
        } else {
            Err(self.invalid(field, x, what))
        }
    }

    pub(super) fn finite(&self, x: f64, field: &str, what: &str) -> Res<f64> {
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.invalid(field, x, what))
        }
    }

    pub(super) fn scenario(&self, raw: RawPreset, text_hash: u64) -> Res<Scenario> {
        let name = self.req(raw.name, "name", "the preset's name (a string)")?;
        self.printable(&name, "name")?;
        let description = raw.description.unwrap_or_default();
        let blood = self.blood(raw.blood)?;
        let groups = self.groups(raw.groups)?;
        let outlet_rule = raw.outlets.map(|o| self.outlet_rule(o)).transpose()?;
        let inflow = self.inflow(raw.inflow)?;
        let network = self.network(
            &name,
            blood,
            &groups,
            raw.inlet_node,
            raw.artery,
            outlet_rule.as_ref(),
        )?;
        let solver = self.solver(raw.solver, &network)?;
        let sc = Scenario {
            name,
            description,
            sources: raw.sources,
            network,
            inflow,
            solver,
            outlet_rule,
            text_hash,
        };
        self.size(&sc)?;
        Ok(sc)
    }

    /// Refuses a scenario larger than the solver is given ([`super::budget`]), naming the
    /// setting (`solver.elements_per_m`, `inflow.period_s`), its value and the bound.
    pub(super) fn size(&self, sc: &Scenario) -> Res<()> {
        sc.check_size().map(|_| ()).map_err(|e| {
            let table = match (e.field(), &sc.inflow) {
                ("elements_per_m" | "cfl", _) => "solver.",
                ("period_s", crate::inflow::Inflow::Stevens(_)) => "inflow.stevens.",
                ("period_s", crate::inflow::Inflow::Fourier(_)) => "inflow.fourier.",
                ("period_s", crate::inflow::Inflow::Table(_)) => "inflow.table.",
                _ => "",
            };
            super::setting_error(self.origin, table, e)
        })
    }

    pub(super) fn blood(&self, raw: Option<RawBlood>) -> Res<Blood> {
        let b = self.req(
            raw,
            "blood",
            "a [blood] table with rho_kg_m3, mu_pa_s, zeta",
        )?;
        let rho = self.positive(
            b.rho_kg_m3,
            "blood.rho_kg_m3",
            "a positive density in kg/m^3",
        )?;
        let mu = self.req(b.mu_pa_s, "blood.mu_pa_s", "a dynamic viscosity in Pa s")?;
        if !(mu.is_finite() && mu >= 0.0) {
            return Err(self.invalid("blood.mu_pa_s", mu, "a non-negative viscosity in Pa s"));
        }
        let zeta = self.req(b.zeta, "blood.zeta", "the velocity-profile parameter zeta")?;
        if !(zeta.is_finite() && zeta >= 0.0) {
            return Err(self.invalid(
                "blood.zeta",
                zeta,
                "zeta = (2 - alpha)/(alpha - 1) >= 0 (9 in Brault et al., 2 for Poiseuille)",
            ));
        }
        Ok(Blood { rho, mu, zeta })
    }

    pub(super) fn groups(&self, raw: Option<Vec<String>>) -> Res<Vec<String>> {
        let groups = self.req(
            raw,
            "groups",
            "a list of group names, e.g. [\"aorta\", ...]",
        )?;
        if groups.is_empty() {
            return Err(self.invalid("groups", "[]", "at least one group name"));
        }
        let mut seen = BTreeSet::new();
        for (i, g) in groups.iter().enumerate() {
            self.printable(g, &format!("groups[{i}]"))?;
            if !seen.insert(g.as_str()) {
                return Err(self.invalid("groups", format!("{g:?}"), "each group name once"));
            }
        }
        Ok(groups)
    }

    pub(super) fn outlet_rule(&self, o: RawOutlets) -> Res<OutletRule> {
        let s = self.positive(
            o.resistance_scale,
            "outlets.resistance_scale",
            "a positive factor on the terminal resistances",
        )?;
        let c = self.positive(
            o.peripheral_compliance_ml_per_mmhg,
            "outlets.peripheral_compliance_ml_per_mmhg",
            "a positive total peripheral compliance in ml/mmHg",
        )?;
        let pv = self.finite(
            o.p_venous_mmhg.unwrap_or(0.0),
            "outlets.p_venous_mmhg",
            "a finite venous pressure in mmHg",
        )?;
        Ok(OutletRule {
            resistance_scale: s,
            peripheral_compliance_m3_per_pa: c * 1e-6 / PA_PER_MMHG,
            p_venous_pa: mmhg_to_pa(pv),
        })
    }
}

/// `Ok` if `s` has no control character, else the first one.
pub fn printable(s: &str) -> Result<(), char> {
    match s.chars().find(|c| c.is_control()) {
        Some(c) => Err(c),
        None => Ok(()),
    }
}
