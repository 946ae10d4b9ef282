//! The pair loop's run-time-selected vector code paths (AVX-512F, AVX2, baseline) compute
//! bitwise identical results: a short 2D dam break and a 3D box run on every path this CPU
//! can run (with the conservative and the corrected pressure gradient, with particle
//! shifting, whose sums run in lanes as well, and with mDBC walls, whose ghost sums do), and every particle's position, velocity and density (matched by id) must equal
//! the baseline path's as raw floats. The paths run and the ones this CPU lacks are printed
//! (`--nocapture`); on a CPU with the baseline path only the test compares nothing and says
//! so.

use sphwave::Real;
use sphwave::physics::{Artificial, Fourtakas, Tait};
use sphwave::scene::Tank;
use sphwave::solver::presets::DualSphysics;
use sphwave::solver::{
    BoundaryMethod, PressureGradient, Shifting, SimdPath, Slip, SolverBuilder, set_simd_path,
    simd_path,
};

/// The options a case adds to the dam break: particle shifting, mDBC walls.
#[derive(Clone, Copy, Default)]
struct Extra {
    shifting: bool,
    mdbc: bool,
}

fn run<T: Real, const D: usize>(
    inner: [f64; D],
    fluid: [f64; D],
    dp: f64,
    steps: usize,
    form: PressureGradient,
    extra: Extra,
) -> Vec<(u32, Vec<T>)> {
    let g = 9.81;
    let eos = Tait::water_coefsound(20.0, g, fluid[D - 1]).unwrap();
    let h = (D as f64).sqrt() * dp;
    let (p, dom) = Tank::<D>::new(inner, fluid, dp, 2.0 * h)
        .unwrap()
        .build::<T>(&eos, g)
        .unwrap();
    let mut grav = [0.0; D];
    grav[D - 1] = -g;
    let mut s = SolverBuilder::new(p, h, eos, dom)
        .gravity(grav)
        .viscosity(Artificial::new(0.05, 1.0).unwrap())
        .diffusion(Fourtakas::new(0.1).unwrap())
        .pressure_gradient(form);
    if extra.mdbc {
        s = s.boundary(BoundaryMethod::Mdbc(Slip::WallVelocity));
    }
    let mut s: DualSphysics<D, T> = if extra.shifting {
        s.shifting(Shifting::new(dp).unwrap())
    } else {
        s
    }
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

/// Runs the case on every available path; returns the paths compared with the baseline.
fn compare<T: Real, const D: usize>(
    inner: [f64; D],
    fluid: [f64; D],
    dp: f64,
    steps: usize,
    form: PressureGradient,
    extra: Extra,
) -> Vec<SimdPath> {
    set_simd_path(Some(SimdPath::Baseline)).unwrap();
    assert_eq!(simd_path(), SimdPath::Baseline);
    let base = run::<T, D>(inner, fluid, dp, steps, form, extra);
    let mut compared = Vec::new();
    for path in SimdPath::available() {
        if path == SimdPath::Baseline {
            continue;
        }
        set_simd_path(Some(path)).unwrap();
        assert_eq!(simd_path(), path);
        let out = run::<T, D>(inner, fluid, dp, steps, form, extra);
        let differing = out.iter().zip(&base).filter(|(a, b)| a != b).count();
        assert_eq!(
            differing,
            0,
            "{differing} of {} particles differ between the {} and baseline paths",
            out.len(),
            path.name()
        );
        compared.push(path);
    }
    set_simd_path(None).unwrap();
    compared
}

// One test function: the switch is process-wide, so the cases must not run concurrently.
#[test]
fn vector_paths_are_bitwise_identical() {
    let lacking: Vec<&str> = SimdPath::ALL
        .iter()
        .filter(|p| !p.is_available())
        .map(|p| p.name())
        .collect();
    let cons = PressureGradient::Conservative;
    let corr = PressureGradient::Corrected;
    let none = Extra::default();
    let shift = Extra {
        shifting: true,
        ..none
    };
    let mdbc = Extra { mdbc: true, ..none };
    for (case, compared) in [
        (
            "2D f32",
            compare::<f32, 2>([0.4, 0.3], [0.1, 0.2], 0.01, 150, cons, none),
        ),
        (
            "2D f32, mDBC",
            compare::<f32, 2>([0.4, 0.3], [0.1, 0.2], 0.01, 150, cons, mdbc),
        ),
        (
            "2D f64, mDBC",
            compare::<f64, 2>([0.4, 0.3], [0.1, 0.2], 0.01, 150, cons, mdbc),
        ),
        (
            "2D f64",
            compare::<f64, 2>([0.4, 0.3], [0.1, 0.2], 0.01, 150, cons, none),
        ),
        (
            "2D f64, corrected pressure gradient",
            compare::<f64, 2>([0.4, 0.3], [0.1, 0.2], 0.01, 150, corr, none),
        ),
        (
            "2D f64, shifting",
            compare::<f64, 2>([0.4, 0.3], [0.1, 0.2], 0.01, 150, cons, shift),
        ),
        (
            "3D f32, shifting",
            compare::<f32, 3>([0.2, 0.1, 0.2], [0.06, 0.1, 0.1], 0.01, 20, cons, shift),
        ),
        (
            "3D f32",
            compare::<f32, 3>([0.2, 0.1, 0.2], [0.06, 0.1, 0.1], 0.01, 20, cons, none),
        ),
        (
            "3D f32, corrected pressure gradient",
            compare::<f32, 3>([0.2, 0.1, 0.2], [0.06, 0.1, 0.1], 0.01, 20, corr, none),
        ),
    ] {
        let names: Vec<&str> = compared.iter().map(|p| p.name()).collect();
        println!(
            "{case}: baseline compared with [{}]; this CPU lacks [{}]",
            names.join(", "),
            lacking.join(", ")
        );
        if compared.is_empty() {
            println!("  (only the baseline path runs here: nothing to compare)");
        }
    }
    // A path the CPU lacks is refused, naming the setting.
    for p in SimdPath::ALL.iter().filter(|p| !p.is_available()) {
        let e = set_simd_path(Some(*p)).unwrap_err().to_string();
        assert!(e.contains("simd_path"), "{e}");
    }
}
