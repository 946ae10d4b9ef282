//! Where the default case's wave energy goes: the energy budget per term
//! (`Solver::energy_rates`, integrated over every step by the trapezoid rule) of the default
//! tank (`WaveTank::default_case`, Wendland C4, laminar viscosity, Fourtakas 0.1, Symplectic,
//! mDBC), and of the same tank in still water (the paddle held at rest), whose difference is
//! what the wave itself costs.
//!
//! `cargo run --release --example energy_budget [-- --periods 8] [--c2-alpha 0.01]
//! [--local-reference] [--json]` (`--local-reference`: the Fourtakas term's hydrostatic
//! difference about each particle's own state, `HydrostaticReference::Local`).
//!
//! Per run (J per metre of span): the change of the fluid's energy (kinetic + potential +
//! elastic), each term's integrated power (the paddle and the other walls through pressure:
//! `pressure_boundary`; the fluid pairs' pressure-continuity exchange; viscosity with fluid
//! and with wall neighbours; density diffusion), and what the terms leave out: the damping
//! zone and the time integration (`not_in_the_pair_terms`; in a tank closed by a wall, with no
//! damping zone, the time integration alone is 5e-4 of the paddle's work:
//! `tests/suite/solver_energy.rs`).

use sphwave::integrator::Symplectic;
use sphwave::kernel::{Kernel, WendlandC2, WendlandC4};
use sphwave::physics::{Artificial, Fourtakas, HydrostaticReference, Laminar, Viscosity};
use sphwave::solver::{Energy, EnergyRates, Solver};
use sphwave::tank::{Drive, WaveTank};
use sphwave::wave::MotionSeries;

#[path = "common/args.rs"]
mod args;

/// The integrated budget of one run.
struct Budget {
    e0: Energy,
    e1: Energy,
    sum: EnergyRates,
    steps: u64,
}

fn run<K: Kernel, V: Viscosity + Default>(
    visc: V,
    reference: HydrostaticReference,
    still: bool,
    end: f64,
) -> Result<Budget, Box<dyn std::error::Error>> {
    let mut tank = WaveTank::default_case().duration(end + 1.0)?;
    if still {
        tank = tank.drive(Drive::Series(MotionSeries::new(
            vec![0.0, end + 1.0],
            vec![0.0, 0.0],
        )?));
    }
    let mut scene = tank.build::<f64>()?;
    let mut s: Solver<2, K, V, Symplectic, Fourtakas> = scene
        .solver_builder()?
        .viscosity(visc)
        .diffusion(Fourtakas::new(0.1)?.with_reference(reference))
        .build()?;
    let e0 = s.energy();
    let mut sum = EnergyRates::default();
    let mut rate = s.energy_rates()?;
    while s.time() < end {
        let dt = s.step()?;
        let next = s.energy_rates()?;
        sum = sum + (rate + next) * (0.5 * dt);
        rate = next;
    }
    Ok(Budget {
        e0,
        e1: s.energy(),
        sum,
        steps: s.stats().steps,
    })
}

fn fields(b: &Budget) -> Vec<(&'static str, f64)> {
    let de = b.e1.total() - b.e0.total();
    vec![
        ("energy_change", de),
        ("kinetic_change", b.e1.kinetic - b.e0.kinetic),
        ("potential_change", b.e1.potential - b.e0.potential),
        ("elastic_change", b.e1.elastic - b.e0.elastic),
        ("pressure_boundary", b.sum.pressure_boundary),
        ("pressure_fluid", b.sum.pressure_fluid),
        ("viscous_fluid", b.sum.viscous_fluid),
        ("viscous_boundary", b.sum.viscous_boundary),
        ("diffusion", b.sum.diffusion),
        ("pressure_form", b.sum.pressure_form),
        ("not_in_the_pair_terms", de - b.sum.total()),
    ]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = args::Args::from_env();
    let json = args.has("--json");
    let periods: f64 = args.get("--periods", 8.0)?;
    let end = periods * 0.8;
    // `--c2-alpha A`: Wendland C2 with artificial viscosity alpha = A (the set-up the default
    // case had before Wendland C4 and laminar viscosity: A = 0.01).
    let alpha: Option<f64> = args.parse("--c2-alpha")?;
    let r = if args.has("--local-reference") {
        HydrostaticReference::Local
    } else {
        HydrostaticReference::Surface
    };
    let (wave, still) = match alpha {
        Some(a) => (
            run::<WendlandC2, _>(Artificial::new(a, 1.0)?, r, false, end)?,
            run::<WendlandC2, _>(Artificial::new(a, 1.0)?, r, true, end)?,
        ),
        None => (
            run::<WendlandC4, _>(Laminar::new(1e-6)?, r, false, end)?,
            run::<WendlandC4, _>(Laminar::new(1e-6)?, r, true, end)?,
        ),
    };
    let (fw, fs) = (fields(&wave), fields(&still));
    if json {
        let obj = |f: &[(&str, f64)]| {
            f.iter()
                .map(|(k, v)| format!("\"{k}\": {v:e}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        println!(
            "{{\"periods\": {periods}, \"steps\": [{}, {}], \"wave\": {{{}}}, \"still\": {{{}}}}}",
            wave.steps,
            still.steps,
            obj(&fw),
            obj(&fs)
        );
        return Ok(());
    }
    println!(
        "default case, {periods} periods ({} and {} steps); J per metre of span",
        wave.steps, still.steps
    );
    println!(
        "{:<24} {:>12} {:>12} {:>12}",
        "term", "wave", "still", "wave - still"
    );
    for ((k, w), (_, s)) in fw.iter().zip(&fs) {
        println!("{k:<24} {w:>12.5} {s:>12.5} {:>12.5}", w - s);
    }
    Ok(())
}
