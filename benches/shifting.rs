//! The cost of particle shifting (Lind et al. 2012, in the DualSPHysics form) on a 2D dam break
//! of about 23k particles (20k fluid, dp = 3 mm): a full Symplectic step without and with
//! shifting, and the shifting pass alone (`dt = 0`: the sums are computed, nothing moves).
//! Throughput in particles (elements) per second: a full step's elements/s is particle-steps
//! per second, and the pass's share of a step is the ratio of the times.
//! `cargo bench --bench shifting`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sphwave::kernel::SmoothingLength;
use sphwave::physics::{Artificial, Tait};
use sphwave::scene::Tank;
use sphwave::solver::presets::DualSphysics2d;
use sphwave::solver::{Shifting, SolverBuilder};
use std::time::Duration;

fn dam_break(shifting: bool) -> DualSphysics2d {
    let (dp, g) = (0.003, 9.81);
    let h = SmoothingLength::CoefH(1.0).h(dp, 2).unwrap();
    let eos = Tait::water_coefsound(20.0, g, 0.3).unwrap();
    let (p, dom) = Tank::<2>::new([1.6, 0.8], [0.6, 0.3], dp, 2.0 * h)
        .unwrap()
        .build::<f64>(&eos, g)
        .unwrap();
    let b = SolverBuilder::new(p, h, eos, dom)
        .gravity([0.0, -g])
        .viscosity(Artificial::new(0.01, 1.0).unwrap());
    let mut s: DualSphysics2d = if shifting {
        b.shifting(Shifting::new(dp).unwrap())
    } else {
        b
    }
    .build()
    .unwrap();
    // Past the first steps (the first builds the neighbour lists).
    for _ in 0..20 {
        s.step().unwrap();
    }
    s
}

fn shifting_cost(c: &mut Criterion) {
    let mut off = dam_break(false);
    let mut on = dam_break(true);
    let n = on.particles().len() as u64;
    let mut group = c.benchmark_group("shifting_dambreak2d");
    group.throughput(Throughput::Elements(n));
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(5));
    group.warm_up_time(Duration::from_millis(500));
    group.bench_function("step_without_shifting", |b| b.iter(|| off.step().unwrap()));
    group.bench_function("step_with_shifting", |b| b.iter(|| on.step().unwrap()));
    group.bench_function("shifting_pass", |b| b.iter(|| on.apply_shifting(0.0)));
    group.finish();
}

criterion_group!(benches, shifting_cost);
criterion_main!(benches);
