//! The pair loop's run-time-selected vector code paths (AVX-512F, AVX2, baseline) compute
//! bitwise identical results: a short 2D dam break and a 3D box run once on the widest path the
//! CPU offers and once forced onto the baseline path, and every particle's position, velocity
//! and density (matched by id) must be equal as raw floats.

use sphwave::Real;
use sphwave::physics::{Artificial, Fourtakas, Tait};
use sphwave::scene::Tank;
use sphwave::solver::presets::DualSphysics;
use sphwave::solver::{SolverBuilder, set_baseline_simd_only};

fn run<T: Real, const D: usize>(
    inner: [f64; D],
    fluid: [f64; D],
    dp: f64,
    steps: usize,
) -> Vec<(u32, Vec<T>)> {
    let g = 9.81;
    let eos = Tait::from_coefsound(20.0, g, fluid[D - 1], 1000.0, 7.0).unwrap();
    let h = (D as f64).sqrt() * dp;
    let (p, dom) = Tank::<D>::new(inner, fluid, dp, 2.0 * h)
        .unwrap()
        .build::<T>(&eos, g)
        .unwrap();
    let mut grav = [0.0; D];
    grav[D - 1] = -g;
    let mut s: DualSphysics<D, T> = SolverBuilder::new(p, h, eos, dom)
        .gravity(grav)
        .viscosity(Artificial::new(0.05, 1.0).unwrap())
        .diffusion(Fourtakas::new(0.1).unwrap())
        .build()
        .unwrap();
    for _ in 0..steps {
        s.step().unwrap();
    }
    let p = s.particles();
    let mut out: Vec<(u32, Vec<T>)> = (0..p.len())
        .map(|i| {
            let mut v: Vec<T> = p.pos[i].iter().chain(p.vel[i].iter()).copied().collect();
            v.push(p.rho[i]);
            (p.id[i], v)
        })
        .collect();
    out.sort_by_key(|(id, _)| *id);
    out
}

fn compare<T: Real, const D: usize>(inner: [f64; D], fluid: [f64; D], dp: f64, steps: usize) {
    set_baseline_simd_only(false);
    let wide = run::<T, D>(inner, fluid, dp, steps);
    set_baseline_simd_only(true);
    let base = run::<T, D>(inner, fluid, dp, steps);
    set_baseline_simd_only(false);
    let differing = wide.iter().zip(&base).filter(|(a, b)| a != b).count();
    assert_eq!(
        differing,
        0,
        "{differing} of {} particles differ between code paths",
        wide.len()
    );
}

// One test function: the switch is process-wide, so the cases must not run concurrently.
#[test]
fn vector_paths_are_bitwise_identical() {
    compare::<f32, 2>([0.4, 0.3], [0.1, 0.2], 0.01, 150);
    compare::<f64, 2>([0.4, 0.3], [0.1, 0.2], 0.01, 150);
    compare::<f32, 3>([0.2, 0.1, 0.2], [0.06, 0.1, 0.1], 0.01, 20);
}
