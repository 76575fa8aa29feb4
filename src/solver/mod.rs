//! The deterministic 1D blood-flow solver (SPEC §1).
//!
//! Pure: a run is a function of its inputs (network, inflow, configuration); no files, no
//! globals, no printing, so many runs can share one process and a rayon pool.

use serde::{Deserialize, Serialize};

/// How the network is initialised.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum InitialState {
    /// Windkessel-informed start (Brault et al., eq. A_init): every vessel at the pressure
    /// `p_w = R_T * mean(Q_inlet) + p_v`, at rest.
    #[default]
    Windkessel,
    /// Like `Windkessel`, but at the pressure the whole network's two-element windkessel
    /// (R_T, total compliance C_T) has at the start of its periodic cycle (end-diastole)
    /// instead of the cycle mean: the start is then also right about the slow R_T C_T mode.
    Diastolic,
    /// `A = A0`, `u = 0` everywhere (and windkessel capacitors at their venous pressure).
    Plain,
}

/// One end of a vessel: where it starts (x = 0, the reference coordinate xi = -1 of its first
/// element) or where it ends (x = L, xi = +1 of its last element).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Start,
    End,
}

impl Side {
    /// The orientation `s` of the end in the junction and lifting formulas: +1 where the vessel
    /// ends (its forward invariant `W1 = u + 4c` arrives), -1 where it starts (`W2 = u - 4c`).
    #[inline]
    pub fn sign(self) -> f64 {
        match self {
            Side::Start => -1.0,
            Side::End => 1.0,
        }
    }

    /// The reference coordinate of the end on its element: -1 (start) or +1 (end).
    #[inline]
    pub fn xi(self) -> f64 {
        self.sign()
    }
}

/// A point at which waveforms are recorded: vessel index and position as a fraction of its
/// length (0 = inlet, 0.5 = midpoint, 1 = outlet).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Probe {
    pub vessel: usize,
    pub fraction: f64,
}

/// Numerical settings of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SolverConfig {
    /// Polynomial order p of the Legendre modal basis (default 3).
    pub order: usize,
    /// Target resolution in elements per metre (default 13; at least one element per vessel).
    pub elements_per_m: f64,
    /// Gauss-Legendre points per element; `None` = the 3/2 over-integration rule,
    /// `ceil(3 (p + 1) / 2)`.
    pub quadrature_points: Option<usize>,
    /// Order reduction for vessels shorter than one target element (`1/elements_per_m`):
    /// such a vessel gets the lowest order `p_v = ceil(p h / h_target)` whose resolution `h/p_v`
    /// is still at least the target mesh's `h_target/p`. The 1-cm segments of the 55-artery
    /// network then run at p = 1, which lifts the CFL limit of the whole network; set false
    /// for the same order everywhere.
    #[serde(default = "default_true")]
    pub adapt_order: bool,
    /// Courant number relative to the DG stability limit of the integrator.
    pub cfl: f64,
    pub init: InitialState,
    /// Local time stepping: vessels step with strides up to `2^lts_levels` times the
    /// smallest step (0 = one global step). See [`stepper`].
    #[serde(default = "default_lts_levels")]
    pub lts_levels: usize,
    /// Remove the slow whole-network R_T C_T mode after each cycle (see [`simulate`]); on by
    /// default.
    #[serde(default = "default_true")]
    pub accelerate: bool,
    /// Periodic-state tolerance: the largest cycle-to-cycle change of pressure at any monitored
    /// point, relative to that point's pulse pressure.
    pub periodic_tolerance: f64,
    /// Lets a warm-started run stop after its first cycle when its end state repeats its start
    /// state within the tolerance ([`periodic`]); on by default (issue 22: 1.55 cycles a run
    /// instead of 2.28 at proximal-distal level 5, every mean within 1e-4, std within 6.1e-4
    /// relative and Sobol' index within 1.3e-3 of the cycle-to-cycle test alone). The preset
    /// and case key `[solver] first_cycle_test = false` keeps the cycle-to-cycle test alone.
    /// A cold run (`pulsescope run`) is not affected. Not serialised: a store's records of
    /// either setting agree within the periodic tolerance, as those of `study --batch` do.
    #[serde(skip, default = "default_true")]
    pub first_cycle_test: bool,
    /// Cycle cap.
    pub max_cycles: usize,
    /// Samples per cycle of the recorded last-cycle waveforms.
    pub samples_per_cycle: usize,
    /// Extra probes (every vessel's midpoint is always recorded).
    pub probes: Vec<Probe>,
}

fn default_true() -> bool {
    true
}

fn default_lts_levels() -> usize {
    3
}

impl Default for SolverConfig {
    fn default() -> Self {
        SolverConfig {
            order: 3,
            elements_per_m: 13.0,
            quadrature_points: None,
            adapt_order: true,
            cfl: 0.9,
            init: InitialState::Windkessel,
            lts_levels: 3,
            accelerate: true,
            periodic_tolerance: 1e-3,
            first_cycle_test: true,
            max_cycles: 30,
            samples_per_cycle: 100,
            probes: Vec::new(),
        }
    }
}

pub mod batch;
mod block;
pub mod boundary;
mod coupling;
pub mod dg;
pub mod error;
pub mod init;
pub mod junction;
mod lanes;
mod mesh;
mod operators;
mod outlet;
pub mod periodic;
pub mod riemann;
pub mod simulate;
pub mod stepper;
pub mod tube_law;
mod union;

pub use batch::{simulate_batch, BatchRun};
pub use block::BlockedRhs;
pub use error::SolverError;
pub use init::PeriodicState;
pub use simulate::{simulate, simulate_from, Simulation, Waveform};
