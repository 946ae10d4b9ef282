//! One run split over MPI ranks against the same run in one process: run under
//! `mpirun -np N target/release/examples/mpi_split --case NAME` (built with
//! `cargo build --release --features mpi --example mpi_split`). Every rank runs its slab of
//! the case (`Solver::distribute` with `MpiComm`); rank 0 gathers the particles, runs the
//! case again alone, compares positions, velocities and densities bit for bit and prints
//! `case=<name> ranks=<N> particles=<n> steps=<k> identical=<true|false> wall_s=<t>`
//! (the split run's wall time) with `particle_steps_per_s` and rank 0's halo size
//! (`rank0_copies`); the exit status is 1 when they differ. With `--time`, the split run
//! alone (no comparison), for timings.
//!
//! Cases: `dambreak2d` (Koshizuka & Oka's column at a/dp = 20, DBC walls, Symplectic, f64,
//! to 0.25 s: the surge crosses every slab), `tank2d` (the default wave tank, mDBC, the
//! piston paddle and the damping zone, to 0.4 s), `dambreak3d` (a 3D column 0.1 x 0.1 x
//! 0.2 m in a 0.4 x 0.1 x 0.3 m tank, dp = 0.01 m, to 0.1 s), `still2d` (still water 0.4 m
//! deep filling a 6.3 m tank, dp = 0.01 m, 27,000 particles, to 0.03 s: a long tank whose
//! slabs hold equal work).

use sphwave::Real;
use sphwave::distributed::{Communicator, MpiComm};
use sphwave::integrator::Integrator;
use sphwave::kernel::{Kernel, SmoothingLength};
use sphwave::particles::Particles;
use sphwave::physics::{Artificial, DensityDiffusion, Fourtakas, Tait, Viscosity};
use sphwave::scene::Tank;
use sphwave::solver::presets::DualSphysics;
use sphwave::solver::{Solver, SolverBuilder};
use sphwave::tank::WaveTank;
use std::process::ExitCode;
use std::time::Instant;

#[path = "common/args.rs"]
mod args;

fn dam_break<const D: usize>(tank: [f64; D], column: [f64; D], dp: f64) -> DualSphysics<D> {
    let g = 9.81;
    let hcol = column[D - 1];
    let h = SmoothingLength::CoefH(1.0).h(dp, D).unwrap();
    let eos = Tait::water_coefsound(20.0, g, hcol).unwrap();
    let (particles, domain) = Tank::<D>::new(tank, column, dp, 2.0 * h)
        .unwrap()
        .build::<f64>(&eos, g)
        .unwrap();
    let mut gravity = [0.0; D];
    gravity[D - 1] = -g;
    SolverBuilder::new(particles, h, eos, domain)
        .gravity(gravity)
        .viscosity(Artificial::new(0.1, 1.0).unwrap())
        .diffusion(Fourtakas::new(0.1).unwrap())
        .build()
        .unwrap()
}

fn tank2d() -> DualSphysics<2> {
    let mut scene = WaveTank::<2>::default_case()
        .duration(1.0)
        .unwrap()
        .build::<f64>()
        .unwrap();
    scene
        .solver_builder()
        .unwrap()
        .viscosity(Artificial::new(0.01, 1.0).unwrap())
        .diffusion(Fourtakas::new(0.1).unwrap())
        .build()
        .unwrap()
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

fn compare<const D: usize, K, V, I, F, T>(
    name: &str,
    comm: MpiComm,
    make: impl Fn() -> Solver<D, K, V, I, F, T>,
    t_end: f64,
    compare_runs: bool,
) -> bool
where
    K: Kernel,
    V: Viscosity,
    I: Integrator,
    F: DensityDiffusion,
    T: Real,
{
    let (rank, size) = (comm.rank(), comm.size());
    let mut s = make();
    s.distribute(Box::new(comm)).unwrap();
    let wall = Instant::now();
    if let Err(e) = s.run_until(t_end, t_end, |_| {}) {
        eprintln!("rank {rank}: {e}");
        return false;
    }
    let wall_s = wall.elapsed().as_secs_f64();
    let steps = s.stats().steps;
    let (n, _) = s.particle_totals();
    let pss = s.particle_steps_total() as f64 / wall_s;
    let copies = s.slab().map_or(0, |sl| sl.copies);
    let Some(split) = s.gather_particles() else {
        return true;
    };
    if !compare_runs {
        println!(
            "case={name} ranks={size} particles={n} steps={steps} wall_s={wall_s:.3} \
             particle_steps_per_s={pss:.4e} rank0_copies={copies}"
        );
        return true;
    }
    let mut one = make();
    one.run_until(t_end, t_end, |_| {}).unwrap();
    let whole = one.gather_particles().unwrap();
    let identical = bits(&split) == bits(&whole) && steps == one.stats().steps;
    println!(
        "case={name} ranks={size} particles={n} steps={steps} identical={identical} \
         wall_s={wall_s:.3} particle_steps_per_s={pss:.4e} rank0_copies={copies}"
    );
    identical
}

fn main() -> ExitCode {
    let args = args::Args::from_env();
    let case = args::or_exit(args.value("--case")).unwrap_or("dambreak2d");
    // `--time`: the split run only, for timings (no comparison).
    let cmp = !args.has("--time");
    let Some(comm) = MpiComm::init() else {
        eprintln!("MPI could not be initialised with serialized threading");
        return ExitCode::FAILURE;
    };
    let ok = match case {
        "dambreak2d" => compare(
            case,
            comm,
            || dam_break::<2>([0.4, 0.3], [0.1, 0.2], 0.005),
            0.25,
            cmp,
        ),
        "tank2d" => compare(case, comm, tank2d, 0.4, cmp),
        "still2d" => compare(
            case,
            comm,
            || dam_break::<2>([6.3, 0.6], [6.3, 0.4], 0.01),
            0.03,
            cmp,
        ),
        "dambreak3d" => compare(
            case,
            comm,
            || dam_break::<3>([0.4, 0.1, 0.3], [0.1, 0.1, 0.2], 0.01),
            0.1,
            cmp,
        ),
        other => {
            eprintln!("unknown case {other}: dambreak2d, tank2d, still2d or dambreak3d");
            false
        }
    };
    if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
