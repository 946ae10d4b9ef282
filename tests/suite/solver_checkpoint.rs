//! Checkpoint and resume of the solver (`Solver::save_state`, `Solver::load_state`).
//!
//! The property asserted: a run to step `s2` (or time `t2`) that was checkpointed at `s1` and
//! resumed in a freshly built solver of the same scene ends with every particle array
//! bitwise identical (`to_bits`) to the uninterrupted run, with the same time, statistics and
//! neighbour-list build count. Covered: 2D and 3D, f64 and f32, Symplectic and Verlet, DBC
//! and mDBC with a moving piston, shifting on; the checkpoint taken between two rebuilds of
//! the neighbour lists and right before one. And the failures: a truncated file, a flipped
//! byte, another scalar / dimension / integrator, a case with another particle count or other
//! masses, each with its typed error naming what differs.

use sphwave::Real;
use sphwave::dim::Vector;
use sphwave::integrator::{Integrator, IntegratorState, StateArray, Symplectic, Verlet};
use sphwave::kernel::{Kernel, SmoothingLength, WendlandC2};
use sphwave::particles::{ParticleKind, Particles};
use sphwave::physics::{Artificial, DensityDiffusion, Fourtakas, Tait, Viscosity};
use sphwave::scene::Tank;
use sphwave::solver::{
    BoundaryMethod, CheckpointError, Shifting, Slip, Solver, SolverBuilder, Translation,
};
use std::time::Instant;

const G: f64 = 9.81;

/// What the test scene adds to a dam break in a box.
#[derive(Clone, Copy, Default)]
struct Opts {
    mdbc: bool,
    shifting: bool,
    /// The left wall becomes a piston moving with `x = A sin(w t)`.
    piston: bool,
    /// Multiplies the fluid particles' masses (another case).
    mass_factor: Option<f64>,
}

type S<const D: usize, I, T> = Solver<D, WendlandC2, Artificial, I, Fourtakas, T>;

/// A small dam break: a column of `column` (m) in a box of `inner` (m) at spacing `dp`.
fn scene<const D: usize, I: Integrator + Default, T: Real>(
    inner: [f64; D],
    column: [f64; D],
    dp: f64,
    o: Opts,
) -> S<D, I, T> {
    let h = SmoothingLength::CoefH(1.2).h(dp, D).unwrap();
    let eos = Tait::water_coefsound(20.0, G, column[D - 1]).unwrap();
    let (mut p, dom) = Tank::<D>::new(inner, column, dp, 2.0 * h)
        .unwrap()
        .build::<T>(&eos, G)
        .unwrap();
    if o.piston {
        for i in 0..p.len() {
            if p.kind[i] == ParticleKind::FixedBoundary && p.pos[i][0] < T::zero() {
                p.kind[i] = ParticleKind::MovingBoundary;
                p.motion[i] = 0;
            }
        }
    }
    if let Some(f) = o.mass_factor {
        for (m, k) in p.mass.iter_mut().zip(&p.kind) {
            if k.is_fluid() {
                *m *= T::lit(f);
            }
        }
    }
    let mut gravity = [0.0; D];
    gravity[D - 1] = -G;
    let mut b = SolverBuilder::new(p, h, eos, dom)
        .gravity(gravity)
        .viscosity(Artificial::new(0.1, 1.0).unwrap())
        .diffusion(Fourtakas::new(0.1).unwrap());
    if o.mdbc {
        b = b.boundary(BoundaryMethod::Mdbc(Slip::WallVelocity));
    }
    if o.shifting {
        b = b.shifting(Shifting::new(dp).unwrap());
    }
    if o.piston {
        let (a, w) = (0.005, 8.0);
        b = b.motion(Box::new(Translation::new(
            move |t: f64| {
                Vector::<f64, D>::from_fn(|k, _| if k == 0 { a * (w * t).sin() } else { 0.0 })
            },
            move |t: f64| {
                Vector::<f64, D>::from_fn(|k, _| if k == 0 { a * w * (w * t).cos() } else { 0.0 })
            },
        )));
    }
    b.build().unwrap()
}

fn scene2<I: Integrator + Default, T: Real>(o: Opts) -> S<2, I, T> {
    scene::<2, I, T>([0.4, 0.25], [0.15, 0.15], 0.01, o)
}

fn scene3<I: Integrator + Default, T: Real>(o: Opts) -> S<3, I, T> {
    scene::<3, I, T>([0.2, 0.06, 0.15], [0.1, 0.06, 0.1], 0.02, o)
}

/// The bits of every particle array, in the current order.
fn bits<T: Real, const D: usize>(p: &Particles<T, D>) -> Vec<(&'static str, Vec<u64>)> {
    let v = |x: &[Vector<T, D>]| -> Vec<u64> {
        x.iter()
            .flat_map(|x| {
                x.iter()
                    .map(|c| c.to_f64_lossless().to_bits())
                    .collect::<Vec<_>>()
            })
            .collect()
    };
    let s = |x: &[T]| -> Vec<u64> { x.iter().map(|c| c.to_f64_lossless().to_bits()).collect() };
    vec![
        ("pos", v(&p.pos)),
        ("vel", v(&p.vel)),
        ("rho", s(&p.rho)),
        ("press", s(&p.press)),
        ("mass", s(&p.mass)),
        ("kind", p.kind.iter().map(|&k| k as u64).collect()),
        ("id", p.id.iter().map(|&k| k as u64).collect()),
        ("motion", p.motion.iter().map(|&k| k as u64).collect()),
        ("pos_ref", v(&p.pos_ref)),
        ("normal", v(&p.normal)),
        ("normal_ref", v(&p.normal_ref)),
    ]
}

/// The bits of every array of a solver's integrator state, in order.
fn state_bits<const D: usize, K, V, I, F, T>(s: &Solver<D, K, V, I, F, T>) -> Vec<Vec<u64>>
where
    K: Kernel,
    V: Viscosity,
    I: Integrator,
    F: DensityDiffusion,
    T: Real,
{
    let mut out = Vec::new();
    s.integrator_state().arrays(&mut |a| {
        out.push(match a {
            StateArray::Vectors(v) => v
                .iter()
                .flat_map(|x| {
                    x.iter()
                        .map(|c| c.to_f64_lossless().to_bits())
                        .collect::<Vec<_>>()
                })
                .collect(),
            StateArray::Scalars(v) => v.iter().map(|c| c.to_f64_lossless().to_bits()).collect(),
        })
    });
    out
}

/// Asserts that two solvers hold bitwise the same state.
fn assert_same<const D: usize, K, V, I, F, T>(
    a: &Solver<D, K, V, I, F, T>,
    b: &Solver<D, K, V, I, F, T>,
) where
    K: Kernel,
    V: Viscosity,
    I: Integrator,
    F: DensityDiffusion,
    T: Real,
{
    assert_eq!(a.time().to_bits(), b.time().to_bits(), "time");
    let (sa, sb) = (a.stats(), b.stats());
    assert_eq!(sa.steps, sb.steps, "steps");
    assert_eq!(sa.neighbour_builds, sb.neighbour_builds, "neighbour builds");
    assert_eq!(
        sa.pair_interactions, sb.pair_interactions,
        "pair interactions"
    );
    assert_eq!(sa.dt_min.to_bits(), sb.dt_min.to_bits(), "dt_min");
    assert_eq!(
        a.neighbour_list().builds(),
        b.neighbour_list().builds(),
        "list builds"
    );
    for ((name, x), (_, y)) in bits(a.particles()).iter().zip(bits(b.particles())) {
        let first = x.iter().zip(&y).position(|(p, q)| p != q);
        assert!(first.is_none(), "{name} differs first at element {first:?}");
        assert_eq!(x.len(), y.len(), "{name} length");
    }
    let (xa, xb) = (state_bits(a), state_bits(b));
    assert!(!xa.is_empty(), "the integrator state has arrays");
    assert_eq!(xa, xb, "integrator state");
    // Active absorption's state (Debug: its NaN "no surface" readings compare equal).
    let awas = |s: &Solver<D, K, V, I, F, T>| s.awas().map(|(_, st)| format!("{st:?}"));
    assert_eq!(awas(a), awas(b), "active absorption state");
    let (da, db) = (a.shift_displacements(), b.shift_displacements());
    assert_eq!(da.len(), db.len());
    for (x, y) in da.iter().zip(db) {
        for k in 0..D {
            assert_eq!(
                x[k].to_f64_lossless().to_bits(),
                y[k].to_f64_lossless().to_bits()
            );
        }
    }
}

/// Where the checkpoint falls.
#[derive(Clone, Copy, Debug)]
enum When {
    /// No rebuild in the step before the checkpoint nor in the step after it.
    BetweenRebuilds,
    /// The step right after the checkpoint rebuilds the lists.
    RebuildNext,
}

/// The step count at which to checkpoint (`when`), from a probe run of `steps` steps; past
/// the first rebuild after the initial one, so that the lists' reference positions are not
/// the initial positions.
fn checkpoint_step<const D: usize, K, V, I, F, T>(
    mut s: Solver<D, K, V, I, F, T>,
    steps: usize,
    when: When,
) -> usize
where
    K: Kernel,
    V: Viscosity,
    I: Integrator,
    F: DensityDiffusion,
    T: Real,
{
    // builds[j]: neighbour builds after j steps.
    let mut builds = vec![0u64];
    for _ in 0..steps {
        s.step().unwrap();
        builds.push(s.stats().neighbour_builds);
    }
    (steps / 3..steps - 1)
        .find(|&j| {
            builds[j] >= 2
                && match when {
                    When::BetweenRebuilds => {
                        builds[j - 1] == builds[j] && builds[j + 1] == builds[j]
                    }
                    When::RebuildNext => builds[j + 1] > builds[j],
                }
        })
        .unwrap_or_else(|| panic!("no step for {when:?} in {steps} steps: builds {builds:?}"))
}

/// Runs `make()` to `s2` steps straight, and checkpointed at a step chosen by `when` then
/// resumed in a fresh `make()`; asserts the same final state.
fn resume_is_bitwise<const D: usize, K, V, I, F, T>(
    make: impl Fn() -> Solver<D, K, V, I, F, T>,
    s2: usize,
    when: When,
) where
    K: Kernel,
    V: Viscosity,
    I: Integrator,
    F: DensityDiffusion,
    T: Real,
{
    let t = Instant::now();
    let s1 = checkpoint_step(make(), s2, when);
    let mut a = make();
    for _ in 0..s1 {
        a.step().unwrap();
    }
    let builds_at_save = a.stats().neighbour_builds;
    let mut file = Vec::new();
    a.save_state(&mut file).unwrap();
    for _ in s1..s2 {
        a.step().unwrap();
    }
    let mut b = make();
    b.load_state(&mut file.as_slice()).unwrap();
    assert_eq!(b.stats().steps, s1 as u64);
    assert_eq!(b.stats().neighbour_builds, builds_at_save);
    b.step().unwrap();
    let rebuilt = b.stats().neighbour_builds > builds_at_save;
    match when {
        When::BetweenRebuilds => assert!(!rebuilt, "the step after the checkpoint rebuilt"),
        When::RebuildNext => assert!(rebuilt, "the step after the checkpoint did not rebuild"),
    }
    for _ in s1 + 1..s2 {
        b.step().unwrap();
    }
    assert_same(&a, &b);
    println!(
        "{D}D {} {}: {} particles, checkpoint at step {s1} of {s2} ({when:?}), {} bytes; {:.2} s",
        std::any::type_name::<T>(),
        I::NAME,
        a.particles().len(),
        file.len(),
        t.elapsed().as_secs_f64()
    );
}

#[test]
fn resume_2d_f64_symplectic_dbc_between_rebuilds() {
    resume_is_bitwise(
        || scene2::<Symplectic, f64>(Opts::default()),
        150,
        When::BetweenRebuilds,
    );
}

#[test]
fn resume_2d_f64_symplectic_dbc_rebuild_right_after() {
    resume_is_bitwise(
        || scene2::<Symplectic, f64>(Opts::default()),
        150,
        When::RebuildNext,
    );
}

#[test]
fn resume_2d_f32_symplectic_dbc() {
    resume_is_bitwise(
        || scene2::<Symplectic, f32>(Opts::default()),
        150,
        When::BetweenRebuilds,
    );
}

#[test]
fn resume_2d_f64_verlet_dbc() {
    // Verlet's Euler step every 40 steps: the checkpoint carries its step counter.
    resume_is_bitwise(
        || scene2::<Verlet, f64>(Opts::default()),
        150,
        When::RebuildNext,
    );
}

#[test]
fn resume_2d_f64_mdbc_piston_shifting() {
    let o = Opts {
        mdbc: true,
        shifting: true,
        piston: true,
        ..Opts::default()
    };
    resume_is_bitwise(|| scene2::<Symplectic, f64>(o), 150, When::BetweenRebuilds);
    resume_is_bitwise(|| scene2::<Symplectic, f64>(o), 150, When::RebuildNext);
}

/// A 2D wave tank with active absorption at the piston from t = 0 (the correction moving
/// the paddle from the first step on), mDBC with the wall velocity.
fn awas_tank() -> S<2, Symplectic, f64> {
    use sphwave::tank::{Absorber, AwasSettings, WaveTank};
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
    scene
        .solver_builder()
        .unwrap()
        .viscosity(Artificial::new(0.01, 1.0).unwrap())
        .diffusion(Fourtakas::new(0.1).unwrap())
        .build()
        .unwrap()
}

#[test]
fn resume_2d_tank_with_active_absorption() {
    resume_is_bitwise(awas_tank, 400, When::BetweenRebuilds);
    // The correction did move the paddle by then (else the test proves nothing about it).
    let mut s = awas_tank();
    for _ in 0..400 {
        s.step().unwrap();
    }
    let (_, st) = s.awas().unwrap();
    assert!(st.history.len() > 1 && st.speed != 0.0, "{st:?}");
}

/// A 2D wave tank generating with a relaxation zone (no ramp, so the zone forces from the
/// first step) and absorbing with another.
fn relaxation_tank() -> S<2, Symplectic, f64> {
    use sphwave::tank::{Absorber, RelaxationGeneration, WaveTank};
    let mut scene = WaveTank::<2>::regular(0.04, 0.8)
        .unwrap()
        .depth(0.3)
        .unwrap()
        .dp(0.02)
        .unwrap()
        .ramp_periods(0.0)
        .unwrap()
        .relaxation_generation(Some(RelaxationGeneration::default()))
        .unwrap()
        .absorber(Absorber::Relaxation {
            start: 1.0,
            end: 2.0,
            rate: 10.0,
        })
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

#[test]
fn resume_2d_tank_with_relaxation_zones() {
    resume_is_bitwise(relaxation_tank, 400, When::BetweenRebuilds);
}

#[test]
fn resume_2d_f32_verlet_mdbc() {
    let o = Opts {
        mdbc: true,
        ..Opts::default()
    };
    resume_is_bitwise(|| scene2::<Verlet, f32>(o), 150, When::RebuildNext);
}

#[test]
fn resume_3d_f64_and_f32_symplectic() {
    resume_is_bitwise(
        || scene3::<Symplectic, f64>(Opts::default()),
        200,
        When::RebuildNext,
    );
    let o = Opts {
        mdbc: true,
        shifting: true,
        ..Opts::default()
    };
    resume_is_bitwise(|| scene3::<Symplectic, f32>(o), 200, When::BetweenRebuilds);
}

#[test]
fn continue_until_after_a_checkpoint_at_an_output_time_is_bitwise() {
    // The driver's form: `run_until` with outputs every 0.01 s, a checkpoint written by the
    // observer at t = 0.05 s; the resumed run continues on the same output times.
    let o = Opts {
        piston: true,
        ..Opts::default()
    };
    let (t1, t2, dt_out) = (0.05, 0.1, 0.01);
    let mut a = scene2::<Symplectic, f64>(o);
    let mut file = Vec::new();
    let mut times_a = Vec::new();
    a.run_until(t2, dt_out, |s| {
        times_a.push(s.time());
        if (s.time() - t1).abs() < 1e-9 {
            s.save_state(&mut file).unwrap();
        }
    })
    .unwrap();
    assert!(!file.is_empty());
    let mut b = scene2::<Symplectic, f64>(o);
    b.load_state(&mut file.as_slice()).unwrap();
    let mut times_b = vec![b.time()];
    b.continue_until(t2, dt_out, 0.0, |s| times_b.push(s.time()))
        .unwrap();
    let tail = &times_a[times_a.len() - times_b.len()..];
    assert_eq!(
        tail.iter().map(|t| t.to_bits()).collect::<Vec<_>>(),
        times_b.iter().map(|t| t.to_bits()).collect::<Vec<_>>()
    );
    assert_eq!(times_b.len(), 6);
    assert_same(&a, &b);
}

/// A checkpoint of the 2D f64 Symplectic DBC scene after 30 steps.
fn saved() -> Vec<u8> {
    let mut s = scene2::<Symplectic, f64>(Opts::default());
    for _ in 0..30 {
        s.step().unwrap();
    }
    let mut f = Vec::new();
    s.save_state(&mut f).unwrap();
    f
}

/// Loads `file` into a fresh 2D f64 Symplectic DBC scene; on an error also checks that the
/// solver was left as built.
fn load(file: &[u8]) -> Result<(), CheckpointError> {
    let mut s = scene2::<Symplectic, f64>(Opts::default());
    let before = bits(s.particles());
    let r = s.load_state(&mut &file[..]);
    if r.is_err() {
        assert_eq!(bits(s.particles()), before);
        assert_eq!(s.time(), 0.0);
        assert_eq!(s.stats().steps, 0);
    }
    r
}

#[test]
fn truncated_and_corrupted_files_are_refused() {
    let f = saved();
    assert!(load(&f).is_ok());
    for cut in [0, 5, 19, 20, 100, f.len() / 2, f.len() - 1] {
        let e = load(&f[..cut]).unwrap_err();
        let ok = match (&e, cut) {
            (CheckpointError::NotACheckpoint, 0) => true,
            (CheckpointError::Truncated { expected, actual }, _) => {
                *actual == cut as u64 && { cut < 20 || *expected == f.len() as u64 }
            }
            _ => false,
        };
        assert!(ok, "cut at {cut}: {e}");
        assert!(e.to_string().contains("truncated") || cut == 0, "{e}");
    }
    // One flipped bit anywhere after the magic and the length: the checksum.
    for at in [20, 40, f.len() / 3, f.len() / 2, f.len() - 5, f.len() - 1] {
        let mut g = f.clone();
        g[at] ^= 0x10;
        let e = load(&g).unwrap_err();
        assert!(
            matches!(e, CheckpointError::Checksum { .. }),
            "byte {at}: {e}"
        );
        assert!(e.to_string().contains("CRC-32"), "{e}");
    }
    let mut g = f.clone();
    g[0] = b'X';
    assert!(matches!(load(&g), Err(CheckpointError::NotACheckpoint)));
    assert!(matches!(
        load(b"time_s,eta\n0,0\n"),
        Err(CheckpointError::NotACheckpoint)
    ));
    let mut longer = f.clone();
    longer.push(0);
    assert!(matches!(load(&longer), Err(CheckpointError::Malformed(_))));
}

#[test]
fn another_format_version_is_refused() {
    let mut f = saved();
    let next = sphwave::solver::CHECKPOINT_FORMAT_VERSION + 1;
    f[8..12].copy_from_slice(&next.to_le_bytes());
    let n = f.len() - 4;
    let crc = crc32fast::hash(&f[..n]);
    f[n..].copy_from_slice(&crc.to_le_bytes());
    let e = load(&f).unwrap_err();
    assert!(
        matches!(
            e,
            CheckpointError::Version { found, supported }
                if found == next && supported == next - 1
        ),
        "{e}"
    );
}

fn type_mismatch(e: CheckpointError, what: &str, ours: &str, theirs: &str) {
    match &e {
        CheckpointError::Type {
            what: w,
            checkpoint,
            solver,
        } => {
            assert_eq!(
                (w.as_str(), checkpoint.as_str(), solver.as_str()),
                (what, theirs, ours)
            );
        }
        _ => panic!("expected a type mismatch on {what}, got: {e}"),
    }
    assert!(e.to_string().contains(what), "{e}");
}

#[test]
fn another_scalar_dimension_or_integrator_is_refused() {
    let f = saved();
    let mut s32 = scene2::<Symplectic, f32>(Opts::default());
    type_mismatch(
        s32.load_state(&mut f.as_slice()).unwrap_err(),
        "scalar",
        "f32",
        "f64",
    );
    let mut s3 = scene3::<Symplectic, f64>(Opts::default());
    type_mismatch(
        s3.load_state(&mut f.as_slice()).unwrap_err(),
        "dimension",
        "3",
        "2",
    );
    let mut v = scene2::<Verlet, f64>(Opts::default());
    type_mismatch(
        v.load_state(&mut f.as_slice()).unwrap_err(),
        "integrator",
        "Verlet",
        "Symplectic",
    );
}

fn case_mismatch(e: CheckpointError, what: &str) {
    match &e {
        CheckpointError::Case { what: w, .. } => assert!(w.contains(what), "{e}"),
        _ => panic!("expected a case mismatch on {what}, got: {e}"),
    }
}

#[test]
fn a_checkpoint_of_another_case_is_refused() {
    let f = saved();
    // Another particle count: a wider box.
    let mut wide = scene::<2, Symplectic, f64>([0.5, 0.25], [0.15, 0.15], 0.01, Opts::default());
    case_mismatch(
        wide.load_state(&mut f.as_slice()).unwrap_err(),
        "particle count",
    );
    // The same particles with other masses.
    let heavy = Opts {
        mass_factor: Some(1.001),
        ..Opts::default()
    };
    let mut s = scene2::<Symplectic, f64>(heavy);
    case_mismatch(s.load_state(&mut f.as_slice()).unwrap_err(), "masses");
    // The same particles under mDBC.
    let mdbc = Opts {
        mdbc: true,
        ..Opts::default()
    };
    let mut s = scene2::<Symplectic, f64>(mdbc);
    let e = s.load_state(&mut f.as_slice()).unwrap_err();
    case_mismatch(e, "boundary method");
    // A moving piston where the checkpoint's wall is fixed.
    let piston = Opts {
        piston: true,
        ..Opts::default()
    };
    let mut s = scene2::<Symplectic, f64>(piston);
    case_mismatch(s.load_state(&mut f.as_slice()).unwrap_err(), "kinds");
}
