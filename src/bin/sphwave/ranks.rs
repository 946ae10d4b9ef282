//! `mpirun -np N sphwave run CASE`: one run split over MPI ranks (built with the cargo
//! feature `mpi`). Every rank reads and checks the case and builds the same solver, which
//! `Solver::distribute` then splits; rank 0 writes the outputs, the other ranks write into a
//! private temporary folder they remove at the end (so that every rank takes the same path
//! through the command, with every collective call in the same order).

use crate::error::CliError;
use sphwave::distributed::Communicator;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

static WORLD: Mutex<Option<Box<dyn Communicator>>> = Mutex::new(None);
static RANK: AtomicUsize = AtomicUsize::new(0);
static SIZE: AtomicUsize = AtomicUsize::new(1);

/// The number of processes an MPI launcher started, from its environment (Open MPI's
/// `OMPI_COMM_WORLD_SIZE`, the PMI `PMI_SIZE` of MPICH's Hydra); 1 without a launcher.
fn launched_size() -> usize {
    ["OMPI_COMM_WORLD_SIZE", "PMI_SIZE"]
        .iter()
        .find_map(|k| std::env::var(k).ok()?.parse::<usize>().ok())
        .unwrap_or(1)
}

/// Joins the MPI world when an MPI launcher started more than one process.
///
/// # Errors
/// [`CliError::Usage`] when it did, and this build has no MPI (feature `mpi`) or MPI
/// cannot be initialised.
pub fn init() -> Result<(), CliError> {
    let n = launched_size();
    if n <= 1 {
        return Ok(());
    }
    #[cfg(feature = "mpi")]
    {
        let Some(comm) = sphwave::distributed::MpiComm::init() else {
            return Err(CliError::Usage(
                "MPI could not be initialised with serialized threading".into(),
            ));
        };
        RANK.store(comm.rank(), Ordering::Relaxed);
        SIZE.store(comm.size(), Ordering::Relaxed);
        *WORLD.lock().unwrap_or_else(|e| e.into_inner()) = Some(Box::new(comm));
        Ok(())
    }
    #[cfg(not(feature = "mpi"))]
    Err(CliError::Usage(format!(
        "started as one of {n} MPI processes, but this sphwave was built without MPI: \
         build it with `cargo build --release --features mpi` (Open MPI's libopenmpi-dev and \
         libclang-dev installed), or run it without mpirun"
    )))
}

/// This process's rank (0 without MPI).
pub fn rank() -> usize {
    RANK.load(Ordering::Relaxed)
}

/// The number of ranks (1 without MPI).
pub fn size() -> usize {
    SIZE.load(Ordering::Relaxed)
}

/// True on every rank when `ok` is true on every rank (true without MPI); every rank must
/// call it, before the run takes the world ([`take`]).
pub fn agree(ok: bool) -> bool {
    let world = WORLD.lock().unwrap_or_else(|e| e.into_inner());
    match world.as_deref() {
        Some(c) => !sphwave::distributed::any(c, !ok, &mut Vec::new()),
        None => ok,
    }
}

/// The world, for the solver to split the run over (`None` without MPI, and after the
/// first call).
pub fn take() -> Option<Box<dyn Communicator>> {
    WORLD.lock().unwrap_or_else(|e| e.into_inner()).take()
}

/// Leaves the MPI world if no run took it (MPI is finalised when the world is dropped).
pub fn finish() {
    drop(take());
}

/// The private output folder of a rank other than 0.
pub fn scratch_out() -> std::path::PathBuf {
    std::env::temp_dir().join(format!(
        "sphwave-rank{}-of-{}-{}",
        rank(),
        size(),
        std::process::id()
    ))
}
