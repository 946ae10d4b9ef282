//! The result of one simulation, as `run` returns it and the plots and the analysis read it.

use sphwave::tank::TankDesign;

/// The result of one simulation.
pub struct SimOutput {
    /// Particles (all kinds).
    pub particles: usize,
    /// Fluid particles.
    pub fluid: usize,
    /// Steps.
    pub steps: u64,
    /// Wall time in the solver (s).
    pub wall_s: f64,
    /// Particle-steps per second.
    pub pss: f64,
    /// Particle-pair interactions computed (over every rank of a split run).
    pub pair_interactions: u64,
    /// Sample times (s).
    pub times: Vec<f64>,
    /// Column labels.
    pub labels: Vec<String>,
    /// Columns.
    pub columns: Vec<Vec<f64>>,
    /// Tank data (none for a dam break).
    pub tank: Option<TankDesign>,
    /// Failure message, if the run stopped early.
    pub failure: Option<String>,
    /// After a failure: the snapshot of the last state that passed the checks (the last gauge
    /// sample), its time (s) and file.
    pub last_good: Option<(f64, String)>,
    /// Stopped by Ctrl-C or SIGTERM at this time (s), a checkpoint written.
    pub interrupted: Option<f64>,
    /// Active absorption at the end: the paddle's correction displacement (m), the steps at
    /// which its gauge found no surface, and its gain (1/s).
    pub awas: Option<(f64, u64, f64)>,
    /// The solver's kernel, viscosity, density diffusion and integrator, by their library
    /// names (`DynSolver::physics`).
    pub physics: [&'static str; 4],
}
