//! A run split over ranks (`Solver::distribute`, ranks as threads through `ThreadComm`)
//! against the same run in one process: the particles' positions, velocities and densities
//! at the end are bitwise identical for 1, 2 and 3 ranks (DBC dam break with large
//! migrations between slabs; the default wave tank with mDBC, the moving paddle and the
//! damping zone; the corrected pressure gradient; Verlet; f32; relaxation zones generating
//! and absorbing), and a blow-up stops every rank with the same diagnostic; the statistics
//! summed over the ranks are the single process's counts; each rank's halo fits its walls.

use sphwave::Real;
use sphwave::distributed::ThreadComm;
use sphwave::integrator::{Integrator, Verlet};
use sphwave::kernel::{Kernel, SmoothingLength, WendlandC2};
use sphwave::particles::Particles;
use sphwave::physics::{Artificial, DensityDiffusion, Fourtakas, Tait, Viscosity};
use sphwave::scene::Tank;
use sphwave::solver::{
    PressureGradient, RunStats, Shifting, SimulationError, Solver, SolverBuilder, SurfaceTreatment,
};
use sphwave::tank::{Absorber, AwasSettings, RelaxationGeneration, TankScene, WaveTank};

/// The particles of `make()` run to `t_end` on `ranks` ranks (`None`: in one process, not
/// distributed), gathered in id order; the step count; the slab rebalances; the statistics
/// over the ranks (`Solver::stats_total`), checked to be the same on every rank.
fn run_stats<const D: usize, K, V, I, F, T>(
    ranks: Option<usize>,
    make: &(dyn Fn() -> Solver<D, K, V, I, F, T> + Sync),
    t_end: f64,
) -> Result<(Particles<T, D>, u64, u64, RunStats), SimulationError>
where
    K: Kernel,
    V: Viscosity,
    I: Integrator,
    F: DensityDiffusion,
    T: Real,
{
    let Some(n) = ranks else {
        let mut s = make();
        s.run_until(t_end, t_end, |_| {})?;
        assert_eq!(s.stats_total(), *s.stats());
        return Ok((
            s.gather_particles().unwrap(),
            s.stats().steps,
            0,
            *s.stats(),
        ));
    };
    let results = on_ranks(n, |comm| {
        let mut s = make();
        s.distribute(Box::new(comm)).unwrap();
        let r = s.run_until(t_end, t_end, |_| {});
        let total = s.stats_total();
        (
            r,
            s.gather_particles(),
            s.stats().steps,
            s.slab().unwrap(),
            total,
        )
    });
    let mut out = None;
    let first = results[0].4;
    for (r, p, steps, slab, total) in results {
        r?;
        println!("  {n} ranks: {slab:?}");
        assert_eq!(total, first, "{n} ranks: stats_total differs between ranks");
        if let Some(p) = p {
            out = Some((p, steps, slab.rebalances, total));
        }
    }
    Ok(out.expect("rank 0 gathers the particles"))
}

/// [`run_stats`] without the statistics.
fn run<const D: usize, K, V, I, F, T>(
    ranks: Option<usize>,
    make: &(dyn Fn() -> Solver<D, K, V, I, F, T> + Sync),
    t_end: f64,
) -> Result<(Particles<T, D>, u64, u64), SimulationError>
where
    K: Kernel,
    V: Viscosity,
    I: Integrator,
    F: DensityDiffusion,
    T: Real,
{
    run_stats(ranks, make, t_end).map(|(p, s, r, _)| (p, s, r))
}

/// `f(comm)` on `n` ranks, each on its own thread with its own one-thread rayon pool (a rank
/// waiting for the others then holds no worker another rank needs); the results in rank
/// order.
fn on_ranks<R: Send>(n: usize, f: impl Fn(ThreadComm) -> R + Sync) -> Vec<R> {
    let f = &f;
    std::thread::scope(|scope| {
        let handles: Vec<_> = ThreadComm::group(n)
            .into_iter()
            .map(|comm| {
                scope.spawn(move || {
                    let pool = rayon::ThreadPoolBuilder::new()
                        .num_threads(1)
                        .build()
                        .unwrap();
                    pool.install(|| f(comm))
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    })
}

fn bits<T: Real, const D: usize>(p: &Particles<T, D>) -> Vec<u64> {
    let mut v = Vec::new();
    for i in 0..p.len() {
        v.push(u64::from(p.id[i]));
        v.extend(p.pos[i].iter().map(|x| x.to_f64_lossless().to_bits()));
        v.extend(p.vel[i].iter().map(|x| x.to_f64_lossless().to_bits()));
        v.push(p.rho[i].to_f64_lossless().to_bits());
    }
    v
}

/// Asserts that 1, 2 and 3 ranks give the single process's particles bit for bit; returns
/// the slab rebalances of the 2- and 3-rank runs.
fn assert_split_runs_match<const D: usize, K, V, I, F, T>(
    name: &str,
    make: &(dyn Fn() -> Solver<D, K, V, I, F, T> + Sync),
    t_end: f64,
) -> [u64; 2]
where
    K: Kernel,
    V: Viscosity,
    I: Integrator,
    F: DensityDiffusion,
    T: Real,
{
    let (whole, steps, _, stats) = run_stats(None, make, t_end).unwrap();
    let reference = bits(&whole);
    let mut rebalances = [0; 2];
    for ranks in 1..=3 {
        let (p, s, r, total) = run_stats(Some(ranks), make, t_end).unwrap();
        if ranks > 1 {
            rebalances[ranks - 2] = r;
        }
        // The run's statistics over the ranks: the single process's counts exactly.
        let counts = |s: &RunStats| {
            (
                s.steps,
                s.particle_steps,
                s.pair_interactions,
                s.interaction_passes,
                s.neighbour_builds,
                s.dt_min.to_bits(),
                s.dt_max.to_bits(),
            )
        };
        assert_eq!(
            counts(&total),
            counts(&stats),
            "{name}, {ranks} ranks: statistics over the ranks"
        );
        assert_eq!(
            p.len(),
            whole.len(),
            "{name}, {ranks} ranks: particle count"
        );
        assert_eq!(s, steps, "{name}, {ranks} ranks: steps");
        assert!(
            bits(&p) == reference,
            "{name}, {ranks} ranks: particles differ from the single process's"
        );
    }
    println!("{name}: {steps} steps, 1-3 ranks bitwise identical to one process");
    rebalances
}

/// The Koshizuka & Oka dam break at a/dp = 20 (DBC walls), with `pg` pressure gradient.
fn dam_break<I: Integrator + Default, T: Real>(
    pg: PressureGradient,
) -> Solver<2, WendlandC2, Artificial, I, Fourtakas, T> {
    let (a, g) = (0.1, 9.81);
    let dp = a / 20.0;
    let h = SmoothingLength::CoefH(1.0).h(dp, 2).unwrap();
    let eos = Tait::water_coefsound(20.0, g, 2.0 * a).unwrap();
    let (particles, domain) = Tank::<2>::new([4.0 * a, 3.0 * a], [a, 2.0 * a], dp, 2.0 * h)
        .unwrap()
        .build::<T>(&eos, g)
        .unwrap();
    SolverBuilder::new(particles, h, eos, domain)
        .gravity([0.0, -g])
        .viscosity(Artificial::new(0.1, 1.0).unwrap())
        .diffusion(Fourtakas::new(0.1).unwrap())
        .integrator(I::default())
        .pressure_gradient(pg)
        .build()
        .unwrap()
}

#[test]
fn dam_break_split_over_ranks_is_bitwise_the_single_process_run() {
    // 0.25 s: the surge crosses the tank, so particles migrate across every slab bound, and
    // the slabs, balanced on the column at rest, are rebalanced as it spreads.
    let rebalances = assert_split_runs_match(
        "dam break, Symplectic, f64",
        &|| dam_break::<sphwave::integrator::Symplectic, f64>(PressureGradient::Conservative),
        0.25,
    );
    assert!(
        rebalances.iter().all(|&r| r >= 1),
        "rebalances {rebalances:?}"
    );
    let _ = assert_split_runs_match(
        "dam break, Verlet, f32",
        &|| dam_break::<Verlet, f32>(PressureGradient::Conservative),
        0.15,
    );
    let _ = assert_split_runs_match(
        "dam break, corrected pressure gradient",
        &|| dam_break::<sphwave::integrator::Symplectic, f64>(PressureGradient::Corrected),
        0.1,
    );
}

/// The default wave tank (mDBC with the wall velocity, piston paddle, damping zone) for 1 s
/// of paddle signal, with DualSPHysics's numerics (alpha 0.01), and its solver.
fn default_tank() -> (TankScene<f64, 2>, sphwave::solver::presets::DualSphysics2d) {
    shifted_tank(None)
}

/// [`default_tank`] with particle shifting `shifting` (none: without).
fn shifted_tank(
    shifting: Option<Shifting>,
) -> (TankScene<f64, 2>, sphwave::solver::presets::DualSphysics2d) {
    let mut scene = WaveTank::<2>::default_case()
        .duration(1.0)
        .unwrap()
        .build::<f64>()
        .unwrap();
    let mut b = scene
        .solver_builder()
        .unwrap()
        .viscosity(Artificial::new(0.01, 1.0).unwrap())
        .diffusion(Fourtakas::new(0.1).unwrap());
    if let Some(sh) = shifting {
        b = b.shifting(sh);
    }
    (scene, b.build().unwrap())
}

#[test]
fn a_shifted_tank_split_over_ranks_is_bitwise_the_single_process_run() {
    // Both surface treatments: the tangential one reads its neighbours' surface normals in a
    // second pass, which a split run refreshes in between.
    for surface in [SurfaceTreatment::Scaled, SurfaceTreatment::Tangential] {
        let sh = Shifting::new(0.02).unwrap().with_surface(surface);
        let _ = assert_split_runs_match(
            &format!("default tank, shifting {surface:?}"),
            &|| shifted_tank(Some(sh)).1,
            0.3,
        );
    }
}

#[test]
fn wave_tank_with_mdbc_and_a_paddle_split_over_ranks_is_bitwise_the_single_process_run() {
    let _ = assert_split_runs_match("default tank, mDBC", &|| default_tank().1, 0.4);
}

#[test]
fn a_blow_up_stops_every_rank_at_the_single_process_step_with_one_diagnostic() {
    // A density band the surge leaves within a fraction of a second.
    let make = || {
        let (a, g) = (0.1, 9.81);
        let dp = a / 20.0;
        let h = SmoothingLength::CoefH(1.0).h(dp, 2).unwrap();
        let eos = Tait::water_coefsound(20.0, g, 2.0 * a).unwrap();
        let (particles, domain) = Tank::<2>::new([4.0 * a, 3.0 * a], [a, 2.0 * a], dp, 2.0 * h)
            .unwrap()
            .build::<f64>(&eos, g)
            .unwrap();
        let s: sphwave::solver::presets::DualSphysics2d =
            SolverBuilder::new(particles, h, eos, domain)
                .gravity([0.0, -g])
                .viscosity(Artificial::new(0.1, 1.0).unwrap())
                .diffusion(Fourtakas::new(0.1).unwrap())
                .density_band(990.0, 1004.0)
                .build()
                .unwrap();
        s
    };
    let single = run(None, &make, 0.5).unwrap_err();
    let SimulationError::BlowUp { step, time, .. } = single else {
        panic!("expected a blow-up, got {single}");
    };
    println!("one process: {single}");
    let errors = on_ranks(3, |comm| {
        let mut s = make();
        s.distribute(Box::new(comm)).unwrap();
        let e = s.run_until(0.5, 0.5, |_| {}).unwrap_err();
        let SimulationError::BlowUp {
            step: k, time: t, ..
        } = e
        else {
            panic!("expected a blow-up, got {e}");
        };
        assert_eq!((k, t), (step, time), "the single process's step and time");
        e.to_string()
    });
    println!("3 ranks: {}", errors[0]);
    assert!(
        errors.iter().all(|e| *e == errors[0]),
        "one diagnostic: {errors:?}"
    );
}

#[test]
fn a_3d_dam_break_split_over_ranks_is_bitwise_the_single_process_run() {
    // A 0.1 x 0.1 x 0.2 m column in a 0.4 x 0.1 x 0.3 m tank, dp = 0.02 m, DBC walls.
    let make = || {
        let (g, dp) = (9.81, 0.02);
        let h = SmoothingLength::CoefH(1.0).h(dp, 3).unwrap();
        let eos = Tait::water_coefsound(20.0, g, 0.2).unwrap();
        let (particles, domain) = Tank::<3>::new([0.4, 0.1, 0.3], [0.1, 0.1, 0.2], dp, 2.0 * h)
            .unwrap()
            .build::<f64>(&eos, g)
            .unwrap();
        let s: sphwave::solver::presets::DualSphysics3d =
            SolverBuilder::new(particles, h, eos, domain)
                .gravity([0.0, 0.0, -g])
                .viscosity(Artificial::new(0.1, 1.0).unwrap())
                .diffusion(Fourtakas::new(0.1).unwrap())
                .build()
                .unwrap();
        s
    };
    let _ = assert_split_runs_match("3D dam break", &make, 0.2);
}

/// The default tank's gauge records to 0.6 s (sampled every 0.02 s), on `ranks` ranks
/// (`None`: one process), as bits.
fn tank_gauges(ranks: Option<usize>) -> Vec<Vec<u64>> {
    let run = |comm: Option<ThreadComm>| {
        let (scene, mut s) = default_tank();
        if let Some(c) = comm {
            s.distribute(Box::new(c)).unwrap();
        }
        let mut rec = scene.gauge_recorder(0.02).unwrap();
        s.run_until(0.6, rec.interval(), |s| rec.sample(s)).unwrap();
        (0..rec.labels().len())
            .map(|i| rec.column(i).unwrap().iter().map(|v| v.to_bits()).collect())
            .collect::<Vec<Vec<u64>>>()
    };
    match ranks {
        None => run(None),
        Some(n) => {
            let all = on_ranks(n, |c| run(Some(c)));
            assert!(
                all.iter().all(|r| *r == all[0]),
                "every rank records the same"
            );
            all.into_iter().next().unwrap()
        }
    }
}

#[test]
fn gauges_of_a_split_tank_are_bitwise_the_single_process_records() {
    let whole = tank_gauges(None);
    // Five surface gauges, 31 samples, every one measured (finite).
    assert!(whole.len() >= 5 && whole[0].len() == 31);
    assert!(
        whole
            .iter()
            .flatten()
            .all(|&b| f64::from_bits(b).is_finite())
    );
    for ranks in 2..=3 {
        let split = tank_gauges(Some(ranks));
        assert!(
            split == whole,
            "{ranks} ranks: the gauge records differ from the single process's"
        );
    }
}

#[test]
fn active_absorption_split_over_ranks_is_bitwise_the_single_process_run() {
    // A regular wave against a reflecting end wall with AWAS from t = 0: the paddle's
    // correction comes from the elevation at its face, measured by the rank that holds it.
    let make = || {
        let settings = AwasSettings::new().with_start(Some(0.0)).unwrap();
        let mut scene = WaveTank::<2>::regular(0.04, 0.8)
            .unwrap()
            .depth(0.3)
            .unwrap()
            .dp(0.02)
            .unwrap()
            .absorber(Absorber::Wall { end: 1.5 })
            .unwrap()
            .awas(Some(settings))
            .build::<f64>()
            .unwrap();
        let s: sphwave::solver::presets::DualSphysics2d = scene
            .solver_builder()
            .unwrap()
            .viscosity(Artificial::new(0.01, 1.0).unwrap())
            .diffusion(Fourtakas::new(0.1).unwrap())
            .build()
            .unwrap();
        s
    };
    let _ = assert_split_runs_match("AWAS tank", &make, 0.4);
    // Every rank holds the same absorption state as the single process (the paddle's rank
    // measures and shares the elevation).
    let state = |s: &sphwave::solver::presets::DualSphysics2d| {
        let (_, st) = s.awas().unwrap();
        (st.offset.to_bits(), st.speed.to_bits(), st.misses)
    };
    let mut one = make();
    one.run_until(0.4, 0.4, |_| {}).unwrap();
    let expect = state(&one);
    assert_ne!(expect.0, 0f64.to_bits(), "the paddle was corrected");
    let states = on_ranks(3, |comm| {
        let mut s = make();
        s.distribute(Box::new(comm)).unwrap();
        s.run_until(0.4, 0.4, |_| {}).unwrap();
        state(&s)
    });
    assert!(
        states.iter().all(|&st| st == expect),
        "{states:?} vs {expect:?}"
    );
}

#[test]
fn ranks_with_empty_slabs_keep_the_single_process_run() {
    // 32 ranks for the dam break's 28 cell columns: some slabs hold no particle (their
    // ranks must not make every rank re-sort at every step, which would change the lists'
    // order); 0.03 s, about 600 steps.
    let make = || dam_break::<sphwave::integrator::Symplectic, f64>(PressureGradient::Conservative);
    let (whole, steps, _) = run(None, &make, 0.03).unwrap();
    let (split, s, _) = run(Some(32), &make, 0.03).unwrap();
    assert_eq!(s, steps);
    assert!(
        bits(&split) == bits(&whole),
        "32 ranks: particles differ from one process's"
    );
}

#[test]
fn only_the_slabs_with_walls_across_x_carry_the_wide_mdbc_halo() {
    // The default tank on 3 ranks: the paddle's slab (rank 0) and the far wall's (rank 2)
    // need the columns out to their walls' mDBC ghost nodes; the middle slab, whose only wall
    // is the bed (ghost nodes straight above), needs the search's column and one more.
    // Measured: halos [4, 2, 3] columns and copies [304, 304, 228]; with the paddle's 4
    // columns on every rank (as before) the middle rank held 627 copies.
    let slabs = on_ranks(3, |comm| {
        let (_, mut s) = default_tank();
        s.distribute(Box::new(comm)).unwrap();
        s.slab().unwrap()
    });
    let search = 1; // 2D: cells one search radius wide
    let halos: Vec<usize> = slabs.iter().map(|s| s.halo_columns).collect();
    println!(
        "halos {halos:?}, copies {:?}",
        slabs.iter().map(|s| s.copies).collect::<Vec<_>>()
    );
    assert_eq!(halos[1], search + 1, "{slabs:?}");
    assert!(halos[0] > halos[1], "{slabs:?}");
}

#[test]
fn relaxation_zones_split_over_ranks_are_bitwise_the_single_process_run() {
    // Waves generated by a relaxation zone at the paddle end (the paddle at rest) and
    // absorbed by one at the far end, the zones in different slabs.
    let make = || {
        let mut scene = crate::tank_relaxation::tank()
            .absorber(Absorber::Relaxation {
                start: 2.0,
                end: 3.0,
                rate: sphwave::solver::RelaxationZone::DEFAULT_ABSORBING_RATE,
            })
            .unwrap()
            .relaxation_generation(Some(RelaxationGeneration::default()))
            .unwrap()
            .duration(1.0)
            .unwrap()
            .build::<f64>()
            .unwrap();
        assert_eq!(scene.relaxation.len(), 2);
        let s: Solver<2, WendlandC2, Artificial, sphwave::integrator::Symplectic, Fourtakas> =
            scene
                .solver_builder()
                .unwrap()
                .viscosity(Artificial::new(0.01, 1.0).unwrap())
                .diffusion(Fourtakas::new(0.1).unwrap())
                .build()
                .unwrap();
        s
    };
    assert_split_runs_match("relaxation zones", &make, 0.4);
}
