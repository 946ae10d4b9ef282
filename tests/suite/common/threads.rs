//! Runs and states for the tests that compare thread counts.

use sphwave::particles::Particles;

/// Runs `f` in a rayon pool of `n` threads.
pub fn with_threads<R: Send>(n: usize, f: impl FnOnce() -> R + Send) -> R {
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .unwrap()
        .install(f)
}

/// Every particle's `(id, position, velocity, density)`, sorted by id (the solver re-sorts
/// the particles, so two runs compare by id).
pub fn state_2d(p: &Particles<f64, 2>) -> Vec<(u32, [f64; 2], [f64; 2], f64)> {
    let mut v: Vec<_> = (0..p.len())
        .map(|i| {
            (
                p.id[i],
                [p.pos[i][0], p.pos[i][1]],
                [p.vel[i][0], p.vel[i][1]],
                p.rho[i],
            )
        })
        .collect();
    v.sort_by_key(|s| s.0);
    v
}
