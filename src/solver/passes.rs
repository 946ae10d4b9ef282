//! The solver's per-particle passes that read neither the kernel nor the viscosity, the
//! density diffusion or the integrator: the post-step checks, the time step's maxima, the
//! boundary motions, the damping and relaxation zones and the mDBC boundary records. They are
//! functions of the scalar and the dimension only, so each is compiled once per `(T, D)`
//! rather than once per solver type (each parallel loop brings its own rayon jobs).

use super::{Awas, AwasState, BlowUpQuantity, DampingZone, Motion, RelaxationZone};
use crate::dim::Vector;
use crate::neighbours::Axis;
use crate::particles::{ParticleKind, Particles};
use crate::physics::Tait;
use crate::real::Real;
use rayon::prelude::*;

/// The first particle (lowest index) that fails the post-step checks: a position or a
/// velocity not finite, a density not finite or outside `band`, a fluid particle outside a
/// bounded axis of `dom`; with the quantity and its value.
pub(super) fn first_bad<T: Real, const D: usize>(
    p: &Particles<T, D>,
    (lo, hi): (T, T),
    dom: &[Axis<T>; D],
) -> Option<(usize, BlowUpQuantity, f64)> {
    (0..p.len()).into_par_iter().find_map_first(|i| {
        let x = &p.pos[i];
        if let Some(c) = x.iter().find(|c| !c.is_finite()) {
            return Some((i, BlowUpQuantity::Position, c.to_f64_lossless()));
        }
        if let Some(c) = p.vel[i].iter().find(|c| !c.is_finite()) {
            return Some((i, BlowUpQuantity::Velocity, c.to_f64_lossless()));
        }
        let r = p.rho[i];
        if !(r.is_finite() && r >= lo && r <= hi) {
            return Some((i, BlowUpQuantity::Density, r.to_f64_lossless()));
        }
        if p.kind[i].is_fluid() {
            for k in 0..D {
                if let Axis::Bounded { lo, hi } = dom[k]
                    && (x[k] < lo || x[k] > hi)
                {
                    return Some((i, BlowUpQuantity::OutsideDomain, x[k].to_f64_lossless()));
                }
            }
        }
        None
    })
}

/// The largest fluid acceleration `|a|`, speed `|v|` and viscous rate `visc_dt` (the inputs
/// of the time step). Maxima, so the result does not depend on the thread count.
pub(super) fn rate_maxima<T: Real, const D: usize>(
    p: &Particles<T, D>,
    acc: &[Vector<T, D>],
    visc_dt: &[T],
) -> (f64, f64, f64) {
    (0..p.len())
        .into_par_iter()
        .filter(|&i| p.kind[i].is_fluid())
        .map(|i| {
            (
                acc[i].norm().to_f64_lossless(),
                p.vel[i].norm().to_f64_lossless(),
                visc_dt[i].to_f64_lossless(),
            )
        })
        .reduce(
            || (0.0, 0.0, 0.0),
            |a, b| (a.0.max(b.0), a.1.max(b.1), a.2.max(b.2)),
        )
}

/// Moves every particle that follows one of `motions` to its place and velocity at time `t`
/// (s), the motion named by `awas` shifted by active absorption's offset and speed, and
/// carries the particles' ghost-node normals with the body.
pub(super) fn move_bodies<T: Real, const D: usize>(
    p: &mut Particles<T, D>,
    motions: &[Box<dyn Motion<D>>],
    awas: Option<&(Awas<D>, AwasState)>,
    t: f64,
) {
    // Active absorption: the corrected motion's extra displacement and velocity along x.
    let (awas_motion, awas_dx, awas_u) = match awas {
        Some((a, s)) => (a.motion(), s.offset_at(t), s.speed),
        None => (u32::MAX, 0.0, 0.0),
    };
    p.pos
        .par_iter_mut()
        .zip(p.vel.par_iter_mut())
        .zip(p.normal.par_iter_mut())
        .zip(p.pos_ref.par_iter().zip(p.normal_ref.par_iter()))
        .zip(p.motion.par_iter())
        .for_each(|((((x, v), n), (xr, nr)), &m)| {
            if let Some(mo) = motions.get(m as usize) {
                let r = xr.map(|c| c.to_f64_lossless());
                let mut xt = mo.position(&r, t);
                let mut vt = mo.velocity(&r, t);
                if m == awas_motion {
                    xt[0] += awas_dx;
                    vt[0] += awas_u;
                }
                *x = xt.map(T::lit);
                *v = vt.map(T::lit);
                // A rigid motion carries the ghost node with the body (the absorption's
                // translation moves both alike).
                if *nr != Vector::<T, D>::zeros() {
                    let g = r + nr.map(|c| c.to_f64_lossless());
                    let mut xg = mo.position(&g, t);
                    if m == awas_motion {
                        xg[0] += awas_dx;
                    }
                    *n = (xg - xt).map(T::lit);
                }
            }
        });
}

/// Relaxes fluid velocities inside the damping `zones` after a step of `dt` (s).
pub(super) fn damp<T: Real, const D: usize>(
    p: &mut Particles<T, D>,
    zones: &[DampingZone],
    dt: f64,
) {
    for_each_fluid_velocity(p, |v, x| {
        let x0 = x[0].to_f64_lossless();
        let f: f64 = zones.iter().map(|z| z.factor(x0, dt)).product();
        if f != 1.0 {
            *v *= T::lit(f);
        }
    });
}

/// Relaxes fluid velocities inside the relaxation `zones` after a step of `dt` (s) that ends
/// at `t` (s).
pub(super) fn relax<T: Real, const D: usize>(
    p: &mut Particles<T, D>,
    zones: &[RelaxationZone],
    t: f64,
    dt: f64,
) {
    for_each_fluid_velocity(p, |v, x| {
        let at = (x[0].to_f64_lossless(), x[D - 1].to_f64_lossless());
        let before = (v[0].to_f64_lossless(), v[D - 1].to_f64_lossless());
        let uw = zones.iter().fold(before, |uw, z| z.relax(at, uw, t, dt));
        if uw != before {
            v[0] = T::lit(uw.0);
            v[D - 1] = T::lit(uw.1);
        }
    });
}

/// Calls `f(velocity, position)` for every fluid particle, in parallel (each particle on its
/// own: the result does not depend on the thread count).
fn for_each_fluid_velocity<T: Real, const D: usize>(
    p: &mut Particles<T, D>,
    f: impl Fn(&mut Vector<T, D>, &Vector<T, D>) + Sync + Send,
) {
    p.vel
        .par_iter_mut()
        .zip(p.pos.par_iter())
        .zip(p.kind.par_iter())
        .for_each(|((v, x), k)| {
            if k.is_fluid() {
                f(v, x);
            }
        });
}

/// Under mDBC, redoes the boundary particles' pressures and packed records from their
/// extrapolated densities `rho`; a boundary particle switched off (`on[i]`
/// false) gets a zero volume in its record, so it takes no part in the fluid's sums.
pub(super) fn boundary_records<T: Real, const D: usize>(
    rec: &mut [T],
    press: &mut [T],
    (rho, kind): (&[T], &[ParticleKind]),
    eos: &Tait,
    on: &[bool],
) {
    let s = super::interaction::record_len(D);
    rec.par_chunks_mut(s)
        .zip(press.par_iter_mut())
        .with_max_len(super::busy_pool::piece_len(kind.len()))
        .enumerate()
        .for_each(|(i, (r, pr))| {
            if kind[i].is_fluid() {
                return;
            }
            let rho = rho[i];
            *pr = eos.pressure(rho);
            r[2 * D] = rho;
            r[2 * D + 1] = *pr;
            if !on[i] {
                r[2 * D + 2] = T::zero();
            }
        });
}
