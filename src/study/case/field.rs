//! The random field along a path of arteries (`[field]`; see the module docs of [`super`]):
//! its type, its validation and its precomputed tables. The field is on the wave speed c0
//! (`quantity = "c0"`, the default: beta = 2 rho c0^2 / sqrt(A0) at each table node) or on the
//! wall parameter beta itself (`quantity = "beta"`, Pa/m). A field on A0 is not offered: an
//! artery's reference area is a linear taper of its radius (no table of A0(x) the solver
//! reads), so a random A0(x) would need a new wall description in the network and the solver.

use super::raw::{Closed, KernelName, NamedMean, RawField, RawMean};
use super::{num, Res, V};
use crate::network::{End, Network, Start, VesselIdx};
use crate::uq::{KarhunenLoeve, Kernel};

/// The quantity a field is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FieldQuantity {
    /// Wave speed at rest c0 [m/s].
    C0,
    /// Wall parameter beta [Pa/m].
    Beta,
}

impl FieldQuantity {
    /// The name in case files.
    pub fn name(self) -> &'static str {
        match self {
            FieldQuantity::C0 => "c0",
            FieldQuantity::Beta => "beta",
        }
    }

    /// The unit of the field's values.
    pub fn unit(self) -> &'static str {
        match self {
            FieldQuantity::C0 => "m/s",
            FieldQuantity::Beta => "Pa/m",
        }
    }

    /// The nominal value of the quantity at `x` along a vessel.
    fn nominal(self, v: &crate::network::Vessel, x: f64, rho: f64) -> f64 {
        match self {
            FieldQuantity::C0 => v.c0_at(x, rho),
            FieldQuantity::Beta => v.stiffness.beta_at(x),
        }
    }
}

/// The random field along a path of arteries (see the module docs). The values (mean,
/// sigma) are in the unit of its [`FieldQuantity`] (m/s for c0, Pa/m for beta), whatever the
/// `_m_s` of their names says.
#[derive(Clone, Debug)]
pub struct C0Field {
    /// What the field is on.
    pub quantity: FieldQuantity,
    /// User ids along the path.
    pub arteries: Vec<u32>,
    /// Their vessel indices.
    pub vessels: Vec<VesselIdx>,
    /// Path coordinate of each artery's inlet [m].
    pub starts_m: Vec<f64>,
    /// Path length l [m].
    pub length_m: f64,
    /// Knots of the piecewise-linear mean profile (s [m], c0 [m/s]).
    pub mean_s_m: Vec<f64>,
    pub mean_c0_m_s: Vec<f64>,
    /// sigma at s = 0 and s = l [m/s].
    pub sigma_start_m_s: f64,
    pub sigma_end_m_s: f64,
    pub corr_length_m: f64,
    pub modes: usize,
    pub kl: KarhunenLoeve,
    /// Node spacing of the beta tables [m].
    pub table_spacing_m: f64,
    /// Whether the field is applied to the arteries (the case has `kl_mode` inputs).
    pub applied: bool,
    /// Per artery of the path: local table abscissae and, at those nodes, mu, sigma and the
    /// scaled modes sqrt(lambda_i) r_i.
    pub tables: Vec<FieldTable>,
}

/// The field's precomputed values along one artery.
#[derive(Clone, Debug)]
pub struct FieldTable {
    pub vessel: VesselIdx,
    /// Local abscissae [m] from the artery inlet, both ends included.
    pub x_m: Vec<f64>,
    pub mu: Vec<f64>,
    pub sigma: Vec<f64>,
    /// `scaled_modes[i][k] = sqrt(lambda_i) r_i(s_k)`.
    pub scaled_modes: Vec<Vec<f64>>,
}

impl C0Field {
    /// Mean profile mu(s) [m/s].
    pub fn mu(&self, s: f64) -> f64 {
        crate::network::interp_linear(&self.mean_s_m, &self.mean_c0_m_s, s)
    }

    /// sigma(s) [m/s].
    pub fn sigma(&self, s: f64) -> f64 {
        let t = (s / self.length_m).clamp(0.0, 1.0);
        self.sigma_start_m_s + t * (self.sigma_end_m_s - self.sigma_start_m_s)
    }

    /// Pointwise standard deviation of the truncated field [m/s].
    pub fn std_at(&self, s: f64) -> f64 {
        self.sigma(s) * self.kl.truncated_variance(s, self.modes).sqrt()
    }

    /// Fraction of the field's (integrated) variance the `modes` modes keep.
    pub fn variance_fraction(&self) -> f64 {
        self.kl.variance_fraction(self.modes)
    }

    /// Mean of mu and of the pointwise std over artery `k` of the path (midpoint rule, 200
    /// intervals).
    pub fn artery_average(&self, k: usize) -> (f64, f64) {
        let s0 = self.starts_m[k];
        let s1 = self.starts_m.get(k + 1).copied().unwrap_or(self.length_m);
        let n = 200;
        let h = (s1 - s0) / n as f64;
        let (mut m, mut sd) = (0.0, 0.0);
        for i in 0..n {
            let s = s0 + (i as f64 + 0.5) * h;
            m += self.mu(s);
            sd += self.std_at(s);
        }
        (m / n as f64, sd / n as f64)
    }
}

/// The path of a field: vessel indices and each artery's start coordinate [m].
struct Path {
    vessels: Vec<VesselIdx>,
    starts: Vec<f64>,
    length: f64,
}

pub(super) fn field(v: &V<'_>, mut f: RawField, net: &Network, applied: bool) -> Res<C0Field> {
    let ids = f.arteries.take().ok_or_else(|| {
        v.missing(
            "field.arteries",
            "the artery ids along the path, proximal first",
        )
    })?;
    let path = path(v, &ids, net)?;
    let quantity = match f.quantity.take().unwrap_or(Closed::Known(FieldQuantity::C0)) {
        Closed::Known(q) => q,
        Closed::Unknown(q) => {
            return Err(v.invalid(
                "field.quantity",
                format!("\"{q}\""),
                "\"c0\" or \"beta\" (a field on A0 is not offered: arteries have a linear radius taper, no A0 table)",
            ))
        }
    };
    let (mean_s, mean_c0) = mean_profile(v, f.mean.take(), &path, net, quantity)?;
    let mu = |s: f64| crate::network::interp_linear(&mean_s, &mean_c0, s);
    let (p0, p1) = sigma_percents(v, &f)?;
    let corr = correlation_length(v, &f, path.length)?;
    let kernel = match f
        .kernel
        .clone()
        .unwrap_or(Closed::Known(KernelName::Gaussian))
    {
        Closed::Known(KernelName::Gaussian) => Kernel::Gaussian { corr_length: corr },
        Closed::Known(KernelName::Exponential) => Kernel::Exponential { corr_length: corr },
        Closed::Unknown(k) => {
            return Err(v.invalid(
                "field.kernel",
                format!("\"{k}\""),
                "\"gaussian\" or \"exponential\"",
            ))
        }
    };
    let (modes, nodes, spacing) = resolution(v, &f, path.length)?;
    let kl = KarhunenLoeve::new(kernel, 0.0, path.length, nodes).map_err(|e| {
        v.invalid(
            "field (correlation_length_m, nystrom_nodes)",
            format!("({} m, {nodes})", num(corr)),
            format!("a KL expansion that can be computed: {e}"),
        )
    })?;
    let mut fld = C0Field {
        quantity,
        arteries: ids,
        vessels: path.vessels,
        starts_m: path.starts,
        length_m: path.length,
        sigma_start_m_s: p0 / 100.0 * mu(0.0),
        sigma_end_m_s: p1 / 100.0 * mu(path.length),
        mean_s_m: mean_s,
        mean_c0_m_s: mean_c0,
        corr_length_m: corr,
        modes,
        kl,
        table_spacing_m: spacing,
        applied,
        tables: Vec::new(),
    };
    fld.tables = tables(v, &fld, net, p0)?;
    Ok(fld)
}

/// The listed arteries, checked to exist and to form a contiguous path.
fn path(v: &V<'_>, ids: &[u32], net: &Network) -> Res<Path> {
    if ids.is_empty() {
        return Err(v.invalid("field.arteries", "[]", "at least one artery id"));
    }
    let mut vessels: Vec<VesselIdx> = Vec::new();
    for (k, &id) in ids.iter().enumerate() {
        let vi = net.index_of(id).ok_or_else(|| {
            v.invalid(
                &format!("field.arteries[{k}]"),
                id.to_string(),
                format!("an artery id of network `{}`", net.name),
            )
        })?;
        if let Some(&prev) = vessels.last() {
            let ok = match (net.vessels[prev].end, net.vessels[vi].start) {
                (End::Junction(a), Start::Junction(b)) => a == b,
                _ => false,
            };
            if !ok {
                return Err(v.invalid(&format!("field.arteries[{k}]"), id.to_string(), format!("an artery starting at the junction where artery {} ends (the path must be contiguous)", ids[k - 1])));
            }
        }
        vessels.push(vi);
    }
    let mut starts = Vec::new();
    let mut s = 0.0;
    for &vi in &vessels {
        starts.push(s);
        s += net.vessels[vi].length_m;
    }
    Ok(Path {
        vessels,
        starts,
        length: s,
    })
}

/// Knots (s [m], c0 [m/s]) of the mean profile: "nominal" (see [`nominal_mean_profile`]), or
/// the given table.
fn mean_profile(
    v: &V<'_>,
    mean: Option<RawMean>,
    path: &Path,
    net: &Network,
    quantity: FieldQuantity,
) -> Res<(Vec<f64>, Vec<f64>)> {
    let rho = net.blood.rho;
    match mean.unwrap_or(RawMean::Named(Closed::Known(NamedMean::Nominal))) {
        RawMean::Named(Closed::Known(NamedMean::Nominal)) => {
            let c0s: Vec<f64> = path
                .vessels
                .iter()
                .map(|&vi| {
                    let vessel = &net.vessels[vi];
                    quantity.nominal(vessel, 0.5 * vessel.length_m, rho)
                })
                .collect();
            let lengths: Vec<f64> = path
                .vessels
                .iter()
                .map(|&vi| net.vessels[vi].length_m)
                .collect();
            Ok(nominal_mean_profile(&path.starts, &lengths, &c0s))
        }
        RawMean::Named(Closed::Unknown(n)) => Err(v.invalid(
            "field.mean",
            format!("\"{n}\""),
            "\"nominal\" or a table { s_m = [..], c0_m_s = [..] }",
        )),
        RawMean::Table { .. } if quantity != FieldQuantity::C0 => Err(v.invalid(
            "field.mean",
            "a table { s_m, c0_m_s }",
            format!(
                "\"nominal\" for a field on {} (a mean table gives c0)",
                quantity.name()
            ),
        )),
        RawMean::Table { s_m, c0_m_s } => {
            if s_m.len() != c0_m_s.len() || s_m.is_empty() {
                return Err(v.invalid(
                    "field.mean.c0_m_s",
                    format!("{} values", c0_m_s.len()),
                    format!("as many values as field.mean.s_m ({})", s_m.len()),
                ));
            }
            if s_m.windows(2).any(|w| !(w[1] > w[0])) {
                return Err(v.invalid(
                    "field.mean.s_m",
                    format!("{s_m:?}"),
                    "strictly increasing path coordinates [m]",
                ));
            }
            if let Some(c) = c0_m_s.iter().find(|c| !(**c > 0.0)) {
                return Err(v.invalid("field.mean.c0_m_s", num(*c), "wave speeds > 0 m/s"));
            }
            Ok((s_m, c0_m_s))
        }
    }
}

/// sigma at the two ends, % of the local mean.
fn sigma_percents(v: &V<'_>, f: &RawField) -> Res<(f64, f64)> {
    let p0 = f.sigma_start_percent.ok_or_else(|| {
        v.missing(
            "field.sigma_start_percent",
            "sigma at the proximal end, % of the local mean",
        )
    })?;
    let p1 = f.sigma_end_percent.ok_or_else(|| {
        v.missing(
            "field.sigma_end_percent",
            "sigma at the distal end, % of the local mean",
        )
    })?;
    for (x, name) in [
        (p0, "field.sigma_start_percent"),
        (p1, "field.sigma_end_percent"),
    ] {
        if !(0.0..100.0).contains(&x) {
            return Err(v.invalid(name, num(x), "a percentage in [0, 100)"));
        }
    }
    Ok((p0, p1))
}

/// The correlation length [m], given or as a fraction of the path length.
fn correlation_length(v: &V<'_>, f: &RawField, length: f64) -> Res<f64> {
    match (f.correlation_length_m, f.correlation_length_fraction) {
        (Some(c), None) => v.positive(c, "field.correlation_length_m"),
        (None, Some(fr)) => {
            let fr = v.positive(fr, "field.correlation_length_fraction")?;
            // A tiny fraction can underflow to a zero length (5e-324 x 1 m).
            let c = fr * length;
            if c.is_finite() && c > 0.0 {
                Ok(c)
            } else {
                Err(v.invalid(
                    "field.correlation_length_fraction",
                    num(fr),
                    format!(
                        "a fraction > 0 whose length (x {} m, the path) is a finite number > 0",
                        num(length)
                    ),
                ))
            }
        }
        _ => Err(v.invalid(
            "field.correlation_length_m",
            "both or neither of correlation_length_m / correlation_length_fraction",
            "exactly one of them",
        )),
    }
}

/// Modes kept, Nystrom nodes and table spacing [m].
fn resolution(v: &V<'_>, f: &RawField, length: f64) -> Res<(usize, usize, f64)> {
    let modes = f
        .modes
        .ok_or_else(|| v.missing("field.modes", "the number of KL modes kept"))?;
    let nodes = f.nystrom_nodes.unwrap_or(200);
    if !(1..=2000).contains(&nodes) {
        return Err(v.invalid("field.nystrom_nodes", nodes.to_string(), "1..=2000"));
    }
    if !(1..=nodes.min(20)).contains(&modes) {
        return Err(v.invalid(
            "field.modes",
            modes.to_string(),
            format!("1..={}", nodes.min(20)),
        ));
    }
    let spacing = f.table_spacing_m.unwrap_or(0.01);
    if !(spacing.is_finite() && spacing > 0.0 && spacing <= length) {
        return Err(v.invalid(
            "field.table_spacing_m",
            num(spacing),
            format!("a spacing in (0, {}] m (the path length)", num(length)),
        ));
    }
    Ok((modes, nodes, spacing))
}

/// The per-artery tables; for an applied field, checks that no grid point can make c0 <= 0.
fn tables(v: &V<'_>, f: &C0Field, net: &Network, p0: f64) -> Res<Vec<FieldTable>> {
    let modes = f.modes;
    let lambdas: Vec<f64> =
        f.kl.eigenvalues()
            .iter()
            .take(modes)
            .map(|l| l.max(0.0).sqrt())
            .collect();
    let mut tables = Vec::new();
    let bound = 3f64.sqrt();
    for (k, &vi) in f.vessels.iter().enumerate() {
        let l = net.vessels[vi].length_m;
        // An even node count puts a node at the artery's midpoint, where the nominal mean
        // profile has a knot (see `nominal_mean_profile`).
        let n = ((l / f.table_spacing_m).ceil() as usize)
            .max(1)
            .next_multiple_of(2);
        let x_m: Vec<f64> = (0..=n).map(|j| l * j as f64 / n as f64).collect();
        let ss: Vec<f64> = x_m.iter().map(|x| f.starts_m[k] + x).collect();
        let mus: Vec<f64> = ss.iter().map(|&s| f.mu(s)).collect();
        let sig: Vec<f64> = ss.iter().map(|&s| f.sigma(s)).collect();
        let scaled: Vec<Vec<f64>> = (0..modes)
            .map(|i| {
                ss.iter()
                    .map(|&s| lambdas[i] * f.kl.eigenfunction(i, s))
                    .collect()
            })
            .collect();
        if f.applied {
            for j in 0..ss.len() {
                let amp: f64 = (0..modes).map(|i| scaled[i][j].abs()).sum::<f64>();
                let low = mus[j] - bound * sig[j] * amp;
                if !(low > 0.0) {
                    let q = f.quantity;
                    return Err(v.invalid("field.sigma_start_percent", num(p0), format!("a sigma profile that keeps {q} > 0 for every xi in [-sqrt 3, sqrt 3]^{modes}: at s = {:.3} m (artery {}) {q} can reach {:.3} {}", ss[j], f.arteries[k], low, q.unit(), q = q.name())));
                }
            }
        }
        tables.push(FieldTable {
            vessel: vi,
            x_m,
            mu: mus,
            sigma: sig,
            scaled_modes: scaled,
        });
    }
    Ok(tables)
}

/// The `mean = "nominal"` profile of the c0 field: continuous and piecewise linear along the
/// path, with knots at the artery ends and midpoints, such that its average over every artery
/// equals that artery's nominal c0 — the field at xi = 0 reproduces the nominal network.
///
/// ```text
/// at a junction between arteries k and k+1:   a = (c0_k + c0_{k+1}) / 2   (path ends: c0 itself)
/// at the midpoint of artery k (ends a_k, b_k): m_k = 2 c0_k - (a_k + b_k) / 2
/// ```
///
/// The mean of the two linear halves is `(a + 2 m + b) / 4 = c0_k`.
fn nominal_mean_profile(starts: &[f64], lengths: &[f64], c0: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let n = c0.len();
    let knot = |k: usize| -> f64 {
        match k {
            0 => c0[0],
            k if k == n => c0[n - 1],
            k => 0.5 * (c0[k - 1] + c0[k]),
        }
    };
    let mut xs = Vec::with_capacity(2 * n + 1);
    let mut cs = Vec::with_capacity(2 * n + 1);
    for k in 0..n {
        let (a, b) = (knot(k), knot(k + 1));
        xs.push(starts[k]);
        cs.push(a);
        xs.push(starts[k] + 0.5 * lengths[k]);
        cs.push(2.0 * c0[k] - 0.5 * (a + b));
    }
    xs.push(starts[n - 1] + lengths[n - 1]);
    cs.push(knot(n));
    (xs, cs)
}
