//! How far one run of the default case can be trusted, in f64 and in f32: the default case
//! (`WaveTank::default_case`, Wendland C4, laminar viscosity, Fourtakas 0.1, 8 periods) run
//! from its own start and from starts with every fluid particle moved by a uniform random
//! offset of at most `--jitter` m per coordinate (default 1e-7 m, about one f32 rounding of a
//! position), one run per seed. Each run prints the first-harmonic height over the target at
//! every gauge over the last 3 periods (the command's analysis); then, per precision, the
//! mean over the runs at each gauge, their standard deviation and the mean of all.
//! docs/speed_vs_error.md, "Rounding remainders, and the run's own noise".
//!
//! `cargo run --release --example precision_ensemble -- [--seeds N] [--jitter M] [--precision f64|f32|both]`
//! (3 seeds and both precisions by default: 8 runs of the default case.)

use sphwave::Real;
use sphwave::physics::{Fourtakas, Laminar};
use sphwave::solver::presets::WaveTankDefault2d;
use sphwave::tank::WaveTank;

#[path = "common/args.rs"]
mod args;

/// A uniform number in [-1, 1) from a 64-bit linear congruential state (Knuth's MMIX
/// constants), advanced in place.
fn uniform(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    2.0 * ((*state >> 11) as f64 / (1u64 << 53) as f64) - 1.0
}

/// The heights over the target at the gauges of one run of the default case in `T`, its
/// fluid moved by at most `jitter` m per coordinate with `seed` (`seed` 0: not moved).
fn run<T: Real>(seed: u64, jitter: f64) -> Vec<f64> {
    let mut scene = WaveTank::<2>::default_case()
        .build::<T>()
        .expect("the default case builds");
    if seed > 0 {
        let mut state = seed;
        let p = &mut scene.particles;
        for i in 0..p.len() {
            if p.kind[i].is_fluid() {
                for k in 0..2 {
                    let x = p.pos[i][k].to_f64_lossless() + jitter * uniform(&mut state);
                    p.pos[i][k] = T::lit(x);
                }
            }
        }
    }
    let mut s: WaveTankDefault2d<T> = scene
        .solver_builder()
        .expect("builder")
        .viscosity(Laminar::new(1e-6).expect("viscosity"))
        .diffusion(Fourtakas::new(0.1).expect("diffusion"))
        .cfl(0.2)
        .build()
        .expect("solver");
    let run = scene
        .run_regular(&mut s, 8.0, 3.0, 40.0)
        .expect("the default case runs");
    run.report.iter().map(|r| r.amp_ratio).collect()
}

fn main() {
    let args = args::Args::from_env();
    let seeds: u64 = args::or_exit(args.get("--seeds", 3));
    let jitter: f64 = args::or_exit(args.get("--jitter", 1e-7));
    let precisions: Vec<&str> = match args::or_exit(args.value("--precision")) {
        Some("f64") => vec!["f64"],
        Some("f32") => vec!["f32"],
        None => vec!["f64", "f32"],
        Some(other) => {
            eprintln!("--precision {other}: f64 or f32");
            std::process::exit(2)
        }
    };
    for t in precisions {
        let mut rows = Vec::new();
        for seed in 0..=seeds {
            let h = if t == "f32" {
                run::<f32>(seed, jitter)
            } else {
                run::<f64>(seed, jitter)
            };
            let mean = h.iter().sum::<f64>() / h.len() as f64;
            let list: Vec<String> = h.iter().map(|x| format!("{x:.4}")).collect();
            println!(
                "precision={t} seed={seed} jitter_m={jitter:e} ratios={} mean={mean:.4}",
                list.join(",")
            );
            rows.push(h);
        }
        let n = rows.len() as f64;
        let gauges = rows[0].len();
        let mean: Vec<f64> = (0..gauges)
            .map(|g| rows.iter().map(|r| r[g]).sum::<f64>() / n)
            .collect();
        let sd: Vec<f64> = (0..gauges)
            .map(|g| {
                let v = rows.iter().map(|r| (r[g] - mean[g]).powi(2)).sum::<f64>();
                (v / (n - 1.0).max(1.0)).sqrt()
            })
            .collect();
        let all = mean.iter().sum::<f64>() / gauges as f64;
        let f = |v: &[f64]| v.iter().map(|x| format!("{x:.4}")).collect::<Vec<_>>();
        println!(
            "precision={t} runs={} mean={} sd={} mean_of_all={all:.4}",
            rows.len(),
            f(&mean).join(","),
            f(&sd).join(",")
        );
    }
}
