//! The Verlet neighbour lists of the pair loop against brute force, while particles move: a
//! list that the displacement rule keeps must hold every pair within the support, on bounded
//! and periodic axes; the skin changes the results only by round-off; memory per particle.

use sphwave::dim::Vector;
use sphwave::kernel::SmoothingLength;
use sphwave::neighbours::Axis;
use sphwave::particles::{ParticleKind, Particles};
use sphwave::physics::{Artificial, Fourtakas, Tait};
use sphwave::scene::Tank;
use sphwave::solver::SolverBuilder;
use sphwave::solver::presets::DualSphysics;

const G: f64 = 9.81;

fn dam_break(skin: f64) -> DualSphysics<2> {
    let dp = 0.01;
    let h = SmoothingLength::CoefH(1.0).h(dp, 2).unwrap();
    let eos = Tait::water_coefsound(20.0, G, 0.2).unwrap();
    let (p, dom) = Tank::<2>::new([0.5, 0.3], [0.2, 0.2], dp, 2.0 * h)
        .unwrap()
        .build::<f64>(&eos, G)
        .unwrap();
    SolverBuilder::new(p, h, eos, dom)
        .gravity([0.0, -G])
        .viscosity(Artificial::new(0.1, 1.0).unwrap())
        .diffusion(Fourtakas::new(0.1).unwrap())
        .neighbour_skin(skin)
        .build()
        .unwrap()
}

/// Every pair the pair loop needs (within the support; a boundary particle needs only its
/// fluid neighbours) that the list of `a` lacks, by brute force on the minimum image.
fn missing<const D: usize>(s: &DualSphysics<D>, period: [f64; D]) -> usize {
    let p = s.particles();
    let list = s.neighbour_list();
    let rc = s.kernel().support_radius();
    let mut missing = 0;
    for a in 0..p.len() {
        let nb: Vec<usize> = list.neighbours(a).collect();
        for b in 0..p.len() {
            if b == a || (p.kind[a].is_boundary() && p.kind[b].is_boundary()) {
                continue;
            }
            let mut r2 = 0.0;
            for (k, &l) in period.iter().enumerate() {
                let mut d = p.pos[a][k] - p.pos[b][k];
                if l > 0.0 {
                    d -= l * (d / l).round();
                }
                r2 += d * d;
            }
            if r2 < rc * rc && !nb.contains(&b) {
                missing += 1;
            }
        }
    }
    missing
}

#[test]
fn dam_break_lists_hold_every_pair_within_the_support() {
    let mut s = dam_break(0.1);
    let mut checked = 0;
    for _ in 0..1500 {
        s.step().unwrap();
        // The list the next evaluation will use: the current one unless it is due a rebuild.
        if !s.neighbour_list().needs_rebuild(&s.particles().pos) {
            assert_eq!(missing(&s, [0.0; 2]), 0, "at t = {}", s.time());
            checked += 1;
        }
    }
    let builds = s.stats().neighbour_builds;
    println!(
        "dam break: {checked} of 1500 steps checked, {builds} list builds, t = {:.3} s",
        s.time()
    );
    // The test must exercise rebuilds: the column collapses (front ~1 m/s by the end), the
    // half skin is 0.0014 m.
    assert!(builds > 20, "only {builds} builds");
    assert!(checked > 1000, "only {checked} steps checked");
}

#[test]
fn periodic_lists_take_the_minimum_image() {
    // A periodic box of fluid with a shear flow u = U sin(2 pi y / L): particles cross the
    // periodic edges along x, and pairs across both edges are found on the minimum image.
    let (n, dp) = (24usize, 0.01);
    let len = n as f64 * dp;
    let mut p = Particles::<f64, 2>::new();
    for j in 0..n {
        for i in 0..n {
            let x = Vector::<f64, 2>::new((i as f64 + 0.5) * dp, (j as f64 + 0.5) * dp);
            let u = 0.5 * (2.0 * std::f64::consts::PI * x[1] / len).sin();
            let v = Vector::<f64, 2>::new(u, 0.0);
            p.push(ParticleKind::Fluid, x, v, 1000.0, 1000.0 * dp * dp);
        }
    }
    let dom = [Axis::Periodic { lo: 0.0, hi: len }; 2];
    let h = SmoothingLength::CoefH(1.0).h(dp, 2).unwrap();
    let eos = Tait::water(10.0).unwrap();
    let mut s: DualSphysics<2> = SolverBuilder::new(p, h, eos, dom)
        .viscosity(Artificial::new(0.1, 1.0).unwrap())
        .build()
        .unwrap();
    let mut checked = 0;
    for _ in 0..400 {
        s.step().unwrap();
        if !s.neighbour_list().needs_rebuild(&s.particles().pos) {
            assert_eq!(missing(&s, [len; 2]), 0, "at t = {}", s.time());
            checked += 1;
        }
    }
    let builds = s.stats().neighbour_builds;
    println!("periodic shear: {checked} of 400 steps checked, {builds} list builds");
    assert!(builds > 5, "only {builds} builds");
}

#[test]
fn skin_changes_results_only_by_round_off() {
    // Skin 0 rebuilds at every evaluation; 0.1 keeps lists for many steps. The pairs within
    // the support are the same, only the summation order differs.
    let (mut a, mut b) = (dam_break(0.0), dam_break(0.1));
    for _ in 0..100 {
        a.step().unwrap();
        b.step().unwrap();
    }
    let by_id = |s: &DualSphysics<2>| {
        let p = s.particles();
        let mut v: Vec<(u32, Vector<f64, 2>)> = (0..p.len()).map(|i| (p.id[i], p.pos[i])).collect();
        v.sort_by_key(|x| x.0);
        v
    };
    let (pa, pb) = (by_id(&a), by_id(&b));
    let dmax = pa
        .iter()
        .zip(&pb)
        .map(|(x, y)| (x.1 - y.1).norm())
        .fold(0.0f64, f64::max);
    println!(
        "max position difference after 100 steps: {dmax:.3e} m ({} vs {} builds)",
        a.stats().neighbour_builds,
        b.stats().neighbour_builds
    );
    assert!(a.stats().neighbour_builds > b.stats().neighbour_builds);
    // Measured 5.6e-17 m; bound 1e-11 m = 1e-9 dp, far below any physical change.
    assert!(dmax < 1e-11, "{dmax}");
}

#[test]
fn stored_lists_keep_a_3d_particle_under_a_kibibyte() {
    let dp = 0.02;
    let h = SmoothingLength::CoefH(1.0).h(dp, 3).unwrap();
    let eos = Tait::water_coefsound(20.0, G, 0.2).unwrap();
    let (p, dom) = Tank::<3>::new([0.4, 0.2, 0.3], [0.2, 0.2, 0.2], dp, 2.0 * h)
        .unwrap()
        .build::<f32>(&eos, G)
        .unwrap();
    let n = p.len();
    let mut s: DualSphysics<3, f32> = SolverBuilder::new(p, h, eos, dom)
        .gravity([0.0, 0.0, -G])
        .build()
        .unwrap();
    s.step().unwrap();
    let list = s.neighbour_list();
    let p = s.particles();
    // The heaviest particle: a fluid particle with the longest list, plus every other
    // per-particle buffer of the solver (averaged over the particles).
    let longest = (0..n)
        .filter(|&a| p.kind[a].is_fluid())
        .map(|a| list.neighbours(a).count())
        .max()
        .unwrap();
    let heaviest = (0..n)
        .filter(|&a| p.kind[a].is_fluid())
        .map(|a| list.stored_bytes(a))
        .max()
        .unwrap();
    let other = (s.memory_bytes() - list.bytes()) as f64 / n as f64;
    let list_per = list.bytes() as f64 / n as f64;
    let worst = other + (heaviest + 4 + 12) as f64;
    println!(
        "3D: {n} particles, {:.1} stored neighbours on average, {longest} at most; list {list_per:.0} \
         B, the rest {other:.0} B per particle; the heaviest fluid particle {worst:.0} B",
        list.pair_count() as f64 / n as f64,
    );
    assert!(worst < 1024.0, "{worst} bytes for the heaviest particle");
}
