//! mDBC walls (English et al. 2022): normals from the scene builders, first-order exactness of
//! the ghost-node extrapolation, and the hydrostatic tank against the exact Tait profile.

use sphwave::kernel::SmoothingLength;
use sphwave::physics::{Artificial, Fourtakas, Tait};
use sphwave::scene::Tank;
use sphwave::solver::presets::DualSphysics2d;
use sphwave::solver::{BoundaryMethod, Slip, SolverBuilder};

const G: f64 = 9.81;
const RHO0: f64 = 1000.0;

/// The tank builder's normals: `2 x` the distance to the interface along the wall normal on
/// flat walls, diagonal towards the corner outside a corner, none beyond the wall thickness.
#[test]
fn tank_normals_point_to_the_ghost_nodes() {
    let dp = 0.01;
    let tank = Tank::<2>::new([0.4, 0.3], [0.4, 0.2], dp, 0.03).unwrap();
    let eos = Tait::from_coefsound(20.0, G, 0.2, RHO0, 7.0).unwrap();
    let (p, _) = tank.build::<f64>(&eos, G).unwrap();
    let mut checked = 0;
    for i in 0..p.len() {
        if p.kind[i].is_fluid() {
            assert_eq!(p.normal[i].norm(), 0.0);
            continue;
        }
        let (x, z) = (p.pos[i][0], p.pos[i][1]);
        let n = p.normal[i];
        // Expected: mirror through the nearest point of [0, 0.4] x [0, inf).
        let xi = x.clamp(0.0, 0.4);
        let zi = z.max(0.0);
        let mut expect = [2.0 * (xi - x), 2.0 * (zi - z)];
        if (expect[0].powi(2) + expect[1].powi(2)).sqrt() > 2.0 * 0.03 + 1e-12 {
            // Deeper than the kernel reach (3 layers): no ghost node.
            expect = [0.0, 0.0];
        }
        assert!((n[0] - expect[0]).abs() < 1e-12 && (n[1] - expect[1]).abs() < 1e-12);
        if (x + 0.005).abs() < 1e-9 && (z + 0.005).abs() < 1e-9 {
            // First corner particle: diagonal normal of length sqrt(2) dp.
            assert!((n[0] - dp).abs() < 1e-12 && (n[1] - dp).abs() < 1e-12);
            checked += 1;
        }
        if (z + 0.025).abs() < 1e-9 && x > 0.19 && x < 0.2 {
            // Third bed layer, mid tank: straight up, 2 x 2.5 dp.
            assert!(n[0].abs() < 1e-12 && (n[1] - 0.05).abs() < 1e-12);
            checked += 1;
        }
    }
    assert_eq!(checked, 2);
}

/// First-order consistency: with a density field linear in x and z in the fluid, mDBC gives
/// every boundary particle whose ghost node has a full, well-conditioned support the linear
/// field's value at its own position, to round-off (the corrected interpolation reproduces
/// linear functions exactly, English et al. 2022 eq. 10).
#[test]
fn mdbc_extrapolates_a_linear_density_exactly() {
    let (dp, depth) = (0.01, 0.2);
    let h = SmoothingLength::CoefH(1.0).h(dp, 2).unwrap();
    let eos = Tait::from_coefsound(20.0, G, depth, RHO0, 7.0).unwrap();
    let (mut p, dom) = Tank::<2>::new([0.4, 0.3], [0.4, depth], dp, 2.0 * h)
        .unwrap()
        .build::<f64>(&eos, G)
        .unwrap();
    let field = |x: f64, z: f64| RHO0 + 30.0 * (depth - z) + 5.0 * x;
    for i in 0..p.len() {
        p.rho[i] = field(p.pos[i][0], p.pos[i][1]);
    }
    let mut s: DualSphysics2d = SolverBuilder::new(p, h, eos, dom)
        .gravity([0.0, -G])
        .boundary(BoundaryMethod::Mdbc(Slip::WallVelocity))
        .build()
        .unwrap();
    s.evaluate_rates().unwrap();
    let p = s.particles();
    let (mut worst, mut n) = (0.0f64, 0);
    for i in 0..p.len() {
        let (x, z) = (p.pos[i][0], p.pos[i][1]);
        // Bed particles whose ghost node (at most 3 dp up) is a full support from the walls
        // and the surface.
        if p.kind[i].is_boundary() && z < 0.0 && x > 0.06 && x < 0.34 {
            worst = worst.max((p.rho[i] - field(x, z)).abs());
            n += 1;
        }
    }
    println!("{n} bed particles: max |rho - rho_linear| = {worst:.3e} kg/m^3");
    assert!(n >= 80);
    assert!(
        worst < 1e-8,
        "mDBC error {worst:.3e} kg/m^3 on a linear field"
    );
}

/// Hydrostatic tank as `solver_hydrostatic.rs` (0.4 m x 0.2 m water, dp 0.01 m, c0 = 20
/// sqrt(gH), alpha 0.1, Fourtakas 0.1) with mDBC walls and coefh 1.5: the pressure of the
/// first boundary layer (the wall pressure) against the exact Tait profile at its depth, the
/// fluid pressure everywhere below 2 dp from the surface, and no fluid particle crossing the
/// interface.
///
/// Asserted for t >= 0.5 s: wall pressure error (first bed and side-wall layers below the
/// surface) below 1 % of rho0 g H, fluid pressure error below 1 % (the DBC test needs a 5 dp
/// margin from the walls for that bound), every fluid particle strictly inside the walls at
/// every output time, speeds below 1e-2 sqrt(gH) once settled.
///
/// Why coefh 1.5: the error is an excess growing linearly with depth (the printed profile),
/// the discrete pressure gradient being weaker than the exact one. Two causes, both interior:
/// the lattice sum `sum_b dp^2 (z_b - z_a) dW/dz_a` of the Wendland C2 kernel is -0.9922 at
/// h/dp = sqrt(2) (coefh 1.0), -0.9938 / -0.9960 / -0.9992 at coefh 1.2 / 1.3 / 1.5, and the
/// volumes `m/rho` shrink with depth by the compressibility `p/(rho0 c0^2)`, up to 0.25 % at
/// c0 = 20 sqrt(gH). Measured wall errors: 1.5 % (coefh 1.0 and 1.2), 1.1 % (1.3), 0.78 %
/// (1.5); the mDBC walls themselves add no offset (the DBC run's +0.5 % gap excess is gone).
#[test]
fn mdbc_hydrostatic_wall_pressure_matches_tait_profile() {
    let (depth, width, dp) = (0.2, 0.4, 0.01);
    let h = SmoothingLength::CoefH(1.5).h(dp, 2).unwrap();
    let eos = Tait::from_coefsound(20.0, G, depth, RHO0, 7.0).unwrap();
    let (particles, domain) = Tank::<2>::new([width, 0.3], [width, depth], dp, 2.0 * h)
        .unwrap()
        .build::<f64>(&eos, G)
        .unwrap();
    let mut s: DualSphysics2d = SolverBuilder::new(particles, h, eos, domain)
        .gravity([0.0, -G])
        .viscosity(Artificial::new(0.1, 1.0).unwrap())
        .diffusion(Fourtakas::new(0.1).unwrap())
        .boundary(BoundaryMethod::Mdbc(Slip::WallVelocity))
        .build()
        .unwrap();
    let p_ref = RHO0 * G * depth;
    let (mut wall_worst, mut fluid_worst, mut speed_worst) = (0.0f64, 0.0f64, 0.0f64);
    let mut min_gap = f64::INFINITY;
    let t_end = 1.2;
    s.run_until(t_end, 0.1, |s| {
        let p = s.particles();
        let (mut we, mut fe, mut vmax) = (0.0f64, 0.0f64, 0.0f64);
        let (mut nw, mut nf) = (0, 0);
        for i in 0..p.len() {
            let (x, z) = (p.pos[i][0], p.pos[i][1]);
            let exact = s.eos().hydrostatic_pressure(G, depth - z);
            let err = (s.eos().pressure(p.rho[i]) - exact).abs() / p_ref;
            if p.kind[i].is_fluid() {
                vmax = vmax.max(p.vel[i].norm());
                min_gap = min_gap.min(x).min(width - x).min(z);
                if z < depth - 2.0 * dp {
                    fe = fe.max(err);
                    nf += 1;
                }
            } else {
                let first_bed = (z + 0.5 * dp).abs() < 1e-9 && x > 0.0 && x < width;
                let first_side = ((x + 0.5 * dp).abs() < 1e-9
                    || (x - width - 0.5 * dp).abs() < 1e-9)
                    && z > 0.0
                    && z < depth - 2.0 * dp;
                if first_bed || first_side {
                    we = we.max(err);
                    nw += 1;
                }
            }
        }
        if s.time() > t_end - 1e-9 {
            let mut bins = vec![(0.0, 0usize); 21];
            for i in 0..p.len() {
                if p.kind[i].is_fluid() && p.pos[i][0] > 0.1 && p.pos[i][0] < 0.3 {
                    let z = p.pos[i][1];
                    let exact = s.eos().hydrostatic_pressure(G, depth - z);
                    let k = ((z / dp) as usize).min(20);
                    bins[k].0 += (s.eos().pressure(p.rho[i]) - exact) / p_ref;
                    bins[k].1 += 1;
                }
            }
            for (k, (e, c)) in bins.iter().enumerate() {
                if *c > 0 {
                    println!(
                        "  z ~ {:.3}: mean signed err {:+.3} %",
                        (k as f64 + 0.5) * dp,
                        100.0 * e / *c as f64
                    );
                }
            }
            let top = (0..p.len())
                .filter(|&i| p.kind[i].is_fluid())
                .map(|i| p.pos[i][1])
                .fold(0.0, f64::max);
            println!("  top particle z = {top:.5}");
        }
        println!(
            "t = {:.1} s: wall max err {:.3} % ({nw}), fluid max err {:.3} % ({nf}), max speed \
             {:.2e} sqrt(gH), min gap to walls {:.3} dp",
            s.time(),
            100.0 * we,
            100.0 * fe,
            vmax / (G * depth).sqrt(),
            min_gap / dp
        );
        if s.time() >= 0.5 - 1e-9 {
            speed_worst = speed_worst.max(vmax / (G * depth).sqrt());
            wall_worst = wall_worst.max(we);
            fluid_worst = fluid_worst.max(fe);
        }
    })
    .unwrap();
    println!(
        "settled: wall pressure error {:.3} %, fluid {:.3} %, max speed {speed_worst:.2e} \
         sqrt(gH), min gap {:.3} dp",
        100.0 * wall_worst,
        100.0 * fluid_worst,
        min_gap / dp
    );
    assert!(
        wall_worst < 0.01,
        "wall pressure error {:.3} %",
        100.0 * wall_worst
    );
    assert!(
        fluid_worst < 0.01,
        "fluid pressure error {:.3} %",
        100.0 * fluid_worst
    );
    assert!(min_gap > 0.0, "a fluid particle crossed a wall");
    assert!(speed_worst < 1e-2);
}
