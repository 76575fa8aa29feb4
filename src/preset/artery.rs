//! One `[[artery]]` table: geometry, stiffness, external pressure.

use super::outlets::OutletSpec;
use super::raw::{RawArtery, RawBetaTable, RawLogistic};
use super::validate::{list, Res, Shown, Validator};
use crate::network::{Blood, End, Start, Stiffness, Vessel};

/// An artery after its own fields are checked, before the topology is built.
pub(super) struct Checked {
    pub(super) vessel: Vessel,
    pub(super) outlet: Option<OutletSpec>,
}

impl Validator<'_> {
    pub(super) fn artery(
        &self,
        a: &RawArtery,
        id: u32,
        groups: &[String],
        blood: &Blood,
    ) -> Res<Checked> {
        let p = format!("artery[id={id}]");
        let fld = |name: &str| format!("{p}.{name}");
        let name = a.name.clone().unwrap_or_else(|| format!("artery {id}"));
        self.printable(&name, &fld("name"))?;
        let group_name = self.req(
            a.group.as_ref(),
            &fld("group"),
            "one of the preset's groups",
        )?;
        let group = groups.iter().position(|g| g == group_name).ok_or_else(|| {
            self.invalid(
                fld("group"),
                format!("{group_name:?}"),
                format!("one of the groups {groups:?}"),
            )
        })?;
        let length = self.positive(a.length_m, &fld("length_m"), "a positive length in m")?;

        let (a0_in, a0_out) = match (a.a0_m2, a.a0_in_m2, a.a0_out_m2) {
            (Some(a0), None, None) => {
                let a0 = self.check_positive(a0, &fld("a0_m2"), "a positive area in m^2")?;
                (a0, a0)
            }
            (None, Some(ai), Some(ao)) => (
                self.check_positive(ai, &fld("a0_in_m2"), "a positive area in m^2")?,
                self.check_positive(ao, &fld("a0_out_m2"), "a positive area in m^2")?,
            ),
            (None, None, None) => {
                return Err(self.missing(
                    fld("a0_m2"),
                    "the reference area a0_m2 (or a0_in_m2 and a0_out_m2 for a taper)",
                ))
            }
            (None, Some(_), None) => {
                return Err(self.missing(fld("a0_out_m2"), "the outlet area of a tapered vessel"))
            }
            (None, None, Some(_)) => {
                return Err(self.missing(fld("a0_in_m2"), "the inlet area of a tapered vessel"))
            }
            (Some(a0), _, _) => {
                return Err(self.invalid(
                    fld("a0_m2"),
                    a0,
                    "either a0_m2 or a0_in_m2 + a0_out_m2, not both",
                ))
            }
        };

        let stiffness = self.stiffness(a, &p, length, a0_in, a0_out)?;
        let p_ext = self.finite(
            a.p_ext_pa.unwrap_or(0.0),
            &fld("p_ext_pa"),
            "a finite external pressure in Pa",
        )?;

        let vessel = Vessel {
            id,
            name,
            group,
            length_m: length,
            a0_in_m2: a0_in,
            a0_out_m2: a0_out,
            stiffness,
            p_ext_pa: p_ext,
            start: Start::Inlet,
            end: End::Outlet(0),
        };
        // c0 must be defined (positive beta) everywhere; checked by stiffness().
        debug_assert!(vessel.c0_at(0.0, blood.rho) > 0.0);
        self.wave_speed(a, &p, &vessel, blood)?;
        let outlet = self.outlet_spec(a, &p)?;
        Ok(Checked { vessel, outlet })
    }

    /// Refuses a wall whose wave speed at rest exceeds [`super::budget::MAX_C0`] anywhere
    /// (ends and midpoint), naming the area, stiffness and density it comes from.
    fn wave_speed(&self, a: &RawArtery, p: &str, v: &Vessel, blood: &Blood) -> Res<()> {
        let max = super::budget::MAX_C0;
        let c0 = [0.0, 0.5, 1.0]
            .iter()
            .map(|f| v.c0_at(f * v.length_m, blood.rho))
            .fold(0.0, f64::max);
        if c0 <= max {
            return Ok(());
        }
        let mut given: Vec<String> = [
            ("a0_m2", a.a0_m2),
            ("a0_in_m2", a.a0_in_m2),
            ("a0_out_m2", a.a0_out_m2),
            ("beta_pa_per_m", a.beta_pa_per_m),
            ("young_modulus_pa", a.young_modulus_pa),
            ("wall_thickness_m", a.wall_thickness_m),
            ("poisson_ratio", a.poisson_ratio),
        ]
        .iter()
        .filter_map(|(k, x)| x.map(|x| format!("{k} = {}", x.shown())))
        .collect();
        if let Some(l) = &a.beta_logistic {
            given.extend(
                [
                    ("beta_logistic.beta0_pa_per_m", l.beta0_pa_per_m),
                    ("beta_logistic.factor", l.factor),
                ]
                .iter()
                .filter_map(|(k, x)| x.map(|x| format!("{k} = {}", x.shown()))),
            );
        }
        if let Some(t) = a.beta_table.as_ref().and_then(|t| t.beta_pa_per_m.as_ref()) {
            let top = t.iter().copied().fold(0.0, f64::max);
            given.push(format!("beta_table.beta_pa_per_m up to {}", top.shown()));
        }
        given.push(format!("blood.rho_kg_m3 = {}", blood.rho.shown()));
        Err(self.invalid(
            format!("{p}.wave speed at rest"),
            c0,
            format!(
                "a wall whose wave speed at rest c0 = sqrt(beta sqrt(A0) / (2 rho)) is at most \
                 {max} m/s (arteries: 3-20 m/s); it follows from {}",
                given.join(", ")
            ),
        ))
    }

    pub(super) fn stiffness(
        &self,
        a: &RawArtery,
        p: &str,
        length: f64,
        a0_in: f64,
        a0_out: f64,
    ) -> Res<Stiffness> {
        let fld = |name: &str| format!("{p}.{name}");
        let eh = a.young_modulus_pa.is_some() || a.wall_thickness_m.is_some();
        let forms = [
            ("beta_pa_per_m", a.beta_pa_per_m.is_some()),
            ("young_modulus_pa + wall_thickness_m", eh),
            ("beta_table", a.beta_table.is_some()),
            ("beta_logistic", a.beta_logistic.is_some()),
        ];
        let given: Vec<&str> = forms.iter().filter(|f| f.1).map(|f| f.0).collect();
        let expected = "the wall stiffness: beta_pa_per_m, young_modulus_pa + wall_thickness_m, \
                        beta_table or beta_logistic";
        if given.is_empty() {
            return Err(self.missing(fld("beta_pa_per_m"), expected));
        }
        if given.len() > 1 {
            return Err(self.invalid(
                fld("beta_pa_per_m"),
                given.join(" and "),
                format!("only one of {expected}"),
            ));
        }
        if a.poisson_ratio.is_some() && !eh {
            return Err(self.invalid(
                fld("poisson_ratio"),
                a.poisson_ratio.unwrap_or_default(),
                "a Poisson ratio only with young_modulus_pa + wall_thickness_m",
            ));
        }
        let beta_what = "a positive stiffness beta in Pa/m";
        if let Some(b) = a.beta_pa_per_m {
            return Ok(Stiffness::Uniform(self.check_positive(
                b,
                &fld("beta_pa_per_m"),
                beta_what,
            )?));
        }
        if eh {
            return self.wall_beta(a, p, a0_in, a0_out);
        }
        if let Some(t) = &a.beta_table {
            return self.beta_table(t, p, length);
        }
        if let Some(l) = &a.beta_logistic {
            return self.beta_logistic(l, p, length);
        }
        Err(self.missing(fld("beta_pa_per_m"), expected))
    }

    /// beta from Young's modulus, wall thickness and Poisson ratio (untapered vessels only).
    fn wall_beta(&self, a: &RawArtery, p: &str, a0_in: f64, a0_out: f64) -> Res<Stiffness> {
        let fld = |name: &str| format!("{p}.{name}");
        let e = self.positive(
            a.young_modulus_pa,
            &fld("young_modulus_pa"),
            "a positive Young's modulus in Pa",
        )?;
        let h = self.positive(
            a.wall_thickness_m,
            &fld("wall_thickness_m"),
            "a positive wall thickness in m",
        )?;
        let nu = a.poisson_ratio.unwrap_or(0.5);
        if !(0.0..=0.5).contains(&nu) {
            return Err(self.invalid(fld("poisson_ratio"), nu, "a Poisson ratio in [0, 0.5]"));
        }
        if a0_in != a0_out {
            return Err(self.invalid(
                fld("young_modulus_pa"),
                e,
                "E and h only for an untapered vessel (give beta_table for a taper)",
            ));
        }
        Ok(Stiffness::Uniform(crate::network::beta_from_wall(
            e, h, nu, a0_in,
        )))
    }

    /// A `beta_table`: positions strictly increasing over [0, L], positive values.
    fn beta_table(&self, t: &RawBetaTable, p: &str, length: f64) -> Res<Stiffness> {
        let fld = |name: &str| format!("{p}.{name}");
        let beta_what = "a positive stiffness beta in Pa/m";
        let fx = fld("beta_table.x_m");
        let fb = fld("beta_table.beta_pa_per_m");
        let x = self.req(t.x_m.clone(), &fx, "the sample positions in m")?;
        let b = self.req(t.beta_pa_per_m.clone(), &fb, "the beta samples in Pa/m")?;
        if x.len() < 2 {
            return Err(self.invalid(fx, list(&x), "at least two sample positions in m"));
        }
        if x.len() != b.len() {
            return Err(self.invalid(
                fb,
                format!("{} values", b.len()),
                format!("one value per position ({} positions in {fx})", x.len()),
            ));
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(self.invalid(format!("{fx}[{i}]"), x[i], "finite positions in m"));
        }
        if let Some(i) = x
            .windows(2)
            .position(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
        {
            return Err(self.invalid(
                format!("{fx}[{}]", i + 1),
                x[i + 1],
                format!("positions increasing strictly (after {})", x[i].shown()),
            ));
        }
        let tol = 1e-9 * length;
        let (x0, xl) = (x[0], x[x.len() - 1]);
        if !(x0.abs() <= tol && xl >= length - tol) {
            return Err(self.invalid(
                fx,
                list(&[x0, xl]),
                format!("samples covering [0, length_m] = [0, {}] m", length.shown()),
            ));
        }
        if let Some(i) = b.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
            return Err(self.invalid(format!("{fb}[{i}]"), b[i], beta_what));
        }
        Ok(Stiffness::Table { x_m: x, beta: b })
    }

    /// A `beta_logistic` stiffened section inside [0, L].
    fn beta_logistic(&self, l: &RawLogistic, p: &str, length: f64) -> Res<Stiffness> {
        let beta_what = "a positive stiffness beta in Pa/m";
        let f = |n: &str| format!("{p}.beta_logistic.{n}");
        let beta0 = self.positive(l.beta0_pa_per_m, &f("beta0_pa_per_m"), beta_what)?;
        let factor = self.positive(l.factor, &f("factor"), "a positive stiffening factor")?;
        let x1 = self.req(
            l.x1_m,
            &f("x1_m"),
            "the start of the stiffened section in m",
        )?;
        let x2 = self.req(l.x2_m, &f("x2_m"), "the end of the stiffened section in m")?;
        if !(x1.is_finite() && x2.is_finite() && 0.0 <= x1 && x1 < x2 && x2 <= length) {
            // Name the end that is out of place (x1 first: it is checked against 0 and x2).
            let (key, value) = if !(x1.is_finite() && 0.0 <= x1 && x1 < length) {
                ("x1_m", x1)
            } else {
                ("x2_m", x2)
            };
            return Err(self.invalid(
                f(key),
                format!(
                    "{} (x1_m = {}, x2_m = {})",
                    value.shown(),
                    x1.shown(),
                    x2.shown()
                ),
                format!("0 <= x1_m < x2_m <= length_m = {} m", length.shown()),
            ));
        }
        let k = self.positive(l.k_per_m, &f("k_per_m"), "a positive steepness in 1/m")?;
        Ok(Stiffness::Logistic {
            beta0,
            factor,
            x1_m: x1,
            x2_m: x2,
            k_per_m: k,
        })
    }
}
