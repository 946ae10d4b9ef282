//! The [`Communicator`] over MPI (rsmpi), with the cargo feature `mpi`.

use super::Communicator;
use mpi::Count;
use mpi::datatype::{Partition, PartitionMut};
use mpi::environment::Universe;
use mpi::topology::SimpleCommunicator;
use mpi::traits::Communicator as _;
use mpi::traits::*;
use std::cell::RefCell;

/// The world communicator of an MPI run (`mpirun -np N ...`): one rank per process.
///
/// MPI is initialised with `MPI_THREAD_SERIALIZED`: the solver makes its collective calls
/// from whichever thread of its pool runs the step, one call at a time.
pub struct MpiComm {
    world: SimpleCommunicator,
    counts: RefCell<Counts>,
    // Dropped last: finalises MPI.
    _universe: Universe,
}

#[derive(Default)]
struct Counts {
    send: Vec<Count>,
    send_at: Vec<Count>,
    recv: Vec<Count>,
    recv_at: Vec<Count>,
}

// SAFETY: the handles are used by one thread at a time (a `MpiComm` is owned by one solver,
// whose step runs on one thread at a time), which `MPI_THREAD_SERIALIZED` allows from any
// thread; `MpiComm` is not `Sync`.
unsafe impl Send for MpiComm {}

impl MpiComm {
    /// Initialises MPI and returns the world communicator; `None` when MPI was initialised
    /// already or the library does not provide serialized threading.
    pub fn init() -> Option<MpiComm> {
        let (universe, level) = mpi::initialize_with_threading(mpi::Threading::Serialized)?;
        if level < mpi::Threading::Serialized {
            return None;
        }
        Some(MpiComm {
            world: universe.world(),
            counts: RefCell::new(Counts::default()),
            _universe: universe,
        })
    }
}

fn offsets(counts: &[Count], at: &mut Vec<Count>) -> usize {
    at.clear();
    let mut s: Count = 0;
    for &c in counts {
        at.push(s);
        s += c;
    }
    s as usize
}

impl Communicator for MpiComm {
    fn rank(&self) -> usize {
        self.world.rank() as usize
    }

    fn size(&self) -> usize {
        self.world.size() as usize
    }

    fn exchange(
        &self,
        send: &[f64],
        send_counts: &[usize],
        recv: &mut Vec<f64>,
        recv_counts: &mut Vec<usize>,
    ) {
        let n = self.size();
        assert_eq!(send_counts.len(), n, "one send count per rank");
        let mut c = self.counts.borrow_mut();
        let c = &mut *c;
        c.send.clear();
        c.send.extend(
            send_counts
                .iter()
                .map(|&k| Count::try_from(k).expect("count below 2^31")),
        );
        c.recv.clear();
        c.recv.resize(n, 0);
        self.world.all_to_all_into(&c.send[..], &mut c.recv[..]);
        offsets(&c.send, &mut c.send_at);
        let total = offsets(&c.recv, &mut c.recv_at);
        recv.clear();
        recv.resize(total, 0.0);
        let s = Partition::new(send, &c.send[..], &c.send_at[..]);
        let mut r = PartitionMut::new(&mut recv[..], &c.recv[..], &c.recv_at[..]);
        self.world.all_to_all_varcount_into(&s, &mut r);
        recv_counts.clear();
        recv_counts.extend(c.recv.iter().map(|&k| k as usize));
    }

    fn all_gather(&self, local: &[f64], out: &mut Vec<f64>) {
        out.clear();
        out.resize(local.len() * self.size(), 0.0);
        self.world.all_gather_into(local, &mut out[..]);
    }
}
