//! Ranks as threads of one process: a [`Communicator`] without MPI.

use super::Communicator;
use std::sync::{Arc, Barrier, Mutex};

struct Shared {
    size: usize,
    barrier: Barrier,
    /// `mail[from * size + to]`: the values `from` sends `to` in the current exchange.
    mail: Mutex<Vec<Vec<f64>>>,
    /// `gather[rank]`: the rank's contribution to the current all-gather.
    gather: Mutex<Vec<Vec<f64>>>,
}

/// One rank of a group of threads that communicate through shared memory: run each rank's
/// solver on its own thread (and its own rayon pool, so that a rank waiting for the others
/// never holds a worker another rank needs).
///
/// ```
/// use sphwave::distributed::{Communicator, ThreadComm};
/// let ranks = ThreadComm::group(3);
/// let sums: Vec<f64> = std::thread::scope(|s| {
///     let handles: Vec<_> = ranks
///         .into_iter()
///         .map(|c| s.spawn(move || {
///             let mut all = Vec::new();
///             c.all_gather(&[c.rank() as f64], &mut all);
///             all.iter().sum::<f64>()
///         }))
///         .collect();
///     handles.into_iter().map(|h| h.join().unwrap()).collect()
/// });
/// assert_eq!(sums, vec![3.0; 3]);
/// ```
pub struct ThreadComm {
    rank: usize,
    shared: Arc<Shared>,
}

impl ThreadComm {
    /// A group of `size` ranks (at least one), in rank order.
    pub fn group(size: usize) -> Vec<ThreadComm> {
        let size = size.max(1);
        let shared = Arc::new(Shared {
            size,
            barrier: Barrier::new(size),
            mail: Mutex::new(vec![Vec::new(); size * size]),
            gather: Mutex::new(vec![Vec::new(); size]),
        });
        (0..size)
            .map(|rank| ThreadComm {
                rank,
                shared: Arc::clone(&shared),
            })
            .collect()
    }
}

fn lock<X>(m: &Mutex<X>) -> std::sync::MutexGuard<'_, X> {
    // A rank that panicked poisons the mutex; the values are still whole.
    m.lock().unwrap_or_else(|e| e.into_inner())
}

impl Communicator for ThreadComm {
    fn rank(&self) -> usize {
        self.rank
    }

    fn size(&self) -> usize {
        self.shared.size
    }

    fn exchange(
        &self,
        send: &[f64],
        send_counts: &[usize],
        recv: &mut Vec<f64>,
        recv_counts: &mut Vec<usize>,
    ) {
        let n = self.shared.size;
        assert_eq!(send_counts.len(), n, "one send count per rank");
        {
            let mut mail = lock(&self.shared.mail);
            let mut at = 0;
            for (to, &c) in send_counts.iter().enumerate() {
                let slot = &mut mail[self.rank * n + to];
                slot.clear();
                slot.extend_from_slice(&send[at..at + c]);
                at += c;
            }
        }
        self.shared.barrier.wait();
        {
            let mail = lock(&self.shared.mail);
            recv.clear();
            recv_counts.clear();
            for from in 0..n {
                let slot = &mail[from * n + self.rank];
                recv.extend_from_slice(slot);
                recv_counts.push(slot.len());
            }
        }
        // Nobody writes the next exchange's mail before everyone has read this one's.
        self.shared.barrier.wait();
    }

    fn all_gather(&self, local: &[f64], out: &mut Vec<f64>) {
        {
            let mut g = lock(&self.shared.gather);
            g[self.rank].clear();
            g[self.rank].extend_from_slice(local);
        }
        self.shared.barrier.wait();
        {
            let g = lock(&self.shared.gather);
            out.clear();
            for v in g.iter() {
                out.extend_from_slice(v);
            }
        }
        self.shared.barrier.wait();
    }
}
