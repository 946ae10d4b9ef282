//! The velocity filter of particle noise (`sphwave::solver::VelocityFilter`: Stolz, Adams &
//! Kleiser 2001's deconvolution relaxation `v <- v + chi dt (2 G[v] - G[G[v]] - v)`, `G` the
//! Shepard-normalised kernel smoothing over the fluid).
//!
//! Measured:
//! 1. **noise falls**: a fully periodic box of fluid without viscosity, diffusion or gravity,
//!    every particle given a random velocity of up to 0.1 m/s (seeded): particle-scale noise
//!    mostly. With the filter at `chi = 50 /s` the kinetic energy after 100 steps is a small
//!    fraction of what it is without (factors at the assertions).
//! 2. **threads**: that box and a dam break (walls, gravity, Verlet) with the filter on give
//!    bitwise identical states with 1 and 2 rayon threads.
//! 3. **off by default**: a solver without it reports none.
//! 4. **propagation** (slow tier): the periodic wave of `examples/periodic_wave.rs` with the
//!    default case's set-up (Wendland C4, laminar viscosity), 20 periods, with the filter at
//!    1 /s every 10 steps and without: the filter takes most of the particle noise out and
//!    lowers the wave's loss per wavelength (figures at the assertions; docs/wave_decay.md,
//!    "A filter of the particle noise").

#[path = "../../examples/periodic_wave.rs"]
#[allow(dead_code)]
mod periodic_wave;

use crate::common::threads::{state_2d, with_threads};
use rand::{RngExt, SeedableRng};
use sphwave::dim::Vector;
use sphwave::integrator::{Symplectic, Verlet};
use sphwave::kernel::{SmoothingLength, WendlandC2};
use sphwave::neighbours::Axis;
use sphwave::particles::{ParticleKind, Particles};
use sphwave::physics::{Artificial, Fourtakas, NoDiffusion, NoViscosity, Tait};
use sphwave::scene::Tank;
use sphwave::solver::{Solver, SolverBuilder, VelocityFilter};

const RHO0: f64 = 1000.0;
const DP: f64 = 0.01;

type BoxSolver = Solver<2, WendlandC2, NoViscosity, Symplectic, NoDiffusion, f64>;

/// A fully periodic 24 x 24 box of fluid on a lattice, random velocities (seeded).
fn noisy_box(filter: Option<VelocityFilter>) -> BoxSolver {
    let n = 24;
    let l = n as f64 * DP;
    let pts = sphwave::lattice::regular::<f64, 2>([0.0; 2], [l; 2], DP).unwrap();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(5);
    let mut p = Particles::<f64, 2>::new();
    for x in pts {
        let v = Vector::<f64, 2>::from_fn(|_, _| rng.random_range(-0.1..0.1));
        p.push(ParticleKind::Fluid, x, v, RHO0, RHO0 * DP * DP);
    }
    let h = SmoothingLength::CoefH(1.3).h(DP, 2).unwrap();
    let eos = Tait::from_c0(2.0, RHO0, 7.0).unwrap();
    let b = SolverBuilder::new(p, h, eos, [Axis::Periodic { lo: 0.0, hi: l }; 2]);
    match filter {
        Some(f) => b.velocity_filter(f),
        None => b,
    }
    .build()
    .unwrap()
}

fn kinetic(p: &Particles<f64, 2>) -> f64 {
    (0..p.len())
        .map(|i| 0.5 * p.mass[i] * p.vel[i].norm_squared())
        .sum()
}

#[test]
fn the_filter_takes_out_particle_noise() {
    let steps = 100;
    let mut on = noisy_box(Some(VelocityFilter::new(50.0).unwrap()));
    let mut off = noisy_box(None);
    assert_eq!(on.velocity_filter().map(|f| f.rate()), Some(50.0));
    assert!(off.velocity_filter().is_none());
    let e0 = kinetic(on.particles());
    let mut t = 0.0;
    for _ in 0..steps {
        t += on.step().unwrap();
        off.step().unwrap();
    }
    let (e_on, e_off) = (kinetic(on.particles()), kinetic(off.particles()));
    println!(
        "noisy box, {steps} steps ({t:.3} s): kinetic energy {:.3} (filter) and {:.3} (none) \
         of the start",
        e_on / e0,
        e_off / e0
    );
    // Without the filter the noise turns into sound and stays: measured 0.81 of the start
    // after 0.18 s. With it (chi t = 8.9, ten passes) the particle-scale part goes within a
    // few passes and the longer waves of the random field, which the filter damps less,
    // remain: measured 0.034 of the start, 0.042 of the unfiltered run's. Accepted: below a
    // tenth of it.
    assert!(e_on < 0.1 * e_off, "{e_on} against {e_off}");
}

fn box_run() -> Vec<(u32, [f64; 2], [f64; 2], f64)> {
    let mut s = noisy_box(Some(VelocityFilter::new(20.0).unwrap()));
    for _ in 0..60 {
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
            .velocity_filter(VelocityFilter::new(5.0).unwrap())
            .build()
            .unwrap();
    for _ in 0..150 {
        s.step().unwrap();
    }
    // The collapse rebuilds the lists: some steps filter over the cell grid.
    assert!(s.neighbour_list().builds() > 1);
    state_2d(s.particles())
}

#[test]
fn bitwise_identical_with_one_and_two_threads() {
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
}

/// The periodic wave's summary with the given extra options (20 periods, C4, laminar).
fn propagation(extra: &[&str]) -> periodic_wave::Outcome {
    let mut words = vec!["--c4", "--laminar", "1e-6", "--periods", "20"];
    words.extend_from_slice(extra);
    periodic_wave::run_words(&words).unwrap()
}

#[test]
#[ignore = "slow: two 20-period runs of the periodic wave, about 20 s each on 2 cores"]
fn the_filter_slows_the_wave_s_loss_in_propagation() {
    let off = propagation(&[]);
    let on = propagation(&["--filter", "1"]);
    let get = |o: &periodic_wave::Outcome, n: &str| o.get(n).unwrap();
    let (d_off, d_on) = (
        get(&off, "decay_per_wavelength"),
        get(&on, "decay_per_wavelength"),
    );
    let (n_off, n_on) = (
        get(&off, "noise_ke_end_over_linear"),
        get(&on, "noise_ke_end_over_linear"),
    );
    println!(
        "periodic wave, 20 periods: decay per wavelength {d_off:.4} without, {d_on:.4} with the \
         filter; noise energy at the end {n_off:.4} and {n_on:.4} of the linear wave's"
    );
    // Measured 0.0561 without and 0.0418 with. The run's own scatter (round-off grown over 20
    // periods) is not known for this measure; the margin asks for half the measured gain.
    assert!(d_on < d_off - 0.007, "{d_on} against {d_off}");
    // Noise energy: measured 0.051 without and 0.0125 with (a factor 4.1); asked: a factor 2.
    assert!(n_on < 0.5 * n_off, "{n_on} against {n_off}");
    // The wave is not damped instead: its decay with the filter stays below the unfiltered
    // one's (above) and within the measured 0.0418 + 0.01.
    assert!(d_on < 0.052, "{d_on}");
}
