//! Throughput of the solver on the reference cases, one line per case and thread count:
//! `case=<name> particles=<N> steps=<n> wall_s=<t> particle_steps_per_s=<x> interactions_per_s=<y> threads=<k>`
//! and, when both 1 and 2 threads ran, `case=<name> parallel_efficiency=<e>` (the 2-thread
//! rate over twice the 1-thread rate).
//!
//! - `tank2d_f32`, `tank2d_f64`: still water 0.4 m deep in a 2D tank 6.3 m long, dp = 0.01 m,
//!   coefh = 1.0 (DualSPHysics convention), coefsound = 20, CFL 0.2, Wendland C2, artificial
//!   alpha = 0.01, Fourtakas delta = 0.1, Symplectic, DBC walls.
//! - `default_tank`: the scene and numerics of `cases/default.toml` (H 0.04 m, T 0.8 s, depth
//!   0.3 m, dp 0.02 m, coefh 1.3, coefsound 10, Wendland C4, laminar viscosity 1e-6 m^2/s,
//!   Fourtakas delta = 0.1, mDBC with the wall velocity, piston paddle, damping zone), f64 as
//!   the `sphwave` command runs it, timed from t = 2 s (waves running).
//! - `default_tank_shifted`: `default_tank` with the default particle shifting on.
//! - `dambreak3d_f32`: a 3D dam break of about 170,000 particles, the numerics of `tank2d`.
//!
//! `cargo run --release --example throughput -- [--case NAME] [--steps N] [--threads 1,2] [--skin S]`
//! (`--threads` takes a comma-separated list; by default 1 and 2.)

use sphwave::Real;
use sphwave::integrator::Integrator;
use sphwave::kernel::Kernel;
use sphwave::physics::{Artificial, DensityDiffusion, Fourtakas, Laminar, Tait, Viscosity};
use sphwave::scene::Tank;
use sphwave::solver::presets::{DualSphysics, WaveTankDefault2d};
use sphwave::solver::{Shifting, Solver, SolverBuilder};
use sphwave::tank::WaveTank;

#[path = "common/args.rs"]
mod args;

const G: f64 = 9.81;

/// The neighbour-list skin (fraction of the support radius), from `--skin`.
static SKIN: std::sync::OnceLock<f64> = std::sync::OnceLock::new();

fn skin() -> f64 {
    *SKIN.get().unwrap_or(&sphwave::solver::DEFAULT_SKIN)
}

/// One measured row: particle-steps/s.
fn measure<const D: usize, K: Kernel, V: Viscosity, I: Integrator, F: DensityDiffusion, T: Real>(
    name: &str,
    s: &mut Solver<D, K, V, I, F, T>,
    steps: usize,
    threads: usize,
) -> Option<f64> {
    // Warm-up (the first steps size the sort and list buffers), then measure.
    for _ in 0..3 {
        s.step().ok()?;
    }
    let before = *s.stats();
    for _ in 0..steps {
        if let Err(e) = s.step() {
            eprintln!("{name}: {e}");
            return None;
        }
    }
    let st = s.stats();
    let wall = st.wall_s - before.wall_s;
    let ps = (st.particle_steps - before.particle_steps) as f64 / wall;
    let pi = (st.pair_interactions - before.pair_interactions) as f64 / wall;
    println!(
        "case={name} particles={} steps={steps} wall_s={wall:.3} particle_steps_per_s={ps:.4e} interactions_per_s={pi:.4e} threads={threads} neighbour_builds={} bytes_per_particle={:.0}",
        s.particles().len(),
        st.neighbour_builds - before.neighbour_builds,
        s.memory_bytes() as f64 / s.particles().len() as f64,
    );
    let ph = &st.phases;
    let b = &before.phases;
    let share = |x: f64, y: f64| 100.0 * (x - y) / wall;
    println!(
        "case={name} threads={threads} phase_percent neighbours={:.1} mdbc={:.1} pack={:.1} pairs={:.1} integrate={:.1} shifting={:.1} damping={:.1} check={:.1}",
        share(ph.neighbours, b.neighbours),
        share(ph.mdbc, b.mdbc),
        share(ph.pack, b.pack),
        share(ph.pairs, b.pairs),
        share(ph.integrate, b.integrate),
        share(ph.shifting, b.shifting),
        share(ph.damping, b.damping),
        share(ph.check, b.check),
    );
    Some(ps)
}

/// The still-water tank or the dam break: a box of fluid in a DBC tank.
fn still_box<T: Real, const D: usize>(
    inner: [f64; D],
    fluid: [f64; D],
    dp: f64,
) -> DualSphysics<D, T> {
    let depth = fluid[D - 1];
    let eos = Tait::water_coefsound(20.0, G, depth).expect("eos");
    let h = 1.0 * (D as f64).sqrt() * dp;
    let tank = Tank::<D>::new(inner, fluid, dp, 2.0 * h).expect("tank");
    let (p, dom) = tank.build::<T>(&eos, G).expect("particles");
    let mut g = [0.0; D];
    g[D - 1] = -G;
    SolverBuilder::new(p, h, eos, dom)
        .gravity(g)
        .viscosity(Artificial::new(0.01, 1.0).expect("visc"))
        .diffusion(Fourtakas::new(0.1).expect("ddt"))
        .cfl(0.2)
        .neighbour_skin(skin())
        .build()
        .expect("solver")
}

/// The default case of the `sphwave` command, run to t = 2 s (the paddle ramped up); with
/// `shifting`, the same with the default particle shifting on (`shifting = true`).
fn default_tank(shifting: bool) -> WaveTankDefault2d {
    let mut scene = WaveTank::<2>::default_case().build::<f64>().expect("scene");
    let b = scene
        .solver_builder()
        .expect("builder")
        .viscosity(Laminar::new(1e-6).expect("visc"))
        .diffusion(Fourtakas::new(0.1).expect("ddt"))
        .cfl(0.2)
        .neighbour_skin(skin());
    let b = if shifting {
        b.shifting(Shifting::new(scene.dp).expect("shifting"))
    } else {
        b
    };
    let mut s: WaveTankDefault2d = b.build().expect("solver");
    s.run_until(2.0, 1.0, |_| {}).expect("spin-up");
    s
}

fn run_case(name: &str, steps: Option<usize>, threads: usize) -> Option<f64> {
    match name {
        "tank2d_f32" => {
            let mut s = still_box::<f32, 2>([6.3, 0.6], [6.3, 0.4], 0.01);
            measure(name, &mut s, steps.unwrap_or(200), threads)
        }
        "tank2d_f64" => {
            let mut s = still_box::<f64, 2>([6.3, 0.6], [6.3, 0.4], 0.01);
            measure(name, &mut s, steps.unwrap_or(200), threads)
        }
        "default_tank" => {
            let mut s = default_tank(false);
            measure(name, &mut s, steps.unwrap_or(2000), threads)
        }
        "default_tank_shifted" => {
            let mut s = default_tank(true);
            measure(name, &mut s, steps.unwrap_or(2000), threads)
        }
        "dambreak3d_f32" => {
            let mut s = still_box::<f32, 3>([1.0, 0.5, 0.5], [0.4, 0.5, 0.4], 0.01);
            measure(name, &mut s, steps.unwrap_or(10), threads)
        }
        other => {
            eprintln!("unknown case {other}");
            None
        }
    }
}

fn main() {
    let args = args::Args::from_env();
    let steps: Option<usize> = args::or_exit(args.parse("--steps"));
    if let Some(s) = args::or_exit(args.parse("--skin")) {
        SKIN.set(s).expect("set once");
    }
    let threads: Vec<usize> = match args::or_exit(args.value("--threads")) {
        Some(t) => t
            .split(',')
            .map(|x| {
                x.parse().unwrap_or_else(|_| {
                    eprintln!("--threads {t}: a comma-separated list of thread counts");
                    std::process::exit(2)
                })
            })
            .collect(),
        None => vec![1, 2],
    };
    let cases: Vec<String> = match args::or_exit(args.value("--case")) {
        Some(c) => vec![c.to_string()],
        None => [
            "tank2d_f32",
            "tank2d_f64",
            "default_tank",
            "default_tank_shifted",
            "dambreak3d_f32",
        ]
        .map(String::from)
        .to_vec(),
    };
    for case in &cases {
        let mut rates = Vec::new();
        for &n in &threads {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .expect("thread pool");
            let r = pool.install(|| run_case(case, steps, n));
            rates.push((n, r));
        }
        let one = rates.iter().find(|(n, _)| *n == 1).and_then(|r| r.1);
        let two = rates.iter().find(|(n, _)| *n == 2).and_then(|r| r.1);
        if let (Some(a), Some(b)) = (one, two) {
            println!("case={case} parallel_efficiency={:.3}", b / (2.0 * a));
        }
    }
}
