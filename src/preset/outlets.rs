//! Outlet models of the terminal arteries and the `[outlets]` rule.

use super::raw::RawArtery;
use super::validate::{Res, Validator};
use super::OutletRule;
use crate::network::{Blood, Outlet, Vessel, VesselIdx};

/// The outlet model of one terminal as the preset gives it (before the `[outlets]` rule and
/// the default venous pressure are applied).
pub(super) enum OutletSpec {
    /// `rt`: an RCR windkessel derived by the `[outlets]` rule.
    Derived { rt: f64 },
    /// `reflection`: a pure reflection outlet.
    Reflection { rt: f64 },
    /// `r_pa_s_per_m3` (+ `p_venous_pa`): a pure resistance.
    Resistance { r: f64, p_venous: Option<f64> },
    /// `r1_pa_s_per_m3`, `c_m3_per_pa`, `r2_pa_s_per_m3` (+ `l_pa_s2_per_m3`, `p_venous_pa`): an
    /// RCR windkessel, or with `l` the four-element one.
    Explicit {
        r1: f64,
        c: f64,
        r2: f64,
        l: Option<f64>,
        p_venous: Option<f64>,
    },
}

impl OutletSpec {
    /// The field that names the model in the preset (for errors about the model as a whole).
    pub(super) fn field(&self) -> &'static str {
        match self {
            OutletSpec::Derived { .. } => "rt",
            OutletSpec::Reflection { .. } => "reflection",
            OutletSpec::Resistance { .. } => "r_pa_s_per_m3",
            OutletSpec::Explicit { .. } => "r1_pa_s_per_m3",
        }
    }
}

/// The outlet models a terminal artery may give, as the errors list them.
const OUTLET_MODELS: &str = "rt (with [outlets]), reflection, r_pa_s_per_m3 (resistance), or \
     r1_pa_s_per_m3 + c_m3_per_pa + r2_pa_s_per_m3 (windkessel; with l_pa_s2_per_m3 the \
     four-element one)";

impl Validator<'_> {
    pub(super) fn outlet_spec(&self, a: &RawArtery, p: &str) -> Res<Option<OutletSpec>> {
        let fld = |name: &str| format!("{p}.{name}");
        let resistance = a.r_pa_s_per_m3.is_some();
        // The venous pressure goes with a resistance if there is one, else with a windkessel.
        let explicit = a.r1_pa_s_per_m3.is_some()
            || a.c_m3_per_pa.is_some()
            || a.r2_pa_s_per_m3.is_some()
            || a.l_pa_s2_per_m3.is_some()
            || (a.p_venous_pa.is_some() && !resistance);
        let kinds = [
            ("rt", a.rt.is_some()),
            ("reflection", a.reflection.is_some()),
            ("r_pa_s_per_m3", resistance),
            (
                "r1_pa_s_per_m3/c_m3_per_pa/r2_pa_s_per_m3/l_pa_s2_per_m3",
                explicit,
            ),
        ];
        let given: Vec<&str> = kinds.iter().filter(|k| k.1).map(|k| k.0).collect();
        if given.len() > 1 {
            return Err(self.invalid(
                fld(given[0]),
                given.join(" and "),
                "one outlet model: rt (derived windkessel), reflection, r_pa_s_per_m3 \
                 (resistance), or r1/c/r2[/l] (windkessel)",
            ));
        }
        let p_venous = a
            .p_venous_pa
            .map(|v| self.finite(v, &fld("p_venous_pa"), "a finite pressure in Pa"))
            .transpose()?;
        if let Some(rt) = a.rt {
            if !(rt.is_finite() && rt > -1.0 && rt < 1.0) {
                return Err(self.invalid(fld("rt"), rt, "a reflection coefficient in (-1, 1)"));
            }
            return Ok(Some(OutletSpec::Derived { rt }));
        }
        if let Some(rt) = a.reflection {
            if !(rt.is_finite() && (-1.0..=1.0).contains(&rt)) {
                return Err(self.invalid(
                    fld("reflection"),
                    rt,
                    "a reflection coefficient in [-1, 1]",
                ));
            }
            return Ok(Some(OutletSpec::Reflection { rt }));
        }
        if resistance {
            let r = self.positive(
                a.r_pa_s_per_m3,
                &fld("r_pa_s_per_m3"),
                "a positive resistance in Pa s/m^3",
            )?;
            return Ok(Some(OutletSpec::Resistance { r, p_venous }));
        }
        if explicit {
            return self.explicit_windkessel(a, p, p_venous).map(Some);
        }
        Ok(None)
    }

    /// r1, c, r2 (all required and positive) and the optional inertance l (positive).
    fn explicit_windkessel(
        &self,
        a: &RawArtery,
        p: &str,
        p_venous: Option<f64>,
    ) -> Res<OutletSpec> {
        let fld = |name: &str| format!("{p}.{name}");
        let r1 = self.positive(
            a.r1_pa_s_per_m3,
            &fld("r1_pa_s_per_m3"),
            "a positive resistance in Pa s/m^3",
        )?;
        let c = self.positive(
            a.c_m3_per_pa,
            &fld("c_m3_per_pa"),
            "a positive compliance in m^3/Pa",
        )?;
        let r2 = self.positive(
            a.r2_pa_s_per_m3,
            &fld("r2_pa_s_per_m3"),
            "a positive resistance in Pa s/m^3",
        )?;
        let l = a
            .l_pa_s2_per_m3
            .map(|l| {
                self.check_positive(
                    l,
                    &fld("l_pa_s2_per_m3"),
                    "a positive inertance in Pa s^2/m^3",
                )
            })
            .transpose()?;
        Ok(OutletSpec::Explicit {
            r1,
            c,
            r2,
            l,
            p_venous,
        })
    }

    /// The outlet conditions of the terminals, applying the `[outlets]` rule to `rt` terminals.
    pub(super) fn outlets(
        &self,
        vessels: &[Vessel],
        ids: &[u32],
        terminals: Vec<(VesselIdx, usize, Option<OutletSpec>)>,
        blood: &Blood,
        rule: Option<&OutletRule>,
    ) -> Res<Vec<(VesselIdx, Outlet)>> {
        // R_T implied by rt, for the compliance shares.
        let mut inv_rt_sum = 0.0;
        for (i, _, spec) in &terminals {
            match spec {
                Some(OutletSpec::Derived { rt }) => {
                    let v = &vessels[*i];
                    let z0 = v.impedance_at(v.length_m, blood.rho);
                    inv_rt_sum += (1.0 - rt) / (z0 * (1.0 + rt));
                }
                Some(
                    OutletSpec::Reflection { .. }
                    | OutletSpec::Resistance { .. }
                    | OutletSpec::Explicit { .. },
                )
                | None => {}
            }
        }
        // The venous pressure of an explicit model that gives none: the rule's, else 0.
        let default_pv = rule.map_or(0.0, |r| r.p_venous_pa);
        let mut out = Vec::with_capacity(terminals.len());
        for (i, k, spec) in terminals {
            let p = format!("artery[id={}]", ids[k]);
            let outlet = match spec {
                None => {
                    return Err(self.missing(
                        format!("{p}.rt"),
                        format!("an outlet model for this terminal artery: {OUTLET_MODELS}"),
                    ))
                }
                Some(OutletSpec::Reflection { rt }) => Outlet::Reflection { rt },
                Some(OutletSpec::Resistance { r, p_venous }) => Outlet::Resistance {
                    r,
                    p_venous: p_venous.unwrap_or(default_pv),
                },
                Some(OutletSpec::Explicit {
                    r1,
                    c,
                    r2,
                    l: None,
                    p_venous,
                }) => Outlet::Windkessel {
                    r1,
                    c,
                    r2,
                    p_venous: p_venous.unwrap_or(default_pv),
                },
                Some(OutletSpec::Explicit {
                    r1,
                    c,
                    r2,
                    l: Some(l),
                    p_venous,
                }) => Outlet::Windkessel4 {
                    r1,
                    l,
                    c,
                    r2,
                    p_venous: p_venous.unwrap_or(default_pv),
                },
                Some(OutletSpec::Derived { rt }) => {
                    self.derived(&p, &vessels[i], rt, blood, rule, inv_rt_sum)?
                }
            };
            out.push((i, outlet));
        }
        Ok(out)
    }

    /// The windkessel of terminal `p` derived from its reflection coefficient `rt` by the
    /// `[outlets]` rule: R1 = Z0, R_T = Z0 (1 + rt) / (1 - rt), R2 = resistance_scale R_T - Z0,
    /// C its share (by 1 / R_T) of the peripheral compliance.
    fn derived(
        &self,
        p: &str,
        v: &Vessel,
        rt: f64,
        blood: &Blood,
        rule: Option<&OutletRule>,
        inv_rt_sum: f64,
    ) -> Res<Outlet> {
        let rule = rule.ok_or_else(|| {
            self.missing(
                "outlets",
                format!(
                    "an [outlets] table (resistance_scale, peripheral_compliance_ml_per_mmhg) to derive {p}'s windkessel from rt"
                ),
            )
        })?;
        let z0 = v.impedance_at(v.length_m, blood.rho);
        let r_t = z0 * (1.0 + rt) / (1.0 - rt);
        let s = rule.resistance_scale;
        let r2 = s * r_t - z0;
        if r2.is_nan() || r2 <= 0.0 {
            return Err(self.invalid(
                format!("{p}.rt"),
                rt,
                format!(
                    "R2 = resistance_scale R_T - Z0 = {r2:.4e} Pa s/m^3 must be positive (Z0 = {z0:.4e}, R_T = {r_t:.4e}, resistance_scale = {s}): rt must exceed (1 - s)/(1 + s) = {:.4}",
                    (1.0 - s) / (1.0 + s)
                ),
            ));
        }
        Ok(Outlet::Windkessel {
            r1: z0,
            c: rule.peripheral_compliance_m3_per_pa / r_t / inv_rt_sum,
            r2,
            p_venous: rule.p_venous_pa,
        })
    }
}
