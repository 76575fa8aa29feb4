//! # pulsescope
//!
//! Uncertainty quantification of pulse-wave propagation in the human arterial tree, after
//! Brault, Dumas & Lucor, "Uncertainty quantification of inflow boundary condition and proximal
//! arterial stiffness coupled effect on pulse wave propagation in a vascular network",
//! Int. J. Numer. Meth. Biomed. Engng (2017), doi:10.1002/cnm.2859.
//!
//! - [`solver`]: a 1D discontinuous-Galerkin solver of the area-velocity equations in a network
//!   of elastic tubes, with junctions, RCR outlets and a parametric cardiac inflow.
//! - [`analysis`]: wave separation and the per-artery quantities PP, AD, RM, AF.
//! - [`uq`]: Gauss-Patterson Smolyak grids, Legendre polynomial chaos, Sobol' indices,
//!   Karhunen-Loève random fields.
//!
//! Units are SI everywhere inside (m, s, Pa, m^3/s, kg/m^3); presets and reports convert at
//! the edges (ml/s, mmHg, cm).
#![forbid(unsafe_code)]
#![deny(clippy::unwrap_used)]
// `!(x > 0.0)` is used on purpose: unlike `x <= 0.0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Numerical kernels index several arrays with one loop counter; iterator chains over four
// zipped slices read worse than the formula they implement.
#![allow(clippy::needless_range_loop)]

pub mod analysis;
pub mod cli;
pub mod inflow;
pub mod network;
pub mod numeric;
pub mod preset;
pub mod solver;
pub mod study;
pub mod tui;
pub mod units;
pub mod uq;
pub mod validation;
