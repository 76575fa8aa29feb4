//! Why a run failed, with where and when.

/// A diverging or impossible run. Every variant says where (vessel id and name, position) and
/// when (simulated time), so a failed sample in a study can be reported precisely.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolverError {
    #[error(
        "non-physical state in vessel {vessel} ({name}) at x = {x_m:.4} m, t = {t_s:.5} s: {what}"
    )]
    NonPhysical {
        vessel: u32,
        name: String,
        x_m: f64,
        t_s: f64,
        what: String,
    },
    #[error(
        "supercritical flow in vessel {vessel} ({name}) at x = {x_m:.4} m, t = {t_s:.5} s: |u| = {u:.3} m/s >= c = {c:.3} m/s"
    )]
    Supercritical {
        vessel: u32,
        name: String,
        x_m: f64,
        t_s: f64,
        u: f64,
        c: f64,
    },
    #[error("Newton did not converge at the {place} at t = {t_s:.5} s (residual {residual:.3e})")]
    Newton {
        place: String,
        t_s: f64,
        residual: f64,
    },
    #[error("invalid set-up: {0}")]
    Setup(String),
    /// The state a warm start was given does not fit this run (another mesh, wrong length,
    /// non-finite values or a non-positive area): the caller may start cold instead.
    #[error("the warm-start state does not fit this run: {0}")]
    StartState(String),
    #[error("cancelled")]
    Cancelled,
}
