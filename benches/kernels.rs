//! Kernel evaluation throughput: W + grad W per second for each kernel, 2D/3D, f32/f64.
//! `cargo bench --bench kernels`; throughput is reported in elements (pair evaluations) per second.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use sphwave::Real;
use sphwave::dim::Vector;
use sphwave::kernel::{CubicSpline, Kernel, KernelContext, QuinticSpline, WendlandC2, WendlandC4};
use std::hint::black_box;

const N: usize = 4096;

fn separations<T: Real, const D: usize>(support: f64) -> Vec<Vector<T, D>> {
    let mut rng = Pcg64::seed_from_u64(1);
    (0..N)
        .map(|_| Vector::<T, D>::from_fn(|_, _| T::lit(rng.random_range(-0.6..0.6) * support)))
        .collect()
}

fn bench_one<T: Real, K: Kernel, const D: usize>(c: &mut Criterion, precision: &str) {
    let h = 0.01;
    let ctx = KernelContext::<T, K, D>::new(T::lit(h)).unwrap();
    let r = separations::<T, D>(K::SUPPORT * h);
    let mut group = c.benchmark_group(format!("kernel_w_grad/{}D/{precision}", D));
    group.throughput(Throughput::Elements(N as u64));
    group.bench_function(BenchmarkId::from_parameter(K::NAME), |b| {
        b.iter(|| {
            let mut w = T::zero();
            let mut g = Vector::<T, D>::zeros();
            for v in &r {
                let (wi, gi) = ctx.w_and_grad(black_box(v));
                w += wi;
                g += gi;
            }
            black_box((w, g))
        })
    });
    group.finish();
}

fn all<T: Real, const D: usize>(c: &mut Criterion, p: &str) {
    bench_one::<T, WendlandC2, D>(c, p);
    bench_one::<T, WendlandC4, D>(c, p);
    bench_one::<T, CubicSpline, D>(c, p);
    bench_one::<T, QuinticSpline, D>(c, p);
}

fn kernels(c: &mut Criterion) {
    all::<f32, 2>(c, "f32");
    all::<f64, 2>(c, "f64");
    all::<f32, 3>(c, "f32");
    all::<f64, 3>(c, "f64");
}

criterion_group!(benches, kernels);
criterion_main!(benches);
