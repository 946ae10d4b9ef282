//! Particle shifting in the default wave tank (H 0.04 m, T 0.8 s, depth 0.3 m, dp 0.02 m,
//! coefh 1.3, coefsound 10, artificial viscosity 0.01, Fourtakas 0.1, Symplectic, mDBC with
//! the wall velocity, damping from 2 to 3 wavelengths), 8 periods, three runs: no shifting,
//! shifting with the `div r` scaling at the surface ([`SurfaceTreatment::Scaled`]), and with
//! the normal component removed near the surface ([`SurfaceTreatment::Tangential`]; Lind et
//! al. 2012, section 3.2; module docs of `sphwave::solver::shifting`).
//!
//! Measured: the first-harmonic height at each gauge over the last 3 periods (the default
//! case's analysis window), and the particle disorder at the end, over the fluid particles
//! whose kernel sum `S_a = sum_b V_b W_ab` (all particles, self included) exceeds 0.95 (the
//! interior; DualSPHysics's threshold for its interior pressure gradient): the rms of
//! `h |grad C_a|`, `grad C_a = sum_b V_b grad W_ab` (zero for an ordered, uniform
//! arrangement; the quantity shifting drives down, Lind et al. 2012), the standard deviation
//! of `S_a`, and the 1st percentile of the nearest-neighbour distance over dp (how close the
//! closest pairs come).
//!
//! Slow tier: three runs of about 15k steps of 2,984 particles; the unshifted one is shared
//! with `tank_decay` and `tank_relaxation` (`common::default_tank_c2`).

use sphwave::integrator::Symplectic;
use sphwave::kernel::{KernelContext, WendlandC2};
use sphwave::particles::Particles;
use sphwave::physics::{Artificial, Fourtakas};
use sphwave::solver::{Shifting, Solver, SurfaceTreatment};
use sphwave::tank::{HarmonicReport, WaveTank};

use crate::common::default_tank_c2::{self as shared, default_tank_c2};

type Tank2 = Solver<2, WendlandC2, Artificial, Symplectic, Fourtakas>;

/// Periods run; the last 3 are analysed (the default case's window).
const PERIODS: f64 = 8.0;

/// The heights over the target at the gauges, and the disorder of the interior fluid.
struct Outcome {
    rep: Vec<HarmonicReport>,
    /// rms of h |grad C|.
    grad_c: f64,
    /// Standard deviation of the kernel sum.
    sum_sd: f64,
    /// 1st percentile of the nearest-neighbour distance over dp.
    p01: f64,
    /// Interior particles measured.
    n: usize,
}

/// The run with `treatment` near the surface, or without shifting (`None`: the run shared
/// with `tank_decay` and `tank_relaxation`, `common::default_tank_c2`, the same scene and
/// solver to 8 periods).
fn run(treatment: Option<SurfaceTreatment>) -> Outcome {
    let Some(t) = treatment else {
        let shared = default_tank_c2();
        assert_eq!(shared::KEPT_AT, PERIODS);
        let rep = shared.report(PERIODS, 3.0);
        let d = disorder(&shared.particles_at_kept, shared.h, shared.dp);
        println!("no shifting (shared run): {} steps", shared.steps.0);
        return outcome(rep, d);
    };
    let tank = WaveTank::<2>::default_case();
    let period = tank.period();
    let mut scene = tank
        .duration(PERIODS * period + 1.0)
        .unwrap()
        .build()
        .unwrap();
    let mut s: Tank2 = scene
        .solver_builder()
        .unwrap()
        .viscosity(Artificial::new(0.01, 1.0).unwrap())
        .diffusion(Fourtakas::new(0.1).unwrap())
        .shifting(scene.shifting().unwrap().with_surface(t))
        .build()
        .unwrap();
    let rep = scene
        .run_regular(&mut s, PERIODS, 3.0, 40.0)
        .unwrap()
        .report;
    let d = disorder(s.particles(), scene.h, scene.dp);
    println!(
        "shifting {t:?}: {} steps, {:.1} s",
        s.stats().steps,
        s.stats().wall_s
    );
    outcome(rep, d)
}

/// `(rms h |grad C|, kernel-sum sd, 1st percentile of the nearest-neighbour distance over dp,
/// interior particles)` of the fluid, by brute force over all particles.
fn disorder(p: &Particles<f64, 2>, h: f64, dp: f64) -> (f64, f64, f64, usize) {
    let kernel = KernelContext::<f64, WendlandC2, 2>::new(h).unwrap();
    let rc = kernel.support_radius();
    let (mut g2, mut sums, mut nn) = (0.0, Vec::new(), Vec::new());
    for a in (0..p.len()).filter(|&a| p.kind[a].is_fluid()) {
        let (mut sum, mut g, mut dmin) = (0.0, [0.0f64; 2], f64::INFINITY);
        for b in 0..p.len() {
            let r = p.pos[a] - p.pos[b];
            let d = r.norm();
            if d >= rc {
                continue;
            }
            let v = p.mass[b] / p.rho[b];
            sum += v * kernel.w(d);
            if b != a {
                let f = v * kernel.grad_factor(d);
                g[0] += f * r[0];
                g[1] += f * r[1];
                dmin = dmin.min(d);
            }
        }
        if sum > 0.95 {
            g2 += h * h * (g[0] * g[0] + g[1] * g[1]);
            sums.push(sum);
            nn.push(dmin / dp);
        }
    }
    let n = sums.len();
    let grad_c = (g2 / n as f64).sqrt();
    let mean = sums.iter().sum::<f64>() / n as f64;
    let sum_sd = (sums.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n as f64).sqrt();
    nn.sort_by(f64::total_cmp);
    (grad_c, sum_sd, nn[n / 100], n)
}

fn outcome(rep: Vec<HarmonicReport>, (grad_c, sum_sd, p01, n): (f64, f64, f64, usize)) -> Outcome {
    println!(
        "  {n} interior particles: rms h|grad C| {grad_c:.4}, kernel-sum sd {sum_sd:.4}, \
         nearest neighbour 1st percentile {p01:.4} dp"
    );
    for r in &rep {
        println!(
            "  x/L {:.2}: amplitude ratio {:.4}, phase error {:+.3} rad",
            r.x_over_lambda, r.amp_ratio, r.phase_error
        );
    }
    Outcome {
        rep,
        grad_c,
        sum_sd,
        p01,
        n,
    }
}

#[test]
#[ignore = "slow: three 8-period runs of the default tank (run with --ignored)"]
fn tangential_shifting_keeps_the_wave_height() {
    let off = run(None);
    let scaled = run(Some(SurfaceTreatment::Scaled));
    let tangential = run(Some(SurfaceTreatment::Tangential));
    let mean = |o: &Outcome| o.rep.iter().map(|r| r.amp_ratio).sum::<f64>() / o.rep.len() as f64;
    for (name, o) in [
        ("off", &off),
        ("scaled", &scaled),
        ("tangential", &tangential),
    ] {
        println!(
            "{name}: mean height ratio over the gauges {:.4}; {} interior particles: rms h|grad C| \
             {:.4}, kernel-sum sd {:.4}, nearest-neighbour 1st percentile {:.4} dp",
            mean(o),
            o.n,
            o.grad_c,
            o.sum_sd,
            o.p01
        );
    }
    // Measured (heights at 0.5, 1, 1.25, 1.5, 1.75 wavelengths; disorder as in the module
    // docs):
    //   off        0.940 0.882 0.873 0.872 0.830, mean 0.879; grad C 0.0141, S sd 0.0051,
    //              nearest 0.863 dp
    //   scaled     0.912 0.822 0.773 0.747 0.742, mean 0.799; 0.0127, 0.0072, 0.794 dp
    //   tangential 0.933 0.874 0.872 0.860 0.833, mean 0.874; 0.0311, 0.0065, 0.851 dp
    // (with the shifting sums over the neighbour lists; with the earlier sums over the cell
    // grid, which differ at round-off, the tangential row read 0.932 0.873 0.872 0.860
    // 0.833, 0.0307, 0.0064, 0.857 dp, the scaled row the same to the digits shown)
    // The tangential treatment keeps the wave: its mean height over the gauges is 0.994 of
    // the unshifted run's (the requirement asserted: at least 0.99; gauge by gauge -1.4 % to
    // +0.4 %, -1.4 % at 1.5 wavelengths), where the scaled one loses 9 %.
    let keep = mean(&tangential) / mean(&off);
    assert!(keep >= 0.99, "tangential / unshifted mean height {keep:.4}");
    let at = |o: &Outcome, x: f64| {
        o.rep
            .iter()
            .find(|r| (r.x_over_lambda - x).abs() < 1e-9)
            .unwrap()
            .amp_ratio
    };
    // At 1.5 wavelengths 0.860 against 0.747: measured gain 0.113; asserted above 0.083 (a
    // margin of 0.03, the size of a gauge's scatter between runs of a 3-period window).
    let gain = at(&tangential, 1.5) - at(&scaled, 1.5);
    assert!(
        gain > 0.083,
        "tangential - scaled at 1.5 wavelengths {gain:.4}"
    );
    // Against the scaled treatment its particles are more orderly by two of the three
    // measures (kernel-sum spread 0.0065 against 0.0072, closest pairs 0.851 dp against 0.794
    // dp), and not against no shifting at all (0.0051, 0.863 dp), nor by |grad C|, whose
    // normal part it leaves alone near the surface (0.0311 against 0.0127 and 0.0141): stated
    // here, not claimed. Asserted: the two orderings measured, with no margin beyond the
    // measured gaps (10 % and 0.057 dp), since the runs are deterministic.
    assert!(
        tangential.sum_sd < scaled.sum_sd,
        "kernel-sum sd {:.4} vs {:.4}",
        tangential.sum_sd,
        scaled.sum_sd
    );
    assert!(
        tangential.p01 > scaled.p01,
        "closest pairs {:.4} vs {:.4} dp",
        tangential.p01,
        scaled.p01
    );
}

#[test]
fn surface_treatment_is_kept_by_the_other_options() {
    let s = Shifting::new(0.02)
        .unwrap()
        .with_surface(SurfaceTreatment::Tangential)
        .with_coefficient(3.0)
        .unwrap()
        .with_threshold(1.4)
        .unwrap()
        .with_max_shift(0.001)
        .unwrap();
    assert_eq!(s.surface(), SurfaceTreatment::Tangential);
    assert_eq!(
        Shifting::new(0.02).unwrap().surface(),
        SurfaceTreatment::Scaled
    );
}
