//! One regular-wave run of a tank: every gauge recorded while the solver runs, then the
//! harmonic report over the last periods (the pipeline that the tests, the examples and the
//! command share).

use super::analysis::{HarmonicReport, regular_report};
use super::scene::TankScene;
use crate::error::SimulationError;
use crate::integrator::Integrator;
use crate::kernel::Kernel;
use crate::physics::{DensityDiffusion, Viscosity};
use crate::probe::GaugeRecorder;
use crate::real::Real;
use crate::solver::Solver;

/// The records and the report of [`TankScene::run_regular`].
pub struct RegularRun<T: Real, const D: usize> {
    /// One surface-elevation column per gauge of the scene, labelled `eta_x{x:.3}` (x in m),
    /// from t = 0 at the recorder's interval.
    pub recorder: GaugeRecorder<T, D>,
    /// Per gauge: first- and second-harmonic height and phase against the design wave over
    /// the analysed periods ([`regular_report`]).
    pub report: Vec<HarmonicReport>,
}

impl<T: Real, const D: usize> TankScene<T, D> {
    /// Runs `solver` (built from this scene) from its current time to `periods` design
    /// periods, records every gauge `samples_per_period` times a period, and reports the last
    /// `analysed` periods against the design wave (first harmonic, phase error, second
    /// harmonic against Stokes-2: [`regular_report`]).
    ///
    /// # Errors
    /// [`SimulationError`] from the run (a blow-up, a step below the minimum), or a
    /// configuration error naming `samples_per_period` (finite and > 0) or the analysis window.
    ///
    /// ```
    /// use sphwave::integrator::Symplectic;
    /// use sphwave::kernel::WendlandC2;
    /// use sphwave::physics::{Artificial, Fourtakas};
    /// use sphwave::solver::Solver;
    /// use sphwave::tank::{Absorber, WaveTank};
    /// // A coarse, short tank (a few hundred particles) for one period, the shortest window.
    /// let tank = WaveTank::<2>::regular(0.04, 0.8).unwrap().depth(0.3).unwrap().dp(0.05).unwrap();
    /// let tank = tank.absorber(Absorber::Wall { end: 1.0 }).unwrap().gauges(&[0.5]).unwrap();
    /// let mut scene = tank.build::<f64>().unwrap();
    /// let mut s: Solver<2, WendlandC2, Artificial, Symplectic, Fourtakas> =
    ///     scene.solver_builder().unwrap().build().unwrap();
    /// let run = scene.run_regular(&mut s, 1.0, 1.0, 40.0).unwrap();
    /// assert_eq!(run.report.len(), 1);
    /// assert_eq!(run.recorder.labels()[0], format!("eta_x{:.3}", scene.gauge_x[0]));
    /// ```
    pub fn run_regular<K, V, I, F>(
        &self,
        solver: &mut Solver<D, K, V, I, F, T>,
        periods: f64,
        analysed: f64,
        samples_per_period: f64,
    ) -> Result<RegularRun<T, D>, SimulationError>
    where
        K: Kernel,
        V: Viscosity,
        I: Integrator,
        F: DensityDiffusion,
    {
        crate::error::require_positive("samples_per_period", samples_per_period)?;
        let period = self.wave.period();
        let mut recorder = GaugeRecorder::<T, D>::new(period / samples_per_period, self.depth)?;
        for (x, g) in self.gauge_x.iter().zip(&self.gauges) {
            recorder.add_surface(format!("eta_x{x:.3}"), g.clone());
        }
        solver.run_until(periods * period, recorder.interval(), |s| {
            recorder.sample(s)
        })?;
        let cols: Vec<&[f64]> = (0..self.gauges.len())
            .map(|i| recorder.column(i).unwrap_or(&[]))
            .collect();
        let report = regular_report(
            &self.wave,
            self.height,
            self.paddle.x_target(),
            &self.gauge_x,
            &cols,
            recorder.interval(),
            0.0,
            analysed,
        )?;
        Ok(RegularRun { recorder, report })
    }
}
