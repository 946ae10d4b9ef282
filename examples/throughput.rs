//! Throughput of the solver on two reference cases, one line per case:
//! `case=<name> particles=<N> steps=<n> wall_s=<t> particle_steps_per_s=<x> interactions_per_s=<y>`
//!
//! (a) `tank2d`: still water 0.4 m deep in a 2D tank 6.3 m long, dp = 0.01 m, coefh = 1.0
//!     (DualSPHysics convention), coefsound = 20, CFL 0.2, Wendland C2, artificial alpha = 0.01,
//!     Fourtakas delta = 0.1, Symplectic.
//! (b) `dambreak3d`: a 3D dam break of about 170,000 particles, same numerics.
//!
//! `cargo run --release --example throughput -- [--f32|--f64] [--steps N] [--case tank2d|dambreak3d]`

use sphwave::Real;
use sphwave::physics::{Artificial, Fourtakas, Tait};
use sphwave::scene::Tank;
use sphwave::solver::SolverBuilder;
use sphwave::solver::presets::DualSphysics;

const G: f64 = 9.81;

fn run<T: Real, const D: usize>(
    name: &str,
    inner: [f64; D],
    fluid: [f64; D],
    dp: f64,
    steps: usize,
    precision: &str,
) {
    let depth = fluid[D - 1];
    let eos = Tait::from_coefsound(20.0, G, depth, 1000.0, 7.0).expect("eos");
    let h = 1.0 * (D as f64).sqrt() * dp;
    let tank = Tank::<D>::new(inner, fluid, dp, 2.0 * h).expect("tank");
    let (p, dom) = tank.build::<T>(&eos, G).expect("particles");
    let n = p.len();
    let mut g = [0.0; D];
    g[D - 1] = -G;
    let mut s: DualSphysics<D, T> = SolverBuilder::new(p, h, eos, dom)
        .gravity(g)
        .viscosity(Artificial::new(0.01, 1.0).expect("visc"))
        .diffusion(Fourtakas::new(0.1).expect("ddt"))
        .cfl(0.2)
        .build()
        .expect("solver");
    // Warm-up (first steps allocate the sort buffers), then measure.
    for _ in 0..3 {
        s.step().expect("step");
    }
    let before = *s.stats();
    for _ in 0..steps {
        if let Err(e) = s.step() {
            eprintln!("{name}: {e}");
            return;
        }
    }
    let st = s.stats();
    let wall = st.wall_s - before.wall_s;
    let ps = (st.particle_steps - before.particle_steps) as f64;
    let pi = (st.pair_interactions - before.pair_interactions) as f64;
    println!(
        "case={name}_{precision} particles={n} steps={steps} wall_s={wall:.3} particle_steps_per_s={:.4e} interactions_per_s={:.4e}",
        ps / wall,
        pi / wall
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let flag = |f: &str| args.iter().any(|a| a == f);
    let value = |f: &str| {
        args.iter()
            .position(|a| a == f)
            .and_then(|i| args.get(i + 1))
            .cloned()
    };
    let steps: usize = value("--steps").and_then(|s| s.parse().ok()).unwrap_or(0);
    let case = value("--case");
    let precisions: Vec<&str> = if flag("--f32") {
        vec!["f32"]
    } else if flag("--f64") {
        vec!["f64"]
    } else {
        vec!["f32", "f64"]
    };
    for prec in precisions {
        if case.as_deref().is_none_or(|c| c == "tank2d") {
            let n = if steps > 0 { steps } else { 200 };
            let (inner, fluid) = ([6.3, 0.6], [6.3, 0.4]);
            match prec {
                "f32" => run::<f32, 2>("tank2d", inner, fluid, 0.01, n, prec),
                _ => run::<f64, 2>("tank2d", inner, fluid, 0.01, n, prec),
            }
        }
        if case.as_deref().is_none_or(|c| c == "dambreak3d") {
            let n = if steps > 0 { steps } else { 10 };
            let (inner, fluid) = ([1.0, 0.5, 0.5], [0.4, 0.5, 0.4]);
            match prec {
                "f32" => run::<f32, 3>("dambreak3d", inner, fluid, 0.01, n, prec),
                _ => run::<f64, 3>("dambreak3d", inner, fluid, 0.01, n, prec),
            }
        }
    }
}
