//! Configuration errors of the solver builder that the other suites do not reach: the
//! Fourtakas hydrostatic series limit, a non-finite gravity, a particle outside the domain,
//! and an invalid CFL; each error names its field and nothing panics.

use sphwave::physics::{Fourtakas, Tait};
use sphwave::scene::Tank;
use sphwave::solver::SolverBuilder;
use sphwave::solver::presets::DualSphysics2d;

fn tank(
    c0: f64,
) -> (
    sphwave::particles::Particles<f64, 2>,
    [sphwave::neighbours::Axis<f64>; 2],
    Tait,
    f64,
) {
    let eos = Tait::water(c0).unwrap();
    let dp = 0.01;
    let h = 2f64.sqrt() * dp;
    let (p, dom) = Tank::<2>::new([0.3, 0.2], [0.1, 0.1], dp, 2.0 * h)
        .unwrap()
        .build::<f64>(&eos, 9.81)
        .unwrap();
    (p, dom, eos, h)
}

#[test]
fn fourtakas_rejects_a_too_compressible_fluid() {
    // rho0 g 2h / B = 2h g gamma / c0^2: with c0 = 1 m/s and h = 0.014 m this is 1.9 > 0.05.
    // (The band is widened: at this c0 the hydrostatic initial density leaves 700-1300, itself
    // an error naming `particles.rho[i]`.)
    let (p, dom, eos, h) = tank(1.0);
    let r: Result<DualSphysics2d, _> = SolverBuilder::new(p, h, eos, dom)
        .gravity([0.0, -9.81])
        .density_band(500.0, 3000.0)
        .diffusion(Fourtakas::new(0.1).unwrap())
        .build();
    let e = r.err().expect("must be rejected");
    assert!(e.to_string().contains("Fourtakas"), "{e}");
    // A realistic c0 (coefsound 20 for 0.1 m of water: 19.8 m/s) passes.
    let (p, dom, eos, h) = tank(19.8);
    let r: Result<DualSphysics2d, _> = SolverBuilder::new(p, h, eos, dom)
        .gravity([0.0, -9.81])
        .build();
    assert!(r.is_ok());
}

#[test]
fn other_fields_are_named() {
    let (p, dom, eos, h) = tank(19.8);
    let r: Result<DualSphysics2d, _> = SolverBuilder::new(p.clone(), h, eos, dom)
        .gravity([0.0, f64::NAN])
        .build();
    assert!(r.err().unwrap().to_string().contains("gravity[1]"));
    let r: Result<DualSphysics2d, _> = SolverBuilder::new(p.clone(), h, eos, dom).cfl(1.5).build();
    assert!(r.err().unwrap().to_string().starts_with("cfl = 1.5"));
    let mut q = p.clone();
    q.pos[0][0] = 10.0;
    let r: Result<DualSphysics2d, _> = SolverBuilder::new(q, h, eos, dom).build();
    assert!(r.err().unwrap().to_string().contains("particles.pos[0][0]"));
    let r: Result<DualSphysics2d, _> = SolverBuilder::new(p, -1.0, eos, dom).build();
    assert!(r.err().unwrap().to_string().starts_with("h = -1"));
}
