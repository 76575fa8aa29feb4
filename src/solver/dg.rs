//! The DG space discretisation of the whole network: mesh, reference-element operators and
//! the right-hand side `dU/dt = L(U, t)`.
//!
//! Per vessel, with `U = (A, u)`, flux `F = (A u, u^2/2 + p(A, x)/rho)` and source
//! `S = (0, -K_r u / (rho A))`, `K_r = 2 (zeta + 2) pi mu`:
//!
//! ```text
//! U_t + F(U, x)_x = S
//! ```
//! The pressure in F is evaluated with the *local* beta(x) and A0(x) at every quadrature point,
//! so `F_x` is the total derivative of the pressure along the vessel. This conservative form is
//! the same equation as the paper's non-conservative one, whose source carries
//! `-4 (sqrt(A/A0) - 1) c0 c0_x` for a varying stiffness: for smooth beta(x) the two are
//! identical. A fluid at rest at uniform pressure is an exact steady state of the continuous
//! equations (`u^2/2 + p/rho` is then constant); discretely it is kept to the accuracy of the
//! L2 projection of the rest area A(x), which converges like h^(p+1) (exactly when beta and A0
//! are uniform; see `tests/solver_physics.rs`).
//!
//! Galerkin on each element `[x_e, x_e + h]`, `x = x_e + (1 + xi) h/2`, modal Legendre basis
//! `P_0..P_p`, mass matrix `(h/2) 2/(2i+1) delta_ij`:
//!
//! ```text
//! da_i/dt = (2i+1)/h [ int F P_i' dxi - F*_R + (-1)^i F*_L + (h/2) int S P_i dxi ]
//! ```
//! with Gauss-Legendre quadrature (3/2 over-integration by default) and upwind interface fluxes
//! `F* = F(U*)` (see [`super::riemann`], [`super::junction`], [`super::boundary`]).
//! Reference: Sherwin, Franke, Peiró & Parker, J. Eng. Math. 47:217 (2003), §3;
//! Karniadakis & Sherwin (2005).

use super::error::SolverError;
use super::junction::{self, EndLaw};
use super::mesh::{self, JunctionSpec, OutletSpec};
use super::operators::{self, RefOp};
use super::tube_law::Wall;
use super::{Side, SolverConfig};

use crate::network::Network;
use crate::numeric::{gauss_legendre, legendre_all};

/// Mesh, operators and boundary data of one network. Immutable during a run.
#[derive(Clone, Debug)]
pub struct Discretization {
    /// The configured polynomial order p (the highest order of any vessel).
    pub order: usize,
    pub n_el: usize,
    /// Length of the state vector: `2 (p_v + 1)` coefficients per element, then the 0D states
    /// of every outlet ([`Discretization::outlet_states`]).
    pub n_state: usize,
    pub(super) inv_rho: f64,
    pub(super) friction: f64,
    /// Reference-element operators, one per order in use.
    pub(crate) ops: Vec<RefOp>,
    // Per vessel: number of modes, quadrature points, operator index.
    pub(crate) nm_v: Vec<usize>,
    pub(crate) nq_v: Vec<usize>,
    pub(crate) op_v: Vec<usize>,
    /// Offset of each element's coefficients in the state (n_el + 1 entries).
    pub(crate) el_off: Vec<usize>,
    /// Offset of each element's quadrature walls in `wall_q` (n_el + 1 entries).
    pub(crate) q_off: Vec<usize>,
    // Per element.
    pub(crate) h: Vec<f64>,
    pub(crate) x_left: Vec<f64>,
    pub(crate) vessel_of: Vec<usize>,
    /// The tube law at quadrature point [q_off[el] + k] as `p/rho = p0_q + bp_q sqrt(A)`:
    /// `p0_q = (p_ext - beta sqrt(A0)) / rho`, `bp_q = beta / rho`.
    pub(crate) p0_q: Vec<f64>,
    pub(crate) bp_q: Vec<f64>,
    /// 1 / h per element.
    pub(crate) inv_h: Vec<f64>,
    /// Walls at the element ends.
    pub(crate) wall_l: Vec<Wall>,
    pub(crate) wall_r: Vec<Wall>,
    // Per vessel.
    pub(crate) first_el: Vec<usize>,
    pub(crate) n_el_v: Vec<usize>,
    pub(crate) vessel_ids: Vec<u32>,
    pub(crate) vessel_names: Vec<String>,
    pub(crate) root: usize,
    /// The root vessel of every network in the discretisation (one, but a batch of K
    /// copies, `solver::batch`, has K): the inflow of copy `c` enters at `roots[c]`.
    pub(crate) roots: Vec<usize>,
    pub(crate) junctions: Vec<JunctionSpec>,
    /// The tube law of every junction end, junction by junction (those of junction `j` at
    /// `junction_off[j]..junction_off[j + 1]`), in the order of [`JunctionSpec::ends`].
    pub(super) junction_laws: Vec<EndLaw>,
    pub(super) junction_off: Vec<usize>,
    pub(crate) outlets: Vec<OutletSpec>,
    /// Outlet index of each vessel that ends at one.
    pub(crate) outlet_of: Vec<Option<usize>>,
    /// The copy (index into `roots`) each outlet belongs to.
    pub(crate) outlet_copy: Vec<usize>,
}

/// The traces of one element: (A, u, c) at xi = -1 (`l`) and xi = +1 (`r`).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Trace {
    pub al: f64,
    pub ul: f64,
    pub cl: f64,
    pub ar: f64,
    pub ur: f64,
    pub cr: f64,
}

/// Scratch space of the right-hand side, owned by the caller so the step loop never allocates.
#[derive(Clone, Debug)]
pub struct Workspace {
    /// Traces at the element ends.
    pub(super) tr: Vec<Trace>,
    /// Upwind fluxes at the element ends.
    pub(super) fl: Vec<(f64, f64)>,
    pub(super) fr: Vec<(f64, f64)>,
    /// Largest |u| + c at each element's ends (for the time step).
    pub(crate) lambda: Vec<f64>,
    /// Upwind boundary flows at the outlets, Q* [m^3/s].
    pub(crate) outlet_q: Vec<f64>,
    /// Upwind inlet flow of each root ([`Discretization::roots`]) [m^3/s].
    pub(crate) inlet_q: Vec<f64>,
}

impl Workspace {
    /// The trace `(A, u)` of element `el` at xi = -1 (`Side::Start`) or +1 (`Side::End`), as
    /// the last [`Discretization::vessel_rhs`] of its vessel computed it.
    #[inline]
    pub fn trace(&self, el: usize, side: Side) -> (f64, f64) {
        let tr = &self.tr[el];
        match side {
            Side::End => (tr.ar, tr.ur),
            Side::Start => (tr.al, tr.ul),
        }
    }
}

impl Discretization {
    /// Meshes the network: `max(1, round(L * elements_per_m))` equal elements per vessel
    /// (the steps are in the private module `solver::mesh`).
    pub fn new(net: &Network, cfg: &SolverConfig) -> Result<Self, SolverError> {
        let (nm, nq) = mesh::check_settings(cfg)?;
        let m = mesh::Mesh::new(net, cfg, nm, nq);
        let n_el = m.h.len();
        let junctions = mesh::junction_specs(net, &m.first_el, &m.n_el_v)?;
        let (outlets, n_state) = mesh::outlet_specs(net, &m.first_el, &m.n_el_v, m.el_off[n_el]);
        mesh::check_topology(net)?;
        let rho = net.blood.rho;
        let inv_h = m.h.iter().map(|h| 1.0 / h).collect();
        let (junction_laws, junction_off) = junction_laws(&junctions, &m.wall_l, &m.wall_r, rho);
        Ok(Discretization {
            order: cfg.order,
            n_el,
            n_state,
            inv_rho: 1.0 / rho,
            friction: net.blood.friction_coefficient(),
            ops: m.ops,
            nm_v: m.nm_v,
            nq_v: m.nq_v,
            op_v: m.op_v,
            el_off: m.el_off,
            q_off: m.q_off,
            h: m.h,
            x_left: m.x_left,
            vessel_of: m.vessel_of,
            p0_q: m
                .wall_q
                .iter()
                .map(|w| (w.p_ext - w.beta * w.sqrt_a0) / rho)
                .collect(),
            bp_q: m.wall_q.iter().map(|w| w.beta / rho).collect(),
            inv_h,
            wall_l: m.wall_l,
            wall_r: m.wall_r,
            first_el: m.first_el,
            n_el_v: m.n_el_v,
            vessel_ids: net.vessels.iter().map(|v| v.id).collect(),
            vessel_names: net.vessels.iter().map(|v| v.name.clone()).collect(),
            root: net.root,
            roots: vec![net.root],
            junctions,
            junction_laws,
            junction_off,
            outlet_of: (0..net.vessels.len())
                .map(|v| outlets.iter().position(|o| o.vessel == v))
                .collect(),
            outlet_copy: vec![0; outlets.len()],
            outlets,
        })
    }

    /// A fresh workspace of the right size.
    pub fn workspace(&self) -> Workspace {
        let n = self.n_el;
        Workspace {
            tr: vec![Trace::default(); n],
            fl: vec![(0.0, 0.0); n],
            fr: vec![(0.0, 0.0); n],
            lambda: vec![0.0; n],
            outlet_q: vec![0.0; self.outlets.len()],
            inlet_q: vec![0.0; self.roots.len()],
        }
    }

    /// The range of the outlets' 0D states in the state vector: after the last element's DG
    /// coefficients, outlet after outlet (each outlet's own range is `outlets[k].states`).
    pub fn outlet_states(&self) -> std::ops::Range<usize> {
        self.el_off[self.n_el]..self.n_state
    }

    /// Characteristic impedance at rest `Z0 = rho c0 / A0` [Pa s/m^3] at the end of outlet
    /// `k`'s vessel.
    pub(crate) fn outlet_impedance(&self, k: usize) -> f64 {
        let wall = &self.wall_r[self.outlets[k].element];
        wall.c0() / (self.inv_rho * wall.sqrt_a0 * wall.sqrt_a0)
    }

    /// Offset of element `el`'s area coefficients; the velocity ones follow at `+ nm`.
    #[inline]
    pub fn offset(&self, el: usize) -> usize {
        self.el_off[el]
    }

    /// Number of modes of element `el`.
    #[inline]
    pub fn nm_of(&self, el: usize) -> usize {
        self.nm_v[self.vessel_of[el]]
    }

    #[cold]
    fn non_physical(&self, el: usize, xi: f64, t: f64, what: String) -> SolverError {
        let v = self.vessel_of[el];
        SolverError::NonPhysical {
            vessel: self.vessel_ids[v],
            name: self.vessel_names[v].clone(),
            x_m: self.x_left[el] + 0.5 * (1.0 + xi) * self.h[el],
            t_s: t,
            what,
        }
    }

    pub(super) fn newton_failure(&self, place: String, t: f64, residual: f64) -> SolverError {
        SolverError::Newton {
            place,
            t_s: t,
            residual,
        }
    }

    /// The number of vessels.
    pub fn n_vessels(&self) -> usize {
        self.nm_v.len()
    }

    /// Whether the operator is compiled for `order` with `nq` quadrature points (the table
    /// `operators::SUPPORTED`).
    pub fn supported(order: usize, nq: usize) -> bool {
        operators::supported(order, nq)
    }

    /// The polynomial orders the operator is compiled for.
    pub fn supported_orders() -> std::ops::RangeInclusive<usize> {
        operators::supported_orders()
    }

    /// The quadrature point counts compiled for `order`, as text ("4, 6 or 8").
    pub fn supported_points(order: usize) -> String {
        operators::supported_points(order)
    }

    /// The error of a failed trace check (`solver::block`), in the order: the trace at
    /// xi = -1, the trace at xi = +1 (positive finite area, finite velocity), then
    /// supercritical flow at either end.
    #[cold]
    #[inline(never)]
    pub(super) fn trace_failure(
        &self,
        el: usize,
        t: f64,
        (al, ul, cl): (f64, f64, f64),
        (ar, ur, cr): (f64, f64, f64),
    ) -> SolverError {
        if let Err(e) = self.check_trace(el, -1.0, al, ul, t) {
            return e;
        }
        if let Err(e) = self.check_trace(el, 1.0, ar, ur, t) {
            return e;
        }
        let (xi, u, c) = if ul.abs() >= cl {
            (-1.0, ul, cl)
        } else {
            (1.0, ur, cr)
        };
        self.supercritical(el, xi, t, u, c)
    }

    #[inline]
    fn check_trace(&self, el: usize, xi: f64, a: f64, u: f64, t: f64) -> Result<(), SolverError> {
        // One comparison chain; NaN fails every comparison.
        if a > 0.0 && a < f64::INFINITY && u.abs() < f64::INFINITY {
            Ok(())
        } else {
            Err(self.trace_error(el, xi, a, u, t))
        }
    }

    #[cold]
    #[inline(never)]
    fn trace_error(&self, el: usize, xi: f64, a: f64, u: f64, t: f64) -> SolverError {
        self.non_physical(el, xi, t, format!("area {a:.4e} m^2, velocity {u:.4e} m/s"))
    }

    #[cold]
    #[inline(never)]
    fn supercritical(&self, el: usize, xi: f64, t: f64, u: f64, c: f64) -> SolverError {
        let v = self.vessel_of[el];
        SolverError::Supercritical {
            vessel: self.vessel_ids[v],
            name: self.vessel_names[v].clone(),
            x_m: self.x_left[el] + 0.5 * (1.0 + xi) * self.h[el],
            t_s: t,
            u,
            c,
        }
    }

    /// Solves junction `j` for the end states given in `states` (one per junction end, in
    /// the order of the junction's ends) and writes the upwind fluxes into `fluxes`.
    /// `guess` holds the initial areas for Newton and receives the solution.
    pub fn junction_fluxes(
        &self,
        j: usize,
        states: &[(f64, f64)],
        guess: &mut [f64],
        fluxes: &mut [(f64, f64)],
        t: f64,
    ) -> Result<(), SolverError> {
        let laws = &self.junction_laws[self.junction_off[j]..self.junction_off[j + 1]];
        junction::fluxes(laws, states, guess, fluxes).map_err(|f| match f {
            junction::Failure::Trace => self.junction_trace_error(j, states, t),
            junction::Failure::Newton => self.junction_newton_error(j, t),
        })
    }

    /// The tube laws of junction `j`'s ends, in the order of its ends.
    pub(super) fn junction_laws_of(&self, j: usize) -> &[EndLaw] {
        &self.junction_laws[self.junction_off[j]..self.junction_off[j + 1]]
    }

    /// The error for the first junction end (in order) whose trace is not physical or not
    /// subcritical: the same checks and messages as the traces inside a vessel.
    #[cold]
    #[inline(never)]
    fn junction_trace_error(&self, j: usize, states: &[(f64, f64)], t: f64) -> SolverError {
        for (i, end) in self.junctions[j].ends.iter().enumerate() {
            let (a, u) = states[i];
            let (el, xi) = (end.element, end.side.xi());
            if let Err(e) = self.check_trace(el, xi, a, u, t) {
                return e;
            }
            let c = self.end_wall(el, end.side).wave_speed(a);
            if u.abs() >= c {
                return self.supercritical(el, xi, t, u, c);
            }
        }
        SolverError::Setup(format!("junction {j}: no bad trace found"))
    }

    #[cold]
    #[inline(never)]
    fn junction_newton_error(&self, j: usize, t: f64) -> SolverError {
        let ids: Vec<String> = self.junctions[j]
            .ends
            .iter()
            .map(|end| self.vessel_ids[end.vessel].to_string())
            .collect();
        self.newton_failure(
            format!("junction of vessels {}", ids.join(", ")),
            t,
            f64::NAN,
        )
    }

    /// The error for a non-positive area at some quadrature point of element `el`, whose
    /// coefficients are at offset `o` of `y`.
    #[cold]
    #[inline(never)]
    pub(super) fn volume_error(&self, el: usize, o: usize, t: f64, y: &[f64]) -> SolverError {
        let op = &self.ops[self.op_v[self.vessel_of[el]]];
        let nm = op.nm;
        for k in 0..op.nq {
            let aq: f64 = (0..nm).map(|i| y[o + i] * op.bq[k * nm + i]).sum();
            if !(aq > 0.0) {
                return self.non_physical(el, op.xi[k], t, format!("area {aq:.4e} m^2"));
            }
        }
        self.non_physical(el, 0.0, t, "area is not a number".into())
    }

    /// L2 projection of `f(x) -> (A, u)` onto the modes of every element of vessel `v`
    /// (`x` is the axial coordinate in the vessel).
    pub fn project(&self, v: usize, y: &mut [f64], f: impl Fn(f64) -> (f64, f64)) {
        let nm = self.nm_v[v];
        let (xi, wq) = gauss_legendre(self.nq_v[v].max(nm + 2));
        let mut vals = vec![0.0; nm];
        let mut ders = vec![0.0; nm];
        let e0 = self.first_el[v];
        for el in e0..e0 + self.n_el_v[v] {
            let o = self.offset(el);
            y[o..o + 2 * nm].iter_mut().for_each(|c| *c = 0.0);
            for (k, &x) in xi.iter().enumerate() {
                let (a, u) = f(self.x_left[el] + 0.5 * (1.0 + x) * self.h[el]);
                legendre_all(x, &mut vals, &mut ders);
                for i in 0..nm {
                    let c = (2.0 * i as f64 + 1.0) / 2.0 * wq[k] * vals[i];
                    y[o + i] += c * a;
                    y[o + nm + i] += c * u;
                }
            }
        }
    }

    /// Area and velocity of element `el` at the reference coordinate `xi`.
    pub fn eval(&self, y: &[f64], el: usize, basis: &[f64]) -> (f64, f64) {
        let o = self.offset(el);
        let nm = self.nm_of(el);
        let (mut a, mut u) = (0.0, 0.0);
        for i in 0..nm {
            a += y[o + i] * basis[i];
            u += y[o + nm + i] * basis[i];
        }
        (a, u)
    }

    /// Element containing `x` in vessel `v`, and the reference coordinate there.
    pub fn locate(&self, v: usize, x: f64) -> (usize, f64) {
        let e0 = self.first_el[v];
        let ne = self.n_el_v[v];
        let he = self.h[e0];
        let e = ((x / he).floor().max(0.0) as usize).min(ne - 1);
        let el = e0 + e;
        let xi = 2.0 * (x - self.x_left[el]) / he - 1.0;
        (el, xi.clamp(-1.0, 1.0))
    }

    /// The wall of element `el` at its `side` end.
    fn end_wall(&self, el: usize, side: Side) -> &Wall {
        match side {
            Side::Start => &self.wall_l[el],
            Side::End => &self.wall_r[el],
        }
    }

    /// Elements per vessel and time-step data for reports.
    pub fn elements_of(&self, v: usize) -> usize {
        self.n_el_v[v]
    }

    /// Element length h of element `el`.
    pub fn element_length(&self, el: usize) -> f64 {
        self.h[el]
    }
}

/// The tube law of every junction end, flat, and each junction's offset into it.
fn junction_laws(
    junctions: &[JunctionSpec],
    wall_l: &[Wall],
    wall_r: &[Wall],
    rho: f64,
) -> (Vec<EndLaw>, Vec<usize>) {
    let mut laws = Vec::new();
    let mut off = vec![0];
    for spec in junctions {
        for end in &spec.ends {
            let wall = match end.side {
                Side::Start => &wall_l[end.element],
                Side::End => &wall_r[end.element],
            };
            laws.push(EndLaw::new(wall, end.side, rho));
        }
        off.push(laws.len());
    }
    (laws, off)
}
