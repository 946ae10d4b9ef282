//! 2D dam break (Koshizuka & Oka geometry): a column a wide and 2a high released at the left
//! wall of a tank 4a long; prints the surge front against Martin & Moyce (1952) and Koshizuka &
//! Oka (1996), then runs past the impact on the far wall to T = 8.
//!
//! `cargo run --release --example dam_break -- [a_over_dp (default 20)] [--f32]`
//!
//! Output: CSV `T,Z_sim,Z_data,dataset,rel_err` at each data point with T <= 3, then a summary
//! line with particles, steps, wall time and particle-steps per second.

use sphwave::Real;
use sphwave::physics::{Artificial, Fourtakas, Tait};
use sphwave::reference::{KOSHIZUKA_OKA_1996, MARTIN_MOYCE_1952};
use sphwave::scene::Tank;
use sphwave::solver::SolverBuilder;
use sphwave::solver::presets::DualSphysics2d;

const A: f64 = 0.1;
const G: f64 = 9.81;

fn run<T: Real>(a_over_dp: f64) -> Result<(), Box<dyn std::error::Error>> {
    let dp = A / a_over_dp;
    let h = 2f64.sqrt() * dp; // coefh = 1.0 (DualSPHysics convention)
    let eos = Tait::water_coefsound(20.0, G, 2.0 * A)?;
    let (particles, domain) =
        Tank::<2>::new([4.0 * A, 3.0 * A], [A, 2.0 * A], dp, 2.0 * h)?.build::<T>(&eos, G)?;
    let n = particles.len();
    let mut s: DualSphysics2d<T> = SolverBuilder::new(particles, h, eos, domain)
        .gravity([0.0, -G])
        .viscosity(Artificial::new(0.1, 1.0)?)
        .diffusion(Fourtakas::new(0.1)?)
        .build()?;
    let tscale = (2.0 * G / A).sqrt();
    let mut front: Vec<(f64, f64)> = Vec::new();
    s.run_until(8.0 / tscale, 0.05 / tscale, |s| {
        let p = s.particles();
        let z = (0..p.len())
            .filter(|&i| p.kind[i].is_fluid())
            .map(|i| p.pos[i][0].to_f64_lossless())
            .fold(f64::MIN, f64::max)
            + 0.5 * dp;
        front.push((s.time() * tscale, z / A));
    })?;
    let interp = |t: f64| {
        let k = front
            .partition_point(|&(tt, _)| tt <= t)
            .clamp(1, front.len() - 1);
        let ((t0, z0), (t1, z1)) = (front[k - 1], front[k]);
        z0 + (z1 - z0) * (t - t0) / (t1 - t0)
    };
    println!("T,Z_sim,Z_data,dataset,rel_err");
    for (name, data) in [
        ("martin_moyce_1952", &MARTIN_MOYCE_1952[..]),
        ("koshizuka_oka_1996", &KOSHIZUKA_OKA_1996[..]),
    ] {
        for &(t, z) in data.iter().filter(|(t, _)| *t <= 3.0) {
            let zs = interp(t);
            println!("{t},{zs:.4},{z},{name},{:.4}", (zs - z) / z);
        }
    }
    let st = s.stats();
    println!(
        "# particles={n} steps={} wall_s={:.2} particle_steps_per_s={:.3e} T_end={:.2}",
        st.steps,
        st.wall_s,
        st.particle_steps_per_s(),
        s.time() * tscale
    );
    Ok(())
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let a_over_dp = args
        .iter()
        .skip(1)
        .find_map(|a| a.parse::<f64>().ok())
        .unwrap_or(20.0);
    let r = if args.iter().any(|a| a == "--f32") {
        run::<f32>(a_over_dp)
    } else {
        run::<f64>(a_over_dp)
    };
    if let Err(e) = r {
        eprintln!("dam_break: {e}");
        std::process::exit(1);
    }
}
