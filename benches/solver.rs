//! Solver throughput: cell-grid rebuild, Verlet neighbour-list build, one interaction pass
//! (on kept lists) and a full Symplectic step, for a still-water tank in 2D and a dam break in
//! 3D, f32 and f64. Throughput in particles (elements) per second: a full step's elements/s
//! is particle-steps per second.
//! `cargo bench --bench solver`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sphwave::Real;
use sphwave::neighbours::{Axis, BoundaryNeighbours, CellList, NeighbourList};
use sphwave::physics::{Artificial, Fourtakas, Tait};
use sphwave::scene::Tank;
use sphwave::solver::SolverBuilder;
use sphwave::solver::presets::DualSphysics;
use std::hint::black_box;
use std::time::Duration;

fn solver<T: Real, const D: usize>(
    inner: [f64; D],
    fluid: [f64; D],
    dp: f64,
) -> DualSphysics<D, T> {
    let g = 9.81;
    let eos = Tait::water_coefsound(20.0, g, fluid[D - 1]).unwrap();
    let h = (D as f64).sqrt() * dp;
    let (p, dom) = Tank::<D>::new(inner, fluid, dp, 2.0 * h)
        .unwrap()
        .build::<T>(&eos, g)
        .unwrap();
    let mut grav = [0.0; D];
    grav[D - 1] = -g;
    SolverBuilder::new(p, h, eos, dom)
        .gravity(grav)
        .viscosity(Artificial::new(0.01, 1.0).unwrap())
        .diffusion(Fourtakas::new(0.1).unwrap())
        .build()
        .unwrap()
}

fn bench_case<T: Real, const D: usize>(
    c: &mut Criterion,
    name: &str,
    inner: [f64; D],
    fluid: [f64; D],
    dp: f64,
) {
    let mut s = solver::<T, D>(inner, fluid, dp);
    s.step().unwrap();
    let n = s.particles().len() as u64;
    let mut group = c.benchmark_group(name);
    group.throughput(Throughput::Elements(n));
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(3));
    group.warm_up_time(Duration::from_millis(500));
    let h = s.kernel().support_radius();
    let pos = s.particles().pos.clone();
    let mut cells = CellList::<T, D>::around(&pos, h).unwrap();
    group.bench_function("neighbour_rebuild", |b| {
        b.iter(|| {
            cells.build(black_box(&pos));
        })
    });
    let rc = s.kernel().support_radius();
    let rl = rc * T::lit(1.0 + sphwave::solver::DEFAULT_SKIN);
    let mut lcells = CellList::<T, D>::around(&pos, rl).unwrap();
    lcells.build(&pos);
    let axes: [Axis<T>; D] = *lcells.axes();
    let mut list = NeighbourList::new(rc, rl, &axes);
    let kind = s.particles().kind.clone();
    group.bench_function("neighbour_list_build", |b| {
        b.iter(|| {
            list.build(
                &lcells,
                black_box(&pos),
                &kind,
                BoundaryNeighbours::FluidOnly,
            );
        })
    });
    group.bench_function("interaction_pass", |b| {
        b.iter(|| s.evaluate_rates().unwrap())
    });
    group.bench_function("full_step", |b| b.iter(|| s.step().unwrap()));
    group.finish();
}

fn solver_benches(c: &mut Criterion) {
    bench_case::<f32, 2>(c, "tank2d_f32", [1.5, 0.4], [1.5, 0.3], 0.01);
    bench_case::<f64, 2>(c, "tank2d_f64", [1.5, 0.4], [1.5, 0.3], 0.01);
    bench_case::<f32, 3>(c, "dambreak3d_f32", [0.6, 0.2, 0.3], [0.2, 0.2, 0.2], 0.01);
    bench_case::<f64, 3>(c, "dambreak3d_f64", [0.6, 0.2, 0.3], [0.2, 0.2, 0.2], 0.01);
}

criterion_group!(benches, solver_benches);
criterion_main!(benches);
