//! Symplectic position-Verlet scheme in the DualSPHysics form (`JSphCpuSingle.cpp`,
//! `ComputeSymplecticPre/Corr`; Nunziata 2025, eqs. 2.20-2.23; Leimkuhler & Reich 2004).

use super::{Evaluation, Integrator, Stepper};
use crate::error::SimulationError;
use crate::particles::ParticleKind;
use crate::real::Real;
use rayon::prelude::*;

/// Predictor: `rho = rho^n + dt/2 Drho`, `v = v^n + dt/2 (a + g)`, `r = r^n + dt/2 v^n`;
/// corrector with the rates at the half step: `v^(n+1) = v^n + dt (a + g)`,
/// `r^(n+1) = r^n + dt/2 (v^n + v^(n+1))`, `rho^(n+1) = rho^n (2 - eps)/(2 + eps)` with
/// `eps = -(Drho / rho^(n+1/2)) dt`. Fixed boundary particles take the same density update,
/// clamped to `rho >= rho0`; moving ones follow their motion. The time step is chosen from the
/// rates at the start of the step. Two interactions per step.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Symplectic;

impl Integrator for Symplectic {
    const NAME: &'static str = "Symplectic";

    fn advance<T: Real, const D: usize, S: Stepper<T, D>>(
        &mut self,
        s: &mut S,
        t_limit: f64,
    ) -> Result<f64, SimulationError> {
        s.compute_rates(Evaluation::StepStart)?;
        let dt = s.time_step(t_limit);
        let t0 = s.time();
        let half = T::lit(0.5 * dt);
        {
            let v = s.view();
            let (g, rho0) = (v.gravity, v.rho0);
            v.pos
                .par_iter_mut()
                .zip(v.vel.par_iter_mut())
                .zip(v.rho.par_iter_mut())
                .zip(v.pos_saved.par_iter_mut())
                .zip(v.vel_saved.par_iter_mut())
                .zip(v.rho_saved.par_iter_mut())
                .zip(v.kind.par_iter())
                .zip(v.acc.par_iter().zip(v.drho.par_iter()))
                .for_each(|(((((((x, u), r), x0), u0), r0), k), (a, dr))| {
                    *x0 = *x;
                    *u0 = *u;
                    *r0 = *r;
                    match k {
                        ParticleKind::Fluid => {
                            *r += half * *dr;
                            *u += (a + g) * half;
                            *x += *u0 * half;
                        }
                        ParticleKind::FixedBoundary => {
                            *r = (*r + half * *dr).max(rho0);
                        }
                        ParticleKind::MovingBoundary => {
                            *r = (*r + half * *dr).max(rho0);
                        }
                    }
                });
        }
        s.move_boundaries(t0 + 0.5 * dt);
        s.compute_rates(Evaluation::WithinStep)?;
        let tdt = T::lit(dt);
        {
            let v = s.view();
            let (g, rho0) = (v.gravity, v.rho0);
            v.pos
                .par_iter_mut()
                .zip(v.vel.par_iter_mut())
                .zip(v.rho.par_iter_mut())
                .zip(v.pos_saved.par_iter())
                .zip(v.vel_saved.par_iter())
                .zip(v.rho_saved.par_iter())
                .zip(v.kind.par_iter())
                .zip(v.acc.par_iter().zip(v.drho.par_iter()))
                .for_each(|(((((((x, u), r), x0), u0), r0), k), (a, dr))| {
                    let eps = -(*dr / *r) * tdt;
                    let two = T::lit(2.0);
                    let rho_new = *r0 * (two - eps) / (two + eps);
                    match k {
                        ParticleKind::Fluid => {
                            *u = u0 + (a + g) * tdt;
                            *x = x0 + (u0 + *u) * half;
                            *r = rho_new;
                        }
                        ParticleKind::FixedBoundary | ParticleKind::MovingBoundary => {
                            *r = rho_new.max(rho0);
                        }
                    }
                });
        }
        s.move_boundaries(t0 + dt);
        Ok(dt)
    }
}
