//! The fluid's energy and its rates of change split by the term of the equations that causes
//! them: where a wave's energy goes.
//!
//! The energy of a weakly-compressible SPH fluid (Antuono et al. 2015, "Energy balance in the
//! delta-SPH scheme", Comput. Methods Appl. Mech. Engrg. 289) is the mechanical energy
//! `E_M = sum_a m_a (|v_a|^2 / 2 - g . x_a)` plus the elastic energy
//! `E_C = sum_a m_a e(rho_a)` ([`crate::physics::Tait::elastic_energy`], `de/drho = P/rho^2`),
//! over the fluid particles. With the momentum and continuity equations of the pair loop
//! (`solver/interaction.rs`), gravity cancelling between the kinetic and the potential part,
//!
//! `d(E_M + E_C)/dt = sum_a m_a [v_a . dv_a/dt|pairs + (P_a / rho_a^2) drho_a/dt]`,
//!
//! which [`EnergyRates`] splits per term and per neighbour kind: the pressure term with the
//! continuity term it pairs with (zero for an exactly energy-conserving pair discretisation,
//! so what is left is the scheme's own exchange), the viscous term, the density diffusion, and
//! each of these from fluid and from boundary neighbours (the walls' work: a moving paddle's
//! input). What the step does outside the pair loop (the integrator's time discretisation, a
//! damping or relaxation zone, shifting) is not in the rates: it is the difference between
//! the measured change of [`Energy::total`] and the integrated rates.
//!
//! The rates are a replay, pair by pair in scalar code, of the terms the fused loop sums
//! (the same records, neighbours and `physics` functions); [`EnergyRates::pressure_form`]
//! compares the replay's accelerations with the loop's.

use super::Solver;
use super::interaction::{pair_of, record_len, separation};
use crate::error::SimulationError;
use crate::integrator::Integrator;
use crate::kernel::Kernel;
use crate::physics::{DensityDiffusion, Viscosity, continuity, symmetric_pressure};
use crate::real::Real;
use rayon::prelude::*;

/// The fluid's energy at one state (J in 3D, J per metre of span in 2D).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Energy {
    /// `sum m |v|^2 / 2` over the fluid particles.
    pub kinetic: f64,
    /// `-sum m g . x` over the fluid particles (zero at the origin).
    pub potential: f64,
    /// `sum m e(rho)` over the fluid particles (zero at the reference density).
    pub elastic: f64,
}

impl Energy {
    /// Kinetic plus potential plus elastic.
    pub fn total(&self) -> f64 {
        self.kinetic + self.potential + self.elastic
    }
}

/// Rates of change of the fluid's energy (W, or W/m in 2D) at one state, per term of the pair
/// loop; their sum is `d(E_M + E_C)/dt` as the pair loop gives it (see the module
/// documentation).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EnergyRates {
    /// Fluid neighbours' pressure term, `sum m_a v_a . a_p`, plus the continuity term's
    /// elastic rate `sum m_a (P_a/rho_a^2) drho_a/dt|cont`: the pressure-compression exchange
    /// between fluid particles, zero where it conserves energy exactly.
    pub pressure_fluid: f64,
    /// The same from boundary neighbours: the work of the walls' pressure on the fluid.
    pub pressure_boundary: f64,
    /// Fluid neighbours' viscous term `sum m_a v_a . a_visc`.
    pub viscous_fluid: f64,
    /// Boundary neighbours' viscous term: wall friction (and a moving wall's drag).
    pub viscous_boundary: f64,
    /// The density diffusion's elastic rate `sum m_a (P_a/rho_a^2) D_a`.
    pub diffusion: f64,
    /// `sum m_a v_a . (a_loop - a_replay)`: the pair loop's acceleration less the replayed
    /// terms; round-off under the conservative pressure gradient, the corrected form's change
    /// of the pressure work under [`crate::solver::PressureGradient::Corrected`].
    pub pressure_form: f64,
}

impl EnergyRates {
    /// The sum of every term.
    pub fn total(&self) -> f64 {
        self.pressure_fluid
            + self.pressure_boundary
            + self.viscous_fluid
            + self.viscous_boundary
            + self.diffusion
            + self.pressure_form
    }
}

/// Term by term: the rates of two parts of the fluid, or the trapezoid rule's sum of two
/// samples.
impl std::ops::Add for EnergyRates {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self {
            pressure_fluid: self.pressure_fluid + o.pressure_fluid,
            pressure_boundary: self.pressure_boundary + o.pressure_boundary,
            viscous_fluid: self.viscous_fluid + o.viscous_fluid,
            viscous_boundary: self.viscous_boundary + o.viscous_boundary,
            diffusion: self.diffusion + o.diffusion,
            pressure_form: self.pressure_form + o.pressure_form,
        }
    }
}

/// Every term times `w`: a rate times a time step is the energy of each term over the step.
impl std::ops::Mul<f64> for EnergyRates {
    type Output = Self;
    fn mul(self, w: f64) -> Self {
        Self {
            pressure_fluid: self.pressure_fluid * w,
            pressure_boundary: self.pressure_boundary * w,
            viscous_fluid: self.viscous_fluid * w,
            viscous_boundary: self.viscous_boundary * w,
            diffusion: self.diffusion * w,
            pressure_form: self.pressure_form * w,
        }
    }
}

impl<const D: usize, K: Kernel, V: Viscosity, I: Integrator, F: DensityDiffusion, T: Real>
    Solver<D, K, V, I, F, T>
{
    /// The fluid's kinetic, potential and elastic energy now.
    pub fn energy(&self) -> Energy {
        let p = &self.c.particles;
        let g: [f64; D] = std::array::from_fn(|k| self.c.gravity[k].to_f64_lossless());
        let mut e = Energy::default();
        for i in (0..p.len()).filter(|&i| p.kind[i].is_fluid()) {
            let m = p.mass[i].to_f64_lossless();
            let mut v2 = 0.0;
            let mut gx = 0.0;
            for (k, gk) in g.iter().enumerate() {
                let v = p.vel[i][k].to_f64_lossless();
                v2 += v * v;
                gx += gk * p.pos[i][k].to_f64_lossless();
            }
            e.kinetic += 0.5 * m * v2;
            e.potential -= m * gx;
            e.elastic += m * self.c.eos.elastic_energy(p.rho[i].to_f64_lossless());
        }
        e
    }

    /// The rates of change of [`Solver::energy`]'s total per term at the current state
    /// ([`EnergyRates`]); evaluates the rates first ([`Solver::evaluate_rates`]), which leaves
    /// the run's results unchanged (the next step evaluates the same state the same way; under
    /// mDBC the boundary particles' densities then hold the extrapolation of this state).
    ///
    /// # Errors
    /// As [`Solver::evaluate_rates`].
    pub fn energy_rates(&mut self) -> Result<EnergyRates, SimulationError> {
        self.evaluate_rates()?;
        let s = record_len(D);
        let p = &self.c.particles;
        let (rec, list, kernel, env) = (&self.c.rec, &self.c.list, &self.kernel, &self.c.env);
        let (visc, diff, acc) = (&self.visc, &self.diff, &self.c.acc);
        let visc_vel = self
            .c
            .boundary
            .extrapolates_velocity()
            .then_some(&self.c.vel_int);
        let support2 = kernel.support_radius_sq();
        let per_particle: Vec<EnergyRates> = (0..p.len())
            .into_par_iter()
            .with_min_len(256)
            .map(|a| {
                let mut out = EnergyRates::default();
                if !p.kind[a].is_fluid() {
                    return out;
                }
                let own = &rec[a * s..(a + 1) * s];
                let (rho_a, pa, m_a) = (own[2 * D], own[2 * D + 1], own[2 * D + 2]);
                let inv_rho_a = T::one() / rho_a;
                let q = pa * inv_rho_a * inv_rho_a;
                let mut replay = [T::zero(); D];
                for b in list.neighbours(a) {
                    let rb = &rec[b * s..(b + 1) * s];
                    let (r, r2) = separation(list.period(), own, rb);
                    if r2 >= support2 {
                        continue;
                    }
                    let mut vr = T::zero();
                    let mut vr_visc = T::zero();
                    let mut v_visc = [T::zero(); D];
                    for k in 0..D {
                        vr += (own[D + k] - rb[D + k]) * r[k];
                        v_visc[k] = own[D + k] - visc_vel.map_or(rb[D + k], |vt| vt[b][k]);
                        vr_visc += v_visc[k] * r[k];
                    }
                    let fac = kernel.grad_factor(r2.sqrt());
                    let pair = pair_of::<T, D>(own, rb, r2, vr_visc, fac, env.eta2);
                    let (pb, mask) = (rb[2 * D + 1], pair.fluid_b);
                    let mfb = pair.m_b * fac * pair.inv_rho_b;
                    let (x, y) = visc.coefficients(&pair, env);
                    let c_p = -symmetric_pressure(mfb, pa, pb, inv_rho_a);
                    let (mut w_p, mut w_v) = (T::zero(), T::zero());
                    for k in 0..D {
                        let a_p = c_p * r[k];
                        let a_v = x * r[k] + y * v_visc[k];
                        replay[k] += a_p + a_v;
                        w_p += own[D + k] * a_p;
                        w_v += own[D + k] * a_v;
                    }
                    let w_p = (m_a * (w_p + q * continuity(mfb, vr, rho_a))).to_f64_lossless();
                    let w_v = (m_a * w_v).to_f64_lossless();
                    if mask > T::zero() {
                        out.pressure_fluid += w_p;
                        out.viscous_fluid += w_v;
                        let dd = if diff.paired() {
                            diff.drho::<T, true>(&pair, r[D - 1], env)
                        } else {
                            diff.drho::<T, false>(&pair, r[D - 1], env)
                        };
                        out.diffusion += (m_a * q * dd).to_f64_lossless();
                    } else {
                        out.pressure_boundary += w_p;
                        out.viscous_boundary += w_v;
                    }
                }
                let mut form = T::zero();
                for k in 0..D {
                    form += own[D + k] * (acc[a][k] - replay[k]);
                }
                out.pressure_form = (m_a * form).to_f64_lossless();
                out
            })
            .collect();
        // Summed in particle order: the same for any number of threads.
        Ok(per_particle
            .into_iter()
            .fold(EnergyRates::default(), |a, b| a + b))
    }
}
