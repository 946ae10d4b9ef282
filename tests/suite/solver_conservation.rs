//! Conservation, determinism and failure reporting of the WCSPH solver.
//!
//! Measured, against exact invariants:
//! - **linear momentum**: a fully periodic box of fluid (no walls, no gravity) with seeded random
//!   initial velocities. The pair forces are antisymmetric in exact arithmetic (and in floating
//!   point, pair by pair: `r_ab`, `v_ab` flip sign exactly and every other factor is
//!   symmetric), so `sum_a m_a v_a` may change only by the round-off of the per-particle sums
//!   and updates. Asserted: `max_t |P(t) - P(0)| / sum_a m_a |v_a(0)| < 1e-12` (f64) for every
//!   viscosity option (none, artificial, laminar) x every density-diffusion option (none,
//!   Molteni-Colagrossi, Fourtakas), with Symplectic and Verlet in 2D and Symplectic in 3D.
//! - **mass**: every particle keeps its mass bit for bit and the total (summed in id order) is
//!   `==` the initial one.
//! - **energy** (inviscid, no diffusion, Symplectic): `E = sum m |v|^2 / 2 + sum m e(rho)` with
//!   the internal energy per unit mass of the Tait fluid
//!   `e(rho) = int_rho0^rho p(s)/s^2 ds`, `p = B[(s/rho0)^g - 1]`:
//!   `int B s^(g-2)/rho0^g ds = B rho^(g-1)/((g-1) rho0^g)`, `int -B/s^2 ds = B/rho`, so
//!   `e(rho) = (B/rho0) [ ((rho/rho0)^(g-1) - 1)/(g-1) + rho0/rho - 1 ]` (zero at rho0).
//!   With the continuity form `drho_a/dt = sum_b m_b v_ab.grad W_ab rho_a/rho_b` and the
//!   momentum term `(P_a + P_b)/(rho_a rho_b)` the semi-discrete `dE/dt` is exactly zero
//!   (`m_a p_a/rho_a^2 drho_a/dt` summed and symmetrised cancels `m_a v_a . dv_a/dt`), so the
//!   drift measures the time integration. Asserted bound: `max_t |E(t) - E(0)| / E(0)` below
//!   the value stated at the assertion (measured value times a margin; printed).
//! - **threads**: a short dam break (DBC walls, gravity) and a short periodic-box run give
//!   bitwise identical positions, velocities and densities (sorted by id, `==` on the raw
//!   floats) with 1 and 2 rayon threads.
//! - **blow-up / configuration errors**: an out-of-band density and a NaN velocity stop the run
//!   with `SimulationError::BlowUp` naming step, time, particle and quantity; `cfl = 0`, no
//!   particles, a density band not around rho0 and an initial density outside the band give a
//!   `ConfigError` naming the field.

use crate::common::threads::with_threads;
use rand::{RngExt, SeedableRng};
use sphwave::dim::Vector;
use sphwave::error::ConfigError;
use sphwave::integrator::{Integrator, Symplectic, Verlet};
use sphwave::kernel::{SmoothingLength, WendlandC2};
use sphwave::neighbours::Axis;
use sphwave::particles::{ParticleKind, Particles};
use sphwave::physics::{
    Artificial, DensityDiffusion, Fourtakas, Laminar, MolteniColagrossi, NoDiffusion, NoViscosity,
    Tait, Viscosity,
};
use sphwave::scene::{Tank, add_block};
use sphwave::solver::presets::DualSphysics2d;
use sphwave::solver::{BlowUpQuantity, SimulationError, Solver, SolverBuilder};
use std::time::Instant;

const RHO0: f64 = 1000.0;
/// Speed of sound of the periodic box (m/s): ten times the largest initial speed, 0.1*sqrt(d).
const C0: f64 = 2.0;
const DP: f64 = 0.01;
/// Momentum tolerance, relative to `sum m |v|` (f64 round-off accumulated over the run).
const MOMENTUM_TOL: f64 = 1e-12;
/// Largest inviscid energy gain accepted over the 300-step runs of the option sweep at CFL 0.2
/// (measured in 2D: 1.1e-2 Symplectic, 2.2e-2 Verlet; 3D, 40 steps: 3.5e-4).
const ENERGY_DRIFT_300_STEPS: f64 = 4e-2;

/// A periodic box of `n^D` fluid particles at spacing `DP` with random velocities in
/// `[-0.1, 0.1]` per component (seeded), and its domain.
fn periodic_box<const D: usize>(n: usize, seed: u64) -> (Particles<f64, D>, [Axis<f64>; D]) {
    let l = n as f64 * DP;
    let mut p = Particles::<f64, D>::new();
    add_block(&mut p, ParticleKind::Fluid, [0.0; D], [l; D], DP, RHO0).unwrap();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    for v in p.vel.iter_mut() {
        *v = Vector::<f64, D>::from_fn(|_, _| rng.random_range(-0.1..0.1));
    }
    (p, [Axis::Periodic { lo: 0.0, hi: l }; D])
}

fn box_solver<const D: usize, V: Viscosity + Default, I: Integrator + Default, F>(
    n: usize,
    visc: V,
    diff: F,
    integ: I,
) -> Solver<D, WendlandC2, V, I, F, f64>
where
    F: DensityDiffusion + Default,
{
    let (p, dom) = periodic_box::<D>(n, 1);
    let h = SmoothingLength::CoefH(1.0).h(DP, D).unwrap();
    let eos = Tait::from_c0(C0, RHO0, 7.0).unwrap();
    SolverBuilder::new(p, h, eos, dom)
        .viscosity(visc)
        .diffusion(diff)
        .integrator(integ)
        .build()
        .unwrap()
}

/// Internal energy per unit mass of the Tait fluid relative to rho0 (J/kg), derived in the
/// header.
fn tait_internal_energy(eos: &Tait, rho: f64) -> f64 {
    let (r0, g, b) = (eos.rho0(), eos.gamma(), eos.b());
    let x = rho / r0;
    b / r0 * ((x.powf(g - 1.0) - 1.0) / (g - 1.0) + 1.0 / x - 1.0)
}

fn sorted_by_id<const D: usize>(p: &Particles<f64, D>) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..p.len()).collect();
    idx.sort_unstable_by_key(|&i| p.id[i]);
    idx
}

/// Sum of masses in id order, and the masses by id.
fn masses_by_id<const D: usize>(p: &Particles<f64, D>) -> (f64, Vec<f64>) {
    let m: Vec<f64> = sorted_by_id(p).iter().map(|&i| p.mass[i]).collect();
    (m.iter().sum(), m)
}

fn sum_m_abs_v<const D: usize>(p: &Particles<f64, D>) -> f64 {
    sorted_by_id(p)
        .iter()
        .map(|&i| p.mass[i] * p.vel[i].norm())
        .sum()
}

fn total_energy<const D: usize, V, I, F>(s: &Solver<D, WendlandC2, V, I, F, f64>) -> (f64, f64)
where
    V: Viscosity,
    I: Integrator,
    F: DensityDiffusion,
{
    let p = s.particles();
    let ke = p.fluid_kinetic_energy();
    let ie: f64 = sorted_by_id(p)
        .iter()
        .map(|&i| p.mass[i] * tait_internal_energy(s.eos(), p.rho[i]))
        .sum();
    (ke, ie)
}

struct BoxRun {
    momentum_rel: f64,
    energy_change_rel: f64,
    ke_change_rel: f64,
    steps: u64,
    t: f64,
}

/// Runs `steps` steps, checking momentum and mass after each; returns the largest momentum
/// error (relative to the initial `sum m|v|`) and the final energy change relative to E(0).
fn run_box<const D: usize, V, I, F>(
    mut s: Solver<D, WendlandC2, V, I, F, f64>,
    steps: usize,
) -> BoxRun
where
    V: Viscosity,
    I: Integrator,
    F: DensityDiffusion,
{
    let p0 = s.particles().fluid_momentum();
    let scale = sum_m_abs_v(s.particles());
    let (m0, masses0) = masses_by_id(s.particles());
    let (ke0, ie0) = total_energy(&s);
    let e0 = ke0 + ie0;
    let mut worst = 0.0f64;
    for _ in 0..steps {
        s.step().unwrap();
        let dp = (s.particles().fluid_momentum() - p0).norm() / scale;
        worst = worst.max(dp);
        let (m, masses) = masses_by_id(s.particles());
        assert!(m == m0 && masses == masses0, "mass changed: {m} vs {m0}");
    }
    let (ke, ie) = total_energy(&s);
    BoxRun {
        momentum_rel: worst,
        energy_change_rel: (ke + ie - e0) / e0,
        ke_change_rel: (ke - ke0) / ke0,
        steps: s.stats().steps,
        t: s.time(),
    }
}

fn report<V: Viscosity, F: DensityDiffusion, I: Integrator>(d: usize, r: &BoxRun) {
    println!(
        "{d}D visc={:<11} diff={:<19} integ={:<10} steps={} t={:.3}s max|dP|/sum m|v|={:.2e} \
         dE/E0={:+.2e} dKE/KE0={:+.2e}",
        V::NAME,
        F::NAME,
        I::NAME,
        r.steps,
        r.t,
        r.momentum_rel,
        r.energy_change_rel,
        r.ke_change_rel
    );
}

fn check_combo<const D: usize, V, I, F>(n: usize, steps: usize, visc: V, diff: F, integ: I)
where
    V: Viscosity + Default,
    I: Integrator + Default,
    F: DensityDiffusion + Default,
{
    let r = run_box::<D, V, I, F>(box_solver::<D, V, I, F>(n, visc, diff, integ), steps);
    report::<V, F, I>(D, &r);
    assert!(
        r.momentum_rel < MOMENTUM_TOL,
        "{D}D {} / {} / {}: momentum error {:e} >= {MOMENTUM_TOL:e}",
        V::NAME,
        F::NAME,
        I::NAME,
        r.momentum_rel
    );
    // Energy: without viscosity it may grow only by the time-integration drift of this run
    // length (see `ENERGY_DRIFT_300_STEPS` and the energy test); with viscosity it must fall.
    if V::NAME == "none" {
        assert!(
            r.energy_change_rel < ENERGY_DRIFT_300_STEPS,
            "{D}D {} / {}: energy grew by {:e}",
            V::NAME,
            F::NAME,
            r.energy_change_rel
        );
    } else {
        assert!(
            r.energy_change_rel < 0.0,
            "{D}D {} / {}: viscous run gained energy {:e}",
            V::NAME,
            F::NAME,
            r.energy_change_rel
        );
    }
}

fn all_combos<const D: usize, I: Integrator + Default + Copy>(n: usize, steps: usize, integ: I) {
    let art = Artificial::new(0.1, 1.0).unwrap();
    let lam = Laminar::new(1e-3).unwrap();
    let mc = MolteniColagrossi::new(0.1).unwrap();
    let fo = Fourtakas::new(0.1).unwrap();
    check_combo::<D, _, _, _>(n, steps, NoViscosity, NoDiffusion, integ);
    check_combo::<D, _, _, _>(n, steps, NoViscosity, mc, integ);
    check_combo::<D, _, _, _>(n, steps, NoViscosity, fo, integ);
    check_combo::<D, _, _, _>(n, steps, art, NoDiffusion, integ);
    check_combo::<D, _, _, _>(n, steps, art, mc, integ);
    check_combo::<D, _, _, _>(n, steps, art, fo, integ);
    check_combo::<D, _, _, _>(n, steps, lam, NoDiffusion, integ);
    check_combo::<D, _, _, _>(n, steps, lam, mc, integ);
    check_combo::<D, _, _, _>(n, steps, lam, fo, integ);
}

#[test]
fn momentum_and_mass_conserved_2d_every_option() {
    let t = Instant::now();
    // 24 x 24 particles, period 24 dp (>= 3 supports of 2.83 dp).
    all_combos::<2, _>(24, 300, Symplectic);
    all_combos::<2, _>(24, 300, Verlet::new(40).unwrap());
    println!("2D momentum/mass: {:.1} s", t.elapsed().as_secs_f64());
}

#[test]
fn momentum_and_mass_conserved_3d_every_option() {
    let t = Instant::now();
    // 12^3 particles, period 12 dp (>= 3 supports of 3.46 dp).
    all_combos::<3, _>(12, 40, Symplectic);
    println!("3D momentum/mass: {:.1} s", t.elapsed().as_secs_f64());
}

/// Runs the inviscid box with Symplectic at `cfl` to time `t_end`; returns the largest
/// `|E(t) - E(0)|/E(0)` over the steps, the largest internal-energy share and the step count.
fn inviscid_drift(cfl: f64, t_end: f64) -> (f64, f64, u64) {
    let (p, dom) = periodic_box::<2>(24, 1);
    let h = SmoothingLength::CoefH(1.0).h(DP, 2).unwrap();
    let eos = Tait::from_c0(C0, RHO0, 7.0).unwrap();
    let mut s: Solver<2, WendlandC2, NoViscosity, Symplectic, NoDiffusion, f64> =
        SolverBuilder::new(p, h, eos, dom).cfl(cfl).build().unwrap();
    let (ke0, ie0) = total_energy(&s);
    let e0 = ke0 + ie0;
    assert!(ie0 == 0.0 && ke0 > 0.0);
    let (mut max_drift, mut max_ie) = (0.0f64, 0.0f64);
    while s.time() < t_end {
        s.step().unwrap();
        let (ke, ie) = total_energy(&s);
        max_drift = max_drift.max(((ke + ie) - e0).abs() / e0);
        max_ie = max_ie.max(ie / e0);
    }
    println!(
        "inviscid Symplectic 2D, CFL {cfl}: t = {:.3} s in {} steps (dt {:.2e}-{:.2e} s), \
         E0 = {e0:.4e} J, max IE/E0 = {max_ie:.3}, max |E - E0|/E0 = {max_drift:.3e}",
        s.time(),
        s.stats().steps,
        s.stats().dt_min,
        s.stats().dt_max
    );
    (max_drift, max_ie, s.stats().steps)
}

#[test]
fn inviscid_symplectic_energy_drift_bounded() {
    // White-noise velocities excite acoustic modes down to the particle scale (omega dt about
    // 0.7 at CFL 0.2), so the drift of the (not exactly symplectic: density is integrated
    // by a predictor-corrector) DualSPHysics scheme is visible. It grows about linearly in
    // time, and falls about 8x per halving of the time step: it is time-integration error,
    // not a defect of the semi-discrete energy balance.
    //
    // (1) Default CFL 0.2 over 1000 steps (t = 1.1 s, c0 t / L = 9): measured 3.9e-2; bound
    //     5e-2, i.e. 5e-5 of E0 per step.
    let (drift, max_ie, steps) = inviscid_drift(0.2, 1.115);
    // The exchange is real: a sizeable share of the energy passes through the internal part.
    assert!(max_ie > 0.05, "internal energy share only {max_ie}");
    const DRIFT_BOUND_PER_STEP: f64 = 5e-5;
    assert!(
        drift < DRIFT_BOUND_PER_STEP * steps as f64,
        "energy drift {drift:e} >= {DRIFT_BOUND_PER_STEP:e} x {steps} steps"
    );
    // (2) The same physical time (t = 0.34 s) at CFL 0.2, 0.1, 0.05: measured 1.1e-2, 1.3e-3,
    //     1.7e-4 (ratios 8.1, 7.8). Asserted: each halving divides the drift by more than 4
    //     (at least second order) and at CFL 0.05 it is below 5e-4.
    let d: Vec<f64> = [0.2, 0.1, 0.05]
        .iter()
        .map(|&c| inviscid_drift(c, 0.34).0)
        .collect();
    println!(
        "drift ratios per halving of CFL: {:.2}, {:.2}",
        d[0] / d[1],
        d[1] / d[2]
    );
    assert!(d[0] / d[1] > 4.0 && d[1] / d[2] > 4.0, "drift {d:?}");
    assert!(d[2] < 5e-4, "drift at CFL 0.05: {:e}", d[2]);
}

type State = Vec<(u32, Vec<f64>, Vec<f64>, f64)>;

fn state_by_id<const D: usize>(p: &Particles<f64, D>) -> State {
    sorted_by_id(p)
        .iter()
        .map(|&i| {
            (
                p.id[i],
                p.pos[i].iter().copied().collect(),
                p.vel[i].iter().copied().collect(),
                p.rho[i],
            )
        })
        .collect()
}

fn dam_break_state(steps: usize) -> State {
    let dp = 0.005;
    let g = 9.81;
    let h = SmoothingLength::CoefH(1.0).h(dp, 2).unwrap();
    let eos = Tait::from_coefsound(20.0, g, 0.1, RHO0, 7.0).unwrap();
    let (p, dom) = Tank::<2>::new([0.3, 0.15], [0.1, 0.1], dp, 2.0 * h)
        .unwrap()
        .build::<f64>(&eos, g)
        .unwrap();
    let mut s: DualSphysics2d = SolverBuilder::new(p, h, eos, dom)
        .gravity([0.0, -g])
        .viscosity(Artificial::new(0.1, 1.0).unwrap())
        .build()
        .unwrap();
    for _ in 0..steps {
        s.step().unwrap();
    }
    state_by_id(s.particles())
}

fn box_state(steps: usize) -> State {
    let mut s = box_solver::<2, _, _, _>(
        24,
        Laminar::new(1e-3).unwrap(),
        MolteniColagrossi::new(0.1).unwrap(),
        Symplectic,
    );
    for _ in 0..steps {
        s.step().unwrap();
    }
    state_by_id(s.particles())
}

#[test]
fn bitwise_identical_with_one_and_two_threads() {
    let t = Instant::now();
    let a = with_threads(1, || dam_break_state(200));
    let b = with_threads(2, || dam_break_state(200));
    assert_eq!(a.len(), b.len());
    let moved = a.iter().filter(|s| s.2.iter().any(|&v| v != 0.0)).count();
    assert!(
        moved > 100,
        "the dam break did not move ({moved} particles)"
    );
    let diff = a.iter().zip(&b).filter(|(x, y)| x != y).count();
    println!(
        "dam break, {} particles, 200 steps: {diff} particles differ between 1 and 2 threads \
         ({moved} moving)",
        a.len()
    );
    assert!(a == b, "{diff} particles differ between 1 and 2 threads");
    let a = with_threads(1, || box_state(100));
    let b = with_threads(2, || box_state(100));
    let diff = a.iter().zip(&b).filter(|(x, y)| x != y).count();
    println!(
        "periodic box, {} particles, 100 steps: {diff} particles differ; {:.1} s",
        a.len(),
        t.elapsed().as_secs_f64()
    );
    assert!(a == b, "{diff} particles differ between 1 and 2 threads");
}

#[test]
fn blow_up_stops_with_step_time_particle_and_quantity() {
    // An out-of-band density on one particle (id 100): the run stops at the first step,
    // naming it.
    let mut s =
        box_solver::<2, _, _, _>(24, Artificial::default(), Fourtakas::default(), Symplectic);
    s.step().unwrap();
    let t1 = s.time();
    let k = s.particles().id.iter().position(|&id| id == 100).unwrap();
    s.particles_mut().rho[k] = 2000.0;
    let err = s.step().unwrap_err();
    let msg = err.to_string();
    println!("density blow-up: {msg}");
    match err {
        SimulationError::BlowUp {
            step,
            time,
            particle,
            kind,
            quantity,
            value,
        } => {
            assert_eq!(step, 2);
            assert!(time > t1 && time < 2.0 * t1 + 1e-3, "time {time}");
            assert_eq!(particle, 100);
            assert_eq!(kind, "fluid");
            assert_eq!(quantity, BlowUpQuantity::Density);
            assert!(value > 1300.0, "value {value}");
        }
        e => panic!("expected BlowUp, got {e:?}"),
    }
    for part in [
        "step 2",
        "particle 100",
        "fluid",
        "density outside the allowed band",
    ] {
        assert!(msg.contains(part), "message {msg:?} lacks {part:?}");
    }

    // A NaN velocity: NaN spreads to the neighbours within the step; the error names step 1
    // and a non-finite quantity of some particle.
    let mut s =
        box_solver::<2, _, _, _>(24, Artificial::default(), Fourtakas::default(), Symplectic);
    let k = s.particles().id.iter().position(|&id| id == 7).unwrap();
    s.particles_mut().vel[k][0] = f64::NAN;
    let err = s.step().unwrap_err();
    println!("NaN blow-up: {err}");
    match &err {
        SimulationError::BlowUp {
            step,
            quantity,
            value,
            ..
        } => {
            assert_eq!(*step, 1);
            assert!(
                matches!(
                    quantity,
                    BlowUpQuantity::Position | BlowUpQuantity::Velocity | BlowUpQuantity::Density
                ),
                "{quantity:?}"
            );
            assert!(!value.is_finite(), "value {value}");
        }
        e => panic!("expected BlowUp, got {e:?}"),
    }
    assert!(err.to_string().contains("not finite") || err.to_string().contains("NaN"));
}

#[test]
fn configuration_errors_name_the_field() {
    let h = SmoothingLength::CoefH(1.0).h(DP, 2).unwrap();
    let eos = Tait::from_c0(C0, RHO0, 7.0).unwrap();
    let field = |e: ConfigError| match e {
        ConfigError::OutOfRange { field, .. } | ConfigError::Invalid { field, .. } => field,
        e => panic!("unexpected {e:?}"),
    };

    let (p, dom) = periodic_box::<2>(24, 1);
    let r: Result<DualSphysics2d, _> = SolverBuilder::new(p, h, eos, dom).cfl(0.0).build();
    let e = r.err().expect("cfl = 0 accepted");
    println!("cfl = 0: {e}");
    assert!(e.to_string().contains("cfl"));
    assert_eq!(field(e), "cfl");

    let r: Result<DualSphysics2d, _> = SolverBuilder::new(
        Particles::new(),
        h,
        eos,
        [Axis::Periodic { lo: 0.0, hi: 0.24 }; 2],
    )
    .build();
    let e = r.err().expect("no particles accepted");
    println!("no particles: {e}");
    assert_eq!(field(e), "particles");

    let (p, dom) = periodic_box::<2>(24, 1);
    let r: Result<DualSphysics2d, _> = SolverBuilder::new(p, h, eos, dom)
        .density_band(1100.0, 1300.0)
        .build();
    let e = r.err().expect("band not around rho0 accepted");
    println!("density band: {e}");
    assert!(e.to_string().contains("density_band"));
    assert_eq!(field(e), "density_band");

    let (mut p, dom) = periodic_box::<2>(24, 1);
    p.rho[5] = 1200.0;
    let r: Result<DualSphysics2d, _> = SolverBuilder::new(p, h, eos, dom)
        .density_band(900.0, 1100.0)
        .build();
    let e = r.err().expect("initial density outside the band accepted");
    println!("initial density: {e}");
    assert_eq!(field(e), "particles.rho[5]");
}
