//! Particle shifting (Lind et al. 2012, J. Comput. Phys. 231, in the DualSPHysics form):
//! `dr_a = -A h |v_a| dt s_a sum_b (m_b/rho_b) grad_a W_ab`, `s_a` the free-surface factor
//! from `div r_a` (see `sphwave::solver::Shifting`).
//!
//! Measured:
//! 1. **disorder falls**: a jittered lattice (30 x 30, dp = 0.01 m, jitter +-0.25 dp, seeded) in
//!    a fully periodic box without gravity, moving at a uniform velocity U = 0.1 m/s. With
//!    every `v_ab = 0` the continuity and momentum sums vanish, so without shifting the
//!    lattice translates rigidly and its disorder stays what it was; with shifting on, the
//!    disorder (rms of `h |grad C|` and the standard deviation of the Shepard sum
//!    `sum_b V_b W_ab`, both computed independently with `SphOperators`) must fall by the
//!    factors stated at the assertions after 150 steps.
//! 2. **free surface**: a still-water channel (periodic along x, bottom wall of DBC particles,
//!    depth 0.1 m, dp = 0.01 m) carrying a uniform current U = 0.1 sqrt(g H), so that the
//!    shifting is strong (`|v|` is not small) while the hydrostatic state holds. With the
//!    default detection the top layer is never shifted (`div r < threshold`, displacement
//!    exactly zero), it rises by less than 0.01 dp, no particle rises more than 0.1 dp above
//!    its start, and no particle crosses the bed. With the detection switched off
//!    (threshold 0) the top layer is pushed outwards (0.69 dp in 1000 steps): the contrast
//!    shows the detection is what keeps the surface.
//! 3. **conservation**: a shifting pass moves positions only: masses, velocities, densities
//!    and hence total mass and momentum are bitwise unchanged.
//! 4. **threads**: a periodic box (Symplectic) and a dam break (Verlet, walls) with shifting on
//!    give bitwise identical states with 1 and 2 rayon threads.
//! 5. **configuration errors** name the field.

use crate::common::threads::{state_2d, with_threads};
use rand::{RngExt, SeedableRng};
use sphwave::dim::Vector;
use sphwave::error::ConfigError;
use sphwave::integrator::{Symplectic, Verlet};
use sphwave::kernel::{SmoothingLength, WendlandC2};
use sphwave::neighbours::{Axis, CellList};
use sphwave::operators::SphOperators;
use sphwave::particles::{ParticleKind, Particles};
use sphwave::physics::{Artificial, Fourtakas, MolteniColagrossi, NoDiffusion, NoViscosity, Tait};
use sphwave::scene::Tank;
use sphwave::solver::presets::DualSphysics2d;
use sphwave::solver::{ShiftMode, Shifting, Solver, SolverBuilder};
use std::time::Instant;

const RHO0: f64 = 1000.0;
const DP: f64 = 0.01;

fn h2d() -> f64 {
    SmoothingLength::CoefH(1.0).h(DP, 2).unwrap()
}

/// A fully periodic `n x n` box of fluid on a lattice jittered by `+-jitter` (m), seeded, all
/// particles at velocity `u`.
fn jittered_box(n: usize, jitter: f64, u: [f64; 2]) -> (Particles<f64, 2>, [Axis<f64>; 2]) {
    let l = n as f64 * DP;
    let mut pts = sphwave::lattice::regular::<f64, 2>([0.0; 2], [l; 2], DP).unwrap();
    sphwave::lattice::jitter(&mut pts, jitter, 11);
    let mut p = Particles::<f64, 2>::new();
    for mut x in pts {
        for k in 0..2 {
            x[k] = x[k].rem_euclid(l);
        }
        p.push(
            ParticleKind::Fluid,
            x,
            Vector::<f64, 2>::from(u),
            RHO0,
            RHO0 * DP * DP,
        );
    }
    (p, [Axis::Periodic { lo: 0.0, hi: l }; 2])
}

type BoxSolver = Solver<2, WendlandC2, NoViscosity, Symplectic, NoDiffusion, f64>;

fn box_solver(n: usize, jitter: f64, u: [f64; 2], shifting: Option<Shifting>) -> BoxSolver {
    let (p, dom) = jittered_box(n, jitter, u);
    let eos = Tait::from_c0(2.0, RHO0, 7.0).unwrap();
    let b = SolverBuilder::new(p, h2d(), eos, dom);
    match shifting {
        Some(s) => b.shifting(s),
        None => b,
    }
    .build()
    .unwrap()
}

/// (rms of `h |grad C_a|`, standard deviation of the Shepard sum) over all particles,
/// with `grad C_a = sum_b V_b grad W_ab`, `V_b = m_b/rho_b`, on a periodic grid.
fn disorder(p: &Particles<f64, 2>, l: f64) -> (f64, f64) {
    let h = h2d();
    let vol: Vec<f64> = p.mass.iter().zip(&p.rho).map(|(m, r)| m / r).collect();
    let mut cells = CellList::new([Axis::Periodic { lo: 0.0, hi: l }; 2], 2.0 * h).unwrap();
    cells.build(&p.pos);
    let ops = SphOperators::<f64, WendlandC2, 2>::with_cells(&p.pos, &vol, h, cells).unwrap();
    let ones = vec![1.0; p.len()];
    let n = p.len() as f64;
    let g2: f64 = (0..p.len())
        .map(|a| (ops.gradient(a, &ones) * h).norm_squared())
        .sum();
    let s: Vec<f64> = (0..p.len()).map(|a| ops.shepard(a)).collect();
    let mean = s.iter().sum::<f64>() / n;
    let var = s.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n;
    ((g2 / n).sqrt(), var.sqrt())
}

#[test]
fn shifting_reduces_disorder_of_a_jittered_lattice() {
    let t = Instant::now();
    let (n, jitter, u, steps) = (30, 0.25 * DP, [0.08, 0.06], 150);
    let l = n as f64 * DP;
    let mut on = box_solver(n, jitter, u, Some(Shifting::new(DP).unwrap()));
    let mut off = box_solver(n, jitter, u, None);
    let (g0, s0) = disorder(on.particles(), l);
    for _ in 0..steps {
        on.step().unwrap();
        off.step().unwrap();
    }
    let (g_on, s_on) = disorder(on.particles(), l);
    let (g_off, s_off) = disorder(off.particles(), l);
    let travelled = 0.1 * on.time();
    println!(
        "jittered box {n}x{n}, {steps} steps, t = {:.3} s, U t = {:.2} dp: rms h|grad C| \
         {g0:.4} -> on {g_on:.4} / off {g_off:.4} (ratio {:.3}); std Shepard {s0:.4} -> \
         on {s_on:.4} / off {s_off:.4} (ratio {:.3}); {:.1} s",
        on.time(),
        travelled / DP,
        g_on / g_off,
        s_on / s_off,
        t.elapsed().as_secs_f64()
    );
    // Without shifting the lattice only translates (v_ab = 0 everywhere): disorder unchanged
    // up to round-off of the positions.
    assert!((g_off - g0).abs() < 1e-9 * g0 && (s_off - s0).abs() < 1e-9 * s0);
    // Velocities never change (zero rates), so momentum is untouched by the shifting runs too.
    assert!(
        on.particles()
            .vel
            .iter()
            .all(|v| *v == Vector::<f64, 2>::from(u))
    );
    // Measured ratios 0.059 (grad C) and 0.064 (Shepard std); bound 0.1, a margin of 1.6x.
    assert!(g_on < 0.1 * g_off, "grad C ratio {}", g_on / g_off);
    assert!(s_on < 0.1 * s_off, "Shepard std ratio {}", s_on / s_off);
}

/// A channel periodic along x (0.4 m) with a DBC bed, still water 0.1 m deep carrying a
/// uniform current `u` (m/s); returns the solver and the still-water depth.
fn channel(shifting: Option<Shifting>, u: f64) -> (DualSphysics2d, f64) {
    let (g, depth, width) = (9.81, 0.1, 0.4);
    let h = h2d();
    let eos = Tait::from_coefsound(20.0, g, depth, RHO0, 7.0).unwrap();
    let (mut p, dom) = Tank::<2>::new([width, 0.2], [width, depth], DP, 2.0 * h)
        .unwrap()
        .periodic(0)
        .unwrap()
        .build::<f64>(&eos, g)
        .unwrap();
    for i in 0..p.len() {
        if p.kind[i].is_fluid() {
            p.vel[i][0] = u;
        }
    }
    let b = SolverBuilder::new(p, h, eos, dom)
        .gravity([0.0, -g])
        .viscosity(Artificial::new(0.01, 1.0).unwrap())
        .diffusion(Fourtakas::new(0.1).unwrap());
    let s = match shifting {
        Some(s) => b.shifting(s),
        None => b,
    }
    .build()
    .unwrap();
    (s, depth)
}

struct ChannelRun {
    /// Largest rise of a top-layer particle above its initial height (m), over the run.
    top_rise: f64,
    /// Largest rise of any fluid particle above its initial height (m), over the run.
    max_rise: f64,
    /// Lowest fluid height (m).
    min_z: f64,
    /// Largest `div r` of a top-layer particle, over the outputs.
    top_div_max: f64,
    /// Largest upward displacement of a top-layer particle in one pass (m).
    top_shift_up: f64,
    /// Largest |displacement| in the bulk (m) in one pass.
    bulk_shift: f64,
}

fn run_channel(shifting: Option<Shifting>, steps: usize) -> ChannelRun {
    let u = 0.1 * (9.81f64 * 0.1).sqrt();
    let (mut s, depth) = channel(shifting, u);
    let z0: Vec<f64> = {
        let p = s.particles();
        let mut z = vec![0.0; p.len()];
        for i in 0..p.len() {
            z[p.id[i] as usize] = p.pos[i][1];
        }
        z
    };
    let mut r = ChannelRun {
        top_rise: 0.0,
        max_rise: 0.0,
        min_z: f64::INFINITY,
        top_div_max: 0.0,
        top_shift_up: 0.0,
        bulk_shift: 0.0,
    };
    for _ in 0..steps {
        s.step().unwrap();
        let p = s.particles();
        let (div, dr) = (s.position_divergence(), s.shift_displacements());
        for i in 0..p.len() {
            if !p.kind[i].is_fluid() {
                continue;
            }
            let z_start = z0[p.id[i] as usize];
            r.max_rise = r.max_rise.max(p.pos[i][1] - z_start);
            r.min_z = r.min_z.min(p.pos[i][1]);
            if z_start > depth - DP {
                r.top_rise = r.top_rise.max(p.pos[i][1] - z_start);
            }
            if dr.is_empty() {
                continue;
            }
            if z_start > depth - DP {
                r.top_div_max = r.top_div_max.max(div[i]);
                r.top_shift_up = r.top_shift_up.max(dr[i][1]);
            } else if z_start > 3.0 * DP && z_start < depth - 4.0 * DP {
                r.bulk_shift = r.bulk_shift.max(dr[i].amax());
            }
        }
    }
    r
}

#[test]
fn free_surface_is_detected_and_stays() {
    let t = Instant::now();
    let steps = 1000;
    let on = run_channel(Some(Shifting::new(DP).unwrap()), steps);
    let off = run_channel(None, steps);
    let no_detection = run_channel(
        Some(Shifting::new(DP).unwrap().with_threshold(0.0).unwrap()),
        steps,
    );
    for (name, r) in [
        ("default", &on),
        ("off", &off),
        ("threshold 0", &no_detection),
    ] {
        println!(
            "channel, {steps} steps, shifting {name}: max rise top layer {:.4} dp, all {:.4} dp, \
             min z {:.3} dp, top-layer max div r {:.3}, max top shift up {:.2e} dp, max bulk \
             shift {:.2e} dp",
            r.top_rise / DP,
            r.max_rise / DP,
            r.min_z / DP,
            r.top_div_max,
            r.top_shift_up / DP,
            r.bulk_shift / DP
        );
    }
    println!("{:.1} s", t.elapsed().as_secs_f64());
    let thr = Shifting::default_threshold(2);
    // The top layer is flagged (div r below the threshold) and never shifted.
    assert!(on.top_div_max < thr, "top layer div r {}", on.top_div_max);
    assert!(
        on.top_shift_up == 0.0,
        "top layer shifted up by {}",
        on.top_shift_up
    );
    // Shifting is active in the bulk (the current makes |v| sizeable).
    assert!(on.bulk_shift > 0.0);
    // The surface stays: the top layer rises by less than 0.01 dp (measured 1e-4 dp; without
    // shifting 0). The layer below it, half weighted by the ramp between the threshold and
    // d, is shifted up towards the surface layer and compressed against it: measured 0.081 dp
    // after these 1000 steps (0.0025 dp without shifting), growing ever more slowly (0.12 dp
    // after 3000 steps). Bound for all particles: 0.1 dp.
    assert!(
        on.top_rise < 0.01 * DP,
        "top-layer rise {} dp",
        on.top_rise / DP
    );
    assert!(on.max_rise < 0.1 * DP, "rise {} dp", on.max_rise / DP);
    // No particle crosses the bed (its interface is z = 0, the first layer at dp/2).
    assert!(on.min_z > 0.0 && no_detection.min_z > 0.0);
    // Without detection the top layer is pushed outwards (up), by far more than with it.
    assert!(no_detection.top_shift_up > 0.0);
    assert!(
        no_detection.top_rise > 0.3 * DP,
        "no-detection top-layer rise {} dp",
        no_detection.top_rise / DP
    );
}

#[test]
fn shifting_pass_moves_positions_only() {
    // Random velocities: every particle gets its own |v_a|.
    let (mut p, dom) = jittered_box(24, 0.25 * DP, [0.0, 0.0]);
    let mut rng = rand_pcg::Pcg64::seed_from_u64(5);
    for v in p.vel.iter_mut() {
        *v = Vector::<f64, 2>::from_fn(|_, _| rng.random_range(-0.1..0.1));
    }
    let eos = Tait::from_c0(2.0, RHO0, 7.0).unwrap();
    let mut s: BoxSolver = SolverBuilder::new(p, h2d(), eos, dom)
        .shifting(Shifting::new(DP).unwrap())
        .build()
        .unwrap();
    let before = s.particles().clone();
    let mass0: f64 = before.mass.iter().sum();
    let mom0 = before.fluid_momentum();
    s.apply_shifting(1e-3);
    let after = s.particles();
    let moved = (0..after.len())
        .map(|i| (after.pos[i] - before.pos[i]).amax())
        .fold(0.0f64, f64::max);
    let mass1: f64 = after.mass.iter().sum();
    let mom1 = after.fluid_momentum();
    println!(
        "one pass: max displacement {:.3e} dp; total mass {mass0} -> {mass1}; momentum \
         {mom0:?} -> {mom1:?}",
        moved / DP
    );
    assert!(moved > 0.0 && moved <= 0.1 * DP + 1e-18);
    assert_eq!(after.id, before.id, "the pass must not re-sort");
    assert!(mass1 == mass0 && after.mass == before.mass);
    assert!(after.vel == before.vel && after.rho == before.rho);
    assert!(mom1 == mom0);
}

fn box_run() -> Vec<(u32, [f64; 2], [f64; 2], f64)> {
    let (mut p, dom) = jittered_box(24, 0.25 * DP, [0.0, 0.0]);
    let mut rng = rand_pcg::Pcg64::seed_from_u64(9);
    for v in p.vel.iter_mut() {
        *v = Vector::<f64, 2>::from_fn(|_, _| rng.random_range(-0.1..0.1));
    }
    let eos = Tait::from_c0(2.0, RHO0, 7.0).unwrap();
    let mut s: Solver<2, WendlandC2, NoViscosity, Symplectic, MolteniColagrossi, f64> =
        SolverBuilder::new(p, h2d(), eos, dom)
            .diffusion(MolteniColagrossi::new(0.1).unwrap())
            .shifting(Shifting::new(DP).unwrap())
            .build()
            .unwrap();
    for _ in 0..80 {
        s.step().unwrap();
    }
    state_2d(s.particles())
}

fn dam_break_run() -> Vec<(u32, [f64; 2], [f64; 2], f64)> {
    let (dp, g) = (0.005, 9.81);
    let h = SmoothingLength::CoefH(1.0).h(dp, 2).unwrap();
    let eos = Tait::from_coefsound(20.0, g, 0.1, RHO0, 7.0).unwrap();
    let (p, dom) = Tank::<2>::new([0.3, 0.15], [0.1, 0.1], dp, 2.0 * h)
        .unwrap()
        .build::<f64>(&eos, g)
        .unwrap();
    let mut s: Solver<2, WendlandC2, Artificial, Verlet, Fourtakas, f64> =
        SolverBuilder::new(p, h, eos, dom)
            .gravity([0.0, -g])
            .viscosity(Artificial::new(0.1, 1.0).unwrap())
            .shifting(Shifting::new(dp).unwrap().with_mode(ShiftMode::Full))
            .build()
            .unwrap();
    for _ in 0..150 {
        s.step().unwrap();
    }
    assert!(s.shift_displacements().iter().any(|d| d.amax() > 0.0));
    state_2d(s.particles())
}

#[test]
fn bitwise_identical_with_one_and_two_threads() {
    let t = Instant::now();
    for (name, run) in [
        ("periodic box, Symplectic", box_run as fn() -> _),
        ("dam break, Verlet", dam_break_run),
    ] {
        let a = with_threads(1, run);
        let b = with_threads(2, run);
        let diff = a.iter().zip(&b).filter(|(x, y)| x != y).count();
        println!(
            "{name}: {} particles, {diff} differ between 1 and 2 threads",
            a.len()
        );
        assert!(a == b, "{name}: {diff} particles differ");
    }
    println!("{:.1} s", t.elapsed().as_secs_f64());
}

#[test]
fn configuration_errors_name_the_field() {
    let field = |e: ConfigError| match e {
        ConfigError::OutOfRange { field, .. } | ConfigError::Invalid { field, .. } => field,
        e => panic!("unexpected {e:?}"),
    };
    let base = Shifting::new(DP).unwrap();
    let cases: [(Result<Shifting, ConfigError>, &str); 7] = [
        (Shifting::new(0.0), "shifting.dp"),
        (Shifting::new(f64::NAN), "shifting.dp"),
        (base.with_coefficient(0.0), "shifting.coefficient"),
        (base.with_coefficient(f64::INFINITY), "shifting.coefficient"),
        (base.with_threshold(-0.5), "shifting.threshold"),
        (base.with_max_shift(0.0), "shifting.max_shift"),
        (
            Shifting::custom(2.0, Some(1.0), -1.0, ShiftMode::FluidOnly),
            "shifting.max_shift",
        ),
    ];
    for (r, name) in cases {
        let e = r.expect_err(name);
        println!("{name}: {e}");
        assert_eq!(field(e), name);
    }
    // A threshold at or above the dimension is caught at build (the scaling divides by d - thr).
    let (p, dom) = jittered_box(24, 0.0, [0.0, 0.0]);
    let eos = Tait::from_c0(2.0, RHO0, 7.0).unwrap();
    let r: Result<BoxSolver, _> = SolverBuilder::new(p, h2d(), eos, dom)
        .shifting(base.with_threshold(2.0).unwrap())
        .build();
    let e = r.err().expect("threshold 2 in 2D accepted");
    println!("threshold 2 in 2D: {e}");
    assert_eq!(field(e), "shifting.threshold");
}
