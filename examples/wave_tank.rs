//! A first 2D regular-wave tank: piston wavemaker (Biesel first order with a ramp), damping
//! zone over the last wavelength, free-surface gauges; prints the first-harmonic amplitude and
//! phase at each gauge against the Airy target over the last whole periods.
//!
//! `cargo run --release --example wave_tank -- [--dp 0.02] [--period 1.0] [--height 0.04]
//!  [--depth 0.3] [--periods 8] [--coefsound 15]`
//!
//! Groundwork for the wave-tank issue: DBC walls, artificial viscosity 0.01, Fourtakas 0.1,
//! Symplectic, coefh 1.0 (DualSPHysics convention).

use sphwave::kernel::{Kernel, WendlandC2};
use sphwave::neighbours::CellList;
use sphwave::particles::ParticleKind;
use sphwave::physics::{Artificial, Fourtakas, Tait};
use sphwave::probe::SurfaceGauge;
use sphwave::scene::Tank;
use sphwave::solver::presets::DualSphysics2d;
use sphwave::solver::{DampingZone, SeriesTranslation, SolverBuilder};
use sphwave::spectral::analysis::{Window, analyse, whole_periods};
use sphwave::wave::dispersion::LinearWave;
use sphwave::wave::paddle::{PaddleConfig, PaddleKind, PaddleOrder};

fn arg(args: &[String], name: &str, default: f64) -> f64 {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let (dp, period, height) = (
        arg(&args, "--dp", 0.02),
        arg(&args, "--period", 1.0),
        arg(&args, "--height", 0.04),
    );
    let (depth, periods, coefsound) = (
        arg(&args, "--depth", 0.3),
        arg(&args, "--periods", 8.0),
        arg(&args, "--coefsound", 15.0),
    );
    let g = 9.81;
    let wave = LinearWave::from_period(period, depth, g)?;
    let lambda = wave.wavelength();
    let length = 2.5 * lambda;
    let h = 2f64.sqrt() * dp;
    let eos = Tait::from_coefsound(coefsound, g, depth, 1000.0, 7.0)?;
    let (mut p, dom) = Tank::<2>::new(
        [length, 2.0 * depth],
        [length, depth],
        dp,
        WendlandC2::SUPPORT * h,
    )?
    .headroom(depth)?
    .build::<f64>(&eos, g)?;
    for i in 0..p.len() {
        if p.kind[i] == ParticleKind::FixedBoundary && p.pos[i][0] < 0.0 {
            p.kind[i] = ParticleKind::MovingBoundary;
            p.motion[i] = 0;
        }
    }
    let t_end = periods * period;
    let dt_s = period / 200.0;
    let times: Vec<f64> = (0..=((t_end / dt_s).ceil() as usize))
        .map(|i| i as f64 * dt_s)
        .collect();
    let paddle = PaddleConfig::new(PaddleKind::Piston, depth, 0.0, 0.0)?.with_ramp(2.0 * period)?;
    let stroke = paddle.regular_signal(height, period, 0.0, PaddleOrder::First, &times)?;
    let n = p.len();
    let mut s: DualSphysics2d = SolverBuilder::new(p, h, eos, dom)
        .gravity([0.0, -g])
        .viscosity(Artificial::new(0.01, 1.0)?)
        .diffusion(Fourtakas::new(0.1)?)
        .motion(Box::new(SeriesTranslation::new(stroke, 0)?))
        .damping(DampingZone::new(length - lambda, length, 10.0)?)
        .build()?;
    let gauges_x = [0.5 * lambda, 1.0 * lambda];
    let gauges: Vec<SurfaceGauge<2>> = gauges_x
        .iter()
        .map(|&x| SurfaceGauge::new([x, 0.0], 0.0, 2.0 * depth, 0.5 * dp, 0.4))
        .collect::<Result<_, _>>()?;
    let dt_out = period / 20.0;
    let mut records = vec![Vec::new(); gauges.len()];
    s.run_until(t_end, dt_out, |s| {
        let p = s.particles();
        if let Ok(cells) = CellList::around(&p.pos, s.kernel().support_radius()) {
            for (g, r) in gauges.iter().zip(records.iter_mut()) {
                r.push(g.measure(p, s.kernel(), &cells).unwrap_or(f64::NAN) - depth);
            }
        }
    })?;
    let st = s.stats();
    println!(
        "# particles={n} steps={} wall_s={:.1} particle_steps_per_s={:.3e} lambda={lambda:.3} kh={:.3} H/dp={:.1}",
        st.steps,
        st.wall_s,
        st.particle_steps_per_s(),
        wave.kh(),
        height / dp
    );
    println!("x_over_lambda,amp_ratio,phase_rad");
    for (x, r) in gauges_x.iter().zip(&records) {
        // The last 3 whole periods.
        let m = whole_periods((3.0 * period / dt_out).round() as usize, dt_out, period)?;
        let start = r.len() - m;
        let an = analyse(
            &r[start..],
            dt_out,
            start as f64 * dt_out,
            Window::Rectangular,
        )?;
        if let Some(k) = an.bin_of(1.0 / period) {
            println!(
                "{:.2},{:.4},{:.4}",
                x / lambda,
                an.amplitudes()[k] / (0.5 * height),
                an.phases()[k]
            );
        }
    }
    Ok(())
}
