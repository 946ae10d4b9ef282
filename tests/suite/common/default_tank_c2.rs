//! One simulation that three slow tests need, run once per test process and shared: the
//! default tank (`WaveTank::<2>::default_case()`: H 0.04 m, T 0.8 s, depth 0.3 m, dp 0.02 m,
//! coefh 1.3, coefsound 10, damping from 2 to 3 wavelengths with beta 10, mDBC with the wall
//! velocity, gauges at 0.5 / 1 / 1.25 / 1.5 / 1.75 wavelengths) with Wendland C2, artificial
//! viscosity alpha = 0.01 and Fourtakas delta = 0.1, Symplectic, f64, for 12 periods, its
//! gauges sampled 40 times a period and its particles kept at 8 periods.
//!
//! `tank_decay` fits the height loss over periods 6-12, `tank_shifting` takes it as the
//! unshifted run over periods 5-8, `tank_relaxation` as the damping zone's reflection over
//! periods 5-8. The state at 8 periods is that of a run stopped there: the run is continued
//! past it with [`Solver::continue_until`], whose steps are those of the uninterrupted run, and
//! the paddle signal of a longer case is the shorter case's up to its end (both are sampled
//! at the same times from the same formula).

use std::sync::OnceLock;

use sphwave::integrator::Symplectic;
use sphwave::kernel::WendlandC2;
use sphwave::particles::Particles;
use sphwave::physics::{Artificial, Fourtakas};
use sphwave::solver::Solver;
use sphwave::tank::{HarmonicReport, TankDesign, WaveTank};

/// The solver type of the shared run.
pub type DefaultC2 = Solver<2, WendlandC2, Artificial, Symplectic, Fourtakas>;

/// Gauge samples per design period.
const SAMPLES_PER_PERIOD: f64 = 40.0;
/// Periods at which the particles are kept, and periods run.
pub const KEPT_AT: f64 = 8.0;
/// Periods run.
pub const PERIODS: f64 = 12.0;

/// The shared run's records and the state kept at [`KEPT_AT`] periods.
pub struct SharedRun {
    /// The design wave and the gauges the records are analysed against.
    pub design: TankDesign,
    /// Smoothing length (m).
    pub h: f64,
    /// Particle spacing (m).
    pub dp: f64,
    /// Sampling interval of the records (s).
    pub dt: f64,
    /// One elevation record per gauge, from t = 0 to [`PERIODS`] periods.
    pub records: Vec<Vec<f64>>,
    /// The particles at [`KEPT_AT`] periods.
    pub particles_at_kept: Particles<f64, 2>,
    /// Steps to [`KEPT_AT`] periods and to [`PERIODS`] periods.
    pub steps: (u64, u64),
}

impl SharedRun {
    /// The report of the records up to `end` periods, over the last `analysed` periods: what a
    /// run of `end` periods reports (`TankScene::run_regular`).
    pub fn report(&self, end: f64, analysed: f64) -> Vec<HarmonicReport> {
        let n = (end * SAMPLES_PER_PERIOD).round() as usize + 1;
        let cols: Vec<&[f64]> = self.records.iter().map(|r| &r[..n]).collect();
        self.design.report(&cols, self.dt, analysed).unwrap()
    }
}

/// The shared run (run by the first test that asks; the others wait for it).
pub fn default_tank_c2() -> &'static SharedRun {
    static RUN: OnceLock<SharedRun> = OnceLock::new();
    RUN.get_or_init(run)
}

fn run() -> SharedRun {
    let tank = WaveTank::<2>::default_case();
    let period = tank.period();
    let mut scene = tank
        .duration(PERIODS * period + 1.0)
        .unwrap()
        .build::<f64>()
        .unwrap();
    let mut s: DefaultC2 = scene
        .solver_builder()
        .unwrap()
        .viscosity(Artificial::new(0.01, 1.0).unwrap())
        .diffusion(Fourtakas::new(0.1).unwrap())
        .build()
        .unwrap();
    let mut rec = scene.gauge_recorder(period / SAMPLES_PER_PERIOD).unwrap();
    let dt = rec.interval();
    s.run_until(KEPT_AT * period, dt, |s| rec.sample(s))
        .unwrap();
    let particles_at_kept = s.particles().clone();
    let kept_steps = s.stats().steps;
    s.continue_until(PERIODS * period, dt, 0.0, |s| rec.sample(s))
        .unwrap();
    let records = (0..scene.gauges.len())
        .map(|i| rec.column(i).unwrap().to_vec())
        .collect();
    println!(
        "shared default-tank run (C2, alpha 0.01): {} steps to {KEPT_AT} periods, {} to {PERIODS}, \
         {:.1} s",
        kept_steps,
        s.stats().steps,
        s.stats().wall_s
    );
    SharedRun {
        design: scene.design(),
        h: scene.h,
        dp: scene.dp,
        dt,
        records,
        particles_at_kept,
        steps: (kept_steps, s.stats().steps),
    }
}
