//! Running one simulation over several processes: the communication a slab decomposition
//! needs, behind an object-safe [`Communicator`], and the slabs themselves ([`Slabs`]).
//!
//! The solver ([`crate::solver::Solver::distribute`]) splits the tank along its long axis
//! (x) into slabs of whole cell columns, one per rank, balanced by work (particles weighted
//! by their pair counts). Each rank
//! keeps the particles of its slab (it owns them: it integrates them) and copies of the
//! particles of the columns around it that its owned particles' neighbour searches reach
//! (the halo). The halo's state is refreshed from its owners before every pass that reads
//! neighbours, so every owned particle sees exactly the neighbours, and the neighbour
//! states, of a single-process run, in the same order (the cell sort breaks ties by the
//! particles' original ids; [`crate::neighbours::CellList::build_by_key`]): the results
//! are bitwise those of one process, whatever the number of ranks.
//!
//! Every value crosses as `f64` (an `f32` converts to `f64` and back exactly; ids, kinds
//! and motion indices are integers below 2^53), so one exchange primitive serves every
//! field. Two implementations: [`ThreadComm`] (ranks as threads of one process, for tests
//! and for checking a decomposition without MPI) and, with the cargo feature `mpi`,
//! `MpiComm` (rsmpi over an MPI library such as Open MPI).

#[cfg(feature = "mpi")]
mod mpi_comm;
mod slabs;
mod thread_comm;

#[cfg(feature = "mpi")]
pub use mpi_comm::MpiComm;
pub use slabs::Slabs;
pub use thread_comm::ThreadComm;

/// The collective operations of a decomposition. Every rank calls each of them, in the same
/// order; every call returns only once every rank has made it.
pub trait Communicator: Send {
    /// This process's rank, `0..size()`.
    fn rank(&self) -> usize;

    /// The number of ranks.
    fn size(&self) -> usize;

    /// All-to-all exchange: `send` holds the values for rank 0, then those for rank 1, ...
    /// (`send_counts[r]` values for rank `r`); on return `recv` holds the values from rank
    /// 0, then from rank 1, ..., and `recv_counts[r]` how many came from rank `r`. The
    /// buffers are reused: once grown, an exchange does not allocate.
    fn exchange(
        &self,
        send: &[f64],
        send_counts: &[usize],
        recv: &mut Vec<f64>,
        recv_counts: &mut Vec<usize>,
    );

    /// All-gather: every rank contributes `local` (the same length on every rank); `out`
    /// becomes rank 0's values, then rank 1's, ...
    fn all_gather(&self, local: &[f64], out: &mut Vec<f64>);
}

/// The maximum of each of `local`'s entries over the ranks (exact: the same on every rank,
/// whatever the rank count). `scratch` receives the gathered values (reused: once grown, no
/// allocation).
pub fn all_max<const N: usize>(
    comm: &dyn Communicator,
    local: [f64; N],
    scratch: &mut Vec<f64>,
) -> [f64; N] {
    comm.all_gather(&local, scratch);
    std::array::from_fn(|k| {
        scratch
            .chunks_exact(N)
            .map(|c| c[k])
            .fold(f64::NEG_INFINITY, f64::max)
    })
}

/// True on every rank when `local` is true on any (`scratch` as in [`all_max`]).
pub fn any(comm: &dyn Communicator, local: bool, scratch: &mut Vec<f64>) -> bool {
    all_max(comm, [f64::from(u8::from(local))], scratch)[0] > 0.0
}

/// The sum over the ranks of each entry of `local` into `out`, added in rank order (the same
/// on every rank; exact for integer counts below 2^53).
pub fn all_sum(comm: &dyn Communicator, local: &[f64], out: &mut Vec<f64>) {
    let n = local.len();
    let mut all = Vec::with_capacity(n * comm.size());
    comm.all_gather(local, &mut all);
    out.clear();
    out.resize(n, 0.0);
    if n == 0 {
        return;
    }
    for c in all.chunks_exact(n) {
        for (o, v) in out.iter_mut().zip(c) {
            *o += v;
        }
    }
}
