//! # pulsescope
//!
//! Uncertainty quantification of pulse-wave propagation in the human arterial tree, after
//! Brault, Dumas & Lucor, "Uncertainty quantification of inflow boundary condition and proximal
//! arterial stiffness coupled effect on pulse wave propagation in a vascular network",
//! Int. J. Numer. Meth. Biomed. Engng (2017), doi:10.1002/cnm.2859.
//!
//! - [`solver`]: a 1D discontinuous-Galerkin solver of the area-velocity equations in a network
//!   of elastic tubes, with junctions, windkessel (RCR, four-element), resistance and
//!   reflection outlets and a parametric cardiac inflow.
//! - [`analysis`]: wave separation and the per-artery quantities PP, AD, RM, AF.
//! - [`uq`]: Gauss-Patterson Smolyak grids, Legendre polynomial chaos, Sobol' indices,
//!   Karhunen-Loève random fields.
//!
//! Units are SI everywhere inside (m, s, Pa, m^3/s, kg/m^3); presets and reports convert at
//! the edges (ml/s, mmHg, cm).
//!
//! # Code map
//!
//! ```text
//! main.rs            parse arguments, hand over to cli (or tui::launch); nothing else
//! cli/               headless commands, one file each (run, study, report, scan, slurm, design/
//!                    analyze, report, predict, figures, tui = argument conversion only);
//!                    output.rs: tables, truncation, durations; progress.rs: the progress bar
//! figures/           the paper's figures from a study store (plotters, SVG/PNG): paths, sobol,
//!                    conditional, groups, network (the schematic of preset::layout), style
//! tui/               the workbench: launch (its own Options), engine (effects), adapter (study
//!                    events -> messages, the surrogate fitted once per level), app (state +
//!                    update; views: path, network; scan_mode), ui + widgets (drawing), theme,
//!                    frame_log (PULSESCOPE_FRAME_LOG)
//! study/             case/ (case presets, KL field), sample (grid point -> scenario -> record),
//!                    interpolant (Smolyak weights for warm-start predictions), scan
//!                    (deterministic sweeps), runner (rayon pool, levels, warm-start
//!                    donors), adaptive_run (a `grid.rule = "adaptive"` study, generation by
//!                    generation), shard, event, id, record, stats, convergence (hold-out errors, level
//!                    changes, verdicts), surrogate (the last complete level's
//!                    chaos at given inputs), store/ (the only module that knows the study
//!                    directory's files: open, read + check, write + lock, manifest, follow),
//!                    invocation (a `pulsescope study` command line), slurm
//! solver/            tube_law, dg + operators + mesh, riemann, junction, boundary, outlet (the
//!                    outlet models and their 0D states), init, stepper (schedule + flat plans /
//!                    history / scratch), simulate (pure: no I/O)
//! uq/                quadrature, sparse_grid, legendre, pce, sobol, holdout, kl, distribution
//! analysis/          Qoi, wave_separation, per-artery quantities
//! paper/             the paper's pre-registered findings scored on study stores: data (what the
//!                    scorer reads), load (stores -> data), scope (recorded reads), one file per
//!                    section of findings, convergence, markdown (docs/paper_comparison.md), notes
//! preset/            TOML presets: raw serde types, validation, topology, outlets, built-ins,
//!                    layout (the network schematic, presets/network55-layout.toml)
//! network, inflow    the model types; numeric: Legendre + Gauss-Legendre for solver and uq;
//!                    text: the one text helper both front ends share
//! ```
//!
//! The arrows point one way (measured with `grep crate::` per module):
//!
//! ```text
//! cli -> tui (launch only), figures, paper -> study -> preset, analysis, uq, validation -> solver
//!     -> inflow -> network;   solver, uq -> numeric;   units everywhere
//! ```
//!
//! The workbench never imports the CLI; nothing below `study` imports ratatui, crossterm or a
//! file path of the store.
#![forbid(unsafe_code)]
#![deny(clippy::unwrap_used)]
// `!(x > 0.0)` is used on purpose: unlike `x <= 0.0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Numerical kernels index several arrays with one loop counter; iterator chains over four
// zipped slices read worse than the formula they implement.
#![allow(clippy::needless_range_loop)]

pub mod analysis;
pub mod cli;
pub mod figures;
pub mod inflow;
pub mod network;
pub mod numeric;
pub mod paper;
pub mod preset;
pub mod solver;
pub mod study;
pub mod text;
pub mod tui;
pub mod units;
pub mod uq;
pub mod validation;
