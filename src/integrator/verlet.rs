//! Verlet scheme in the DualSPHysics form (`JSphCpu.cpp`, `ComputeVerlet`; Dominguez et al.
//! 2022), after Verlet (1967).

use super::{
    Evaluation, Integrator, IntegratorState, StateArray, StateArrayMut, StepView, Stepper,
    add_compensated, remainders,
};
use crate::dim::Vector;
use crate::error::ConfigError;
use crate::error::SimulationError;
use crate::particles::{ParticleKind, Particles};
use crate::real::Real;
use rayon::prelude::*;

/// `v^(n+1) = v^(n-1) + 2 dt (a + g)`, `r^(n+1) = r^n + dt v^n + dt^2/2 (a + g)`,
/// `rho^(n+1) = rho^(n-1) + 2 dt Drho`; every `euler_every`-th step (40 in DualSPHysics) the
/// leapfrog is decoupled by an Euler step `v^(n+1) = v^n + dt (a + g)`,
/// `rho^(n+1) = rho^n + dt Drho`. Boundary densities are clamped to `rho >= rho0`. One
/// interaction per step. In `f32` ([`Real::COMPENSATED`]) each fluid position carries its
/// rounding remainder ([`add_compensated`]; the densities, whose leapfrog takes its base from
/// the step before, do not).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Verlet {
    euler_every: u32,
    count: u32,
}

impl Verlet {
    /// An Euler step every `euler_every` steps (at least 1).
    pub fn new(euler_every: u32) -> Result<Self, ConfigError> {
        if euler_every == 0 {
            return Err(ConfigError::out_of_range("verlet.euler_every", 0.0, ">= 1"));
        }
        Ok(Self {
            euler_every,
            count: 0,
        })
    }
}

/// What [`Verlet`] carries to the next step: `v^(n-1)` and `rho^(n-1)` of every particle.
#[derive(Debug, Clone)]
pub struct VerletState<T: Real, const D: usize> {
    /// Velocities of the previous step (m/s).
    pub vel: Vec<Vector<T, D>>,
    /// Densities of the previous step (kg/m^3).
    pub rho: Vec<T>,
    /// The rounding remainders of the positions (m) where the scalar carries them
    /// ([`Real::COMPENSATED`], see [`add_compensated`]); empty otherwise.
    pub err: Vec<Vector<T, D>>,
}

impl<T: Real, const D: usize> Default for VerletState<T, D> {
    fn default() -> Self {
        Self {
            vel: Vec::new(),
            rho: Vec::new(),
            err: Vec::new(),
        }
    }
}

impl<T: Real, const D: usize> IntegratorState<T, D> for VerletState<T, D> {
    fn init(&mut self, p: &Particles<T, D>) {
        self.vel.clone_from(&p.vel);
        self.rho.clone_from(&p.rho);
        self.err.clear();
        if T::COMPENSATED {
            self.err.resize(p.len(), Vector::zeros());
        }
    }
    fn arrays(&self, f: &mut dyn FnMut(StateArray<'_, T, D>)) {
        f(StateArray::Vectors(&self.vel));
        f(StateArray::Scalars(&self.rho));
        if T::COMPENSATED {
            f(StateArray::Vectors(&self.err));
        }
    }
    fn arrays_mut(&mut self, f: &mut dyn FnMut(StateArrayMut<'_, T, D>)) {
        f(StateArrayMut::Vectors(&mut self.vel));
        f(StateArrayMut::Scalars(&mut self.rho));
        if T::COMPENSATED {
            f(StateArrayMut::Vectors(&mut self.err));
        }
    }
}

impl Default for Verlet {
    /// Euler step every 40 steps, as DualSPHysics.
    fn default() -> Self {
        Self {
            euler_every: 40,
            count: 0,
        }
    }
}

impl Integrator for Verlet {
    const NAME: &'static str = "Verlet";
    type State<T: Real, const D: usize> = VerletState<T, D>;

    fn advance<T: Real, const D: usize, S: Stepper<T, D, State = VerletState<T, D>>>(
        &mut self,
        s: &mut S,
        t_limit: f64,
    ) -> Result<f64, SimulationError> {
        s.compute_rates(Evaluation::StepStart)?;
        let dt = s.time_step(t_limit);
        let t0 = s.time();
        // The first step has no v^(n-1): it is an Euler step, as is every euler_every-th.
        let euler = self.count.is_multiple_of(self.euler_every);
        self.count = self.count.wrapping_add(1);
        let tdt = T::lit(dt);
        let (lead, half_sq) = if euler {
            (tdt, T::lit(0.5 * dt * dt))
        } else {
            (T::lit(2.0 * dt), T::lit(0.5 * dt * dt))
        };
        step_all(s.view(), euler, tdt, lead, half_sq);
        s.move_boundaries(t0 + dt);
        Ok(dt)
    }

    /// The step counter that places the Euler steps.
    fn state(&self) -> u64 {
        u64::from(self.count)
    }

    fn set_state(&mut self, state: u64) {
        if let Ok(c) = u32::try_from(state) {
            self.count = c;
        }
    }
}

/// The update of every particle (a function of the scalar and dimension only, so it is
/// compiled once for them, not once per solver type): an Euler step from `v^n` when `euler`,
/// else the leapfrog from `v^(n-1)`; `lead` is the rates' step (`dt` or `2 dt`), `half_sq`
/// `dt^2 / 2`.
fn step_all<T: Real, const D: usize>(
    v: StepView<'_, T, D, VerletState<T, D>>,
    euler: bool,
    tdt: T,
    lead: T,
    half_sq: T,
) {
    let (g, rho0) = (v.gravity, v.rho0);
    v.pos
        .par_iter_mut()
        .zip(v.vel.par_iter_mut())
        .zip(v.rho.par_iter_mut())
        .zip(v.state.vel.par_iter_mut())
        .zip(v.state.rho.par_iter_mut())
        .zip(v.kind.par_iter())
        .zip(v.acc.par_iter().zip(v.drho.par_iter()))
        .zip(remainders::<T, _>(&mut v.state.err, v.kind.len()))
        .for_each(|(((((((x, u), r), um1), rm1), k), (a, dr)), e)| {
            let (ubase, rbase) = if euler { (*u, *r) } else { (*um1, *rm1) };
            *um1 = *u;
            *rm1 = *r;
            match k {
                ParticleKind::Fluid => {
                    let ag = a + g;
                    let d = *u * tdt + ag * half_sq;
                    match e {
                        Some(e) => {
                            let base = *x;
                            add_compensated(x, e, &base, &d);
                        }
                        None => *x += d,
                    }
                    *u = ubase + ag * lead;
                    *r = rbase + *dr * lead;
                }
                ParticleKind::FixedBoundary | ParticleKind::MovingBoundary => {
                    *r = (rbase + *dr * lead).max(rho0);
                }
            }
        });
}
