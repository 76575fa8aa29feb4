//! The discretisation of K networks of the same shape side by side (a batch,
//! `solver::batch`): one [`Discretization`] whose vessels, elements, junctions and outlets
//! are those of copy 0, then those of copy 1, and so on, each copy with its own walls, outlet
//! parameters and root (its own inflow). The stepper and the blocked operator see one network
//! of K disconnected trees: the elements of all copies that share an order and a local time
//! step land in the same blocks, so one pass of the operator serves K samples.
//!
//! State layout: copy `c`'s state is `y[c n .. (c + 1) n]` with `n` the state length of one
//! copy, in that copy's own order (its elements' coefficients, then its outlets' 0D states),
//! so a copy's state is read and written as one slice.

use super::dg::Discretization;
use super::error::SolverError;

impl Discretization {
    /// The discretisation of the copies `parts` side by side (see the module docs). Every part
    /// must have the shape of the first: the same vessels, elements, orders, quadrature,
    /// junctions, outlets and state length, and the same blood (density, friction); the walls,
    /// outlet parameters and element lengths may differ. Errors name the first part that
    /// differs and how.
    pub(super) fn union(parts: &[&Discretization]) -> Result<Discretization, SolverError> {
        let Some(&first) = parts.first() else {
            return Err(SolverError::Setup("a batch needs at least one run".into()));
        };
        for (k, d) in parts.iter().enumerate().skip(1) {
            if let Some(why) = first.shape_difference(d) {
                return Err(SolverError::Setup(format!(
                    "batch member {k} cannot share a run with member 0: {why}"
                )));
            }
        }
        let mut u = first.clone();
        let (n_el, ns, nv) = (first.n_el, first.n_state, first.n_vessels());
        let (nq, n_laws, n_out) = (
            first.q_off[n_el],
            first.junction_off[first.junctions.len()],
            first.outlets.len(),
        );
        // Sentinels are pushed at the end.
        u.el_off.truncate(n_el);
        u.q_off.truncate(n_el);
        for (c, d) in parts.iter().enumerate().skip(1) {
            let (be, bs, bv) = (c * n_el, c * ns, c * nv);
            u.nm_v.extend_from_slice(&d.nm_v);
            u.nq_v.extend_from_slice(&d.nq_v);
            u.op_v.extend_from_slice(&d.op_v);
            u.el_off.extend(d.el_off[..n_el].iter().map(|o| o + bs));
            u.q_off.extend(d.q_off[..n_el].iter().map(|o| o + c * nq));
            u.h.extend_from_slice(&d.h);
            u.x_left.extend_from_slice(&d.x_left);
            u.vessel_of.extend(d.vessel_of.iter().map(|v| v + bv));
            u.p0_q.extend_from_slice(&d.p0_q);
            u.bp_q.extend_from_slice(&d.bp_q);
            u.inv_h.extend_from_slice(&d.inv_h);
            u.wall_l.extend_from_slice(&d.wall_l);
            u.wall_r.extend_from_slice(&d.wall_r);
            u.first_el.extend(d.first_el.iter().map(|e| e + be));
            u.n_el_v.extend_from_slice(&d.n_el_v);
            u.vessel_ids.extend_from_slice(&d.vessel_ids);
            u.vessel_names.extend_from_slice(&d.vessel_names);
            u.roots.push(d.root + bv);
            for spec in &d.junctions {
                let mut spec = spec.clone();
                for end in &mut spec.ends {
                    end.vessel += bv;
                    end.element += be;
                }
                u.junctions.push(spec);
            }
            u.junction_laws.extend_from_slice(&d.junction_laws);
            let laws = &d.junction_off[1..];
            u.junction_off.extend(laws.iter().map(|o| o + c * n_laws));
            for o in &d.outlets {
                let mut o = o.clone();
                o.vessel += bv;
                o.element += be;
                o.states = o.states.start + bs..o.states.end + bs;
                u.outlets.push(o);
            }
            u.outlet_of
                .extend(d.outlet_of.iter().map(|k| k.map(|k| k + c * n_out)));
            u.outlet_copy.extend(std::iter::repeat_n(c, n_out));
        }
        let k = parts.len();
        u.el_off.push(k * ns);
        u.q_off.push(k * nq);
        u.n_el = k * n_el;
        u.n_state = k * ns;
        Ok(u)
    }

    /// How `d` differs in shape from `self` (see [`Discretization::union`]), if it does.
    fn shape_difference(&self, d: &Discretization) -> Option<String> {
        let counts = |x: &Discretization| {
            (
                x.n_el,
                x.n_state,
                x.n_vessels(),
                x.junctions.len(),
                x.outlets.len(),
            )
        };
        if counts(self) != counts(d) {
            let (a, b) = (counts(self), counts(d));
            return Some(format!(
                "(elements, unknowns, vessels, junctions, outlets) {b:?} instead of {a:?}"
            ));
        }
        if self.nm_v != d.nm_v || self.nq_v != d.nq_v || self.op_v != d.op_v {
            return Some("the vessels' orders or quadrature differ".into());
        }
        if self.n_el_v != d.n_el_v || self.el_off != d.el_off || self.root != d.root {
            return Some("the vessels' element counts or the root differ".into());
        }
        let states = |x: &Discretization| -> Vec<_> {
            x.outlets
                .iter()
                .map(|o| (o.vessel, o.element, o.states.clone()))
                .collect()
        };
        if states(self) != states(d) {
            return Some("the outlets or their 0D states differ".into());
        }
        let ends = |x: &Discretization| -> Vec<(usize, usize)> {
            x.junctions
                .iter()
                .flat_map(|j| j.ends.iter().map(|e| (e.vessel, e.element)))
                .collect()
        };
        if ends(self) != ends(d) || self.junction_off != d.junction_off {
            return Some("the junctions differ".into());
        }
        if self.inv_rho.to_bits() != d.inv_rho.to_bits()
            || self.friction.to_bits() != d.friction.to_bits()
        {
            return Some(format!(
                "the blood differs (density {} vs {} kg/m^3, friction {} vs {})",
                1.0 / d.inv_rho,
                1.0 / self.inv_rho,
                d.friction,
                self.friction
            ));
        }
        None
    }
}
