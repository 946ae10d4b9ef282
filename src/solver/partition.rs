//! The solver's side of a slab decomposition ([`crate::distributed`]): which particles this
//! rank owns, its halo of copies, moving particles between ranks at a re-sort, and
//! refreshing the copies from their owners. Functions of the scalar and dimension only.

use super::BoundaryMethod;
use super::PressureGradient;
use super::common::Common;
use super::interaction::record_len;
use crate::dim::Vector;
use crate::distributed::{Communicator, Slabs, all_sum};
use crate::error::BlowUpQuantity;
use crate::integrator::StateArrayMut;
use crate::particles::{ParticleKind, Particles};
use crate::real::Real;

/// Pushes `(r, i)` for every rank `r` other than `me` whose halo (`halo[r]` columns either
/// side of its slab) holds column `col`, in rank order.
fn route_to_halos(
    slabs: &Slabs,
    me: usize,
    halo: &[usize],
    col: usize,
    i: usize,
    out: &mut Vec<(u32, u32)>,
) {
    for (r, &h) in halo.iter().enumerate() {
        let rg = slabs.range(r);
        if r != me && !rg.is_empty() && col + h >= rg.start && col < rg.end + h {
            out.push((r as u32, i as u32));
        }
    }
}

/// Visits the integrator's per-particle arrays (`IntegratorState::arrays_mut`).
pub(super) type StateVisit<'a, T, const D: usize> =
    &'a mut dyn FnMut(&mut dyn FnMut(StateArrayMut<'_, T, D>));

/// A rebalance moves slab bounds when the largest slab holds this much more work than the
/// mean (10 %); below it the slabs stay, so a rebalance is rare and a re-sort pays only for a
/// histogram.
pub const REBALANCE_IMBALANCE: f64 = 0.1;

/// This rank's part of a decomposition.
pub(super) struct Partition {
    pub(super) comm: Box<dyn Communicator>,
    slabs: Slabs,
    /// The columns either side of its own that a search visits.
    search_cols: usize,
    /// Per rank: the columns of copies on either side of its slab, those a search from the
    /// slab's particles and from their mDBC ghost nodes reaches (set at each re-sort from the
    /// rank's own particles: only slabs with a wall across x, such as the paddle's, need more
    /// than the search and one column).
    halo: Vec<usize>,
    /// Per local particle (in the particles' order): owned here, or a copy.
    pub(super) owned: Vec<bool>,
    /// Owned particles whose copies other ranks hold, grouped by rank, in the local order.
    send_idx: Vec<u32>,
    send_counts: Vec<usize>,
    /// This rank's copies, grouped by owner, in the local order (which is the owner's).
    recv_idx: Vec<u32>,
    recv_counts: Vec<usize>,
    sbuf: Vec<f64>,
    rbuf: Vec<f64>,
    rcounts: Vec<usize>,
    /// Gather buffer of the reductions.
    pub(super) scratch: Vec<f64>,
    /// (destination rank, local index) pairs of a migration or halo set-up.
    routes: Vec<(u32, u32)>,
    keep: Vec<bool>,
    hist: Vec<f64>,
    global: Vec<f64>,
    counts: Vec<u64>,
    wcounts: Vec<usize>,
    /// Times the slab bounds moved.
    pub(super) rebalances: u64,
}

impl Partition {
    /// The decomposition of the whole particle set `p` (every rank holds all of it): slabs
    /// balanced by particle count over the columns of `column`; a search visits
    /// `search_cols` columns either side of a particle's own.
    pub(super) fn new<T: Real, const D: usize>(
        comm: Box<dyn Communicator>,
        p: &Particles<T, D>,
        columns: usize,
        column: &dyn Fn(&Vector<T, D>) -> usize,
        search_cols: usize,
    ) -> Partition {
        let mut counts = vec![0u64; columns];
        for x in &p.pos {
            counts[column(x)] += 1;
        }
        let slabs = Slabs::balanced(&counts, comm.size());
        let me = comm.rank();
        let owned = p.pos.iter().map(|x| slabs.owner(column(x)) == me).collect();
        let halo = vec![search_cols; comm.size()];
        Partition {
            comm,
            slabs,
            search_cols,
            halo,
            owned,
            send_idx: Vec::new(),
            send_counts: Vec::new(),
            recv_idx: Vec::new(),
            recv_counts: Vec::new(),
            sbuf: Vec::new(),
            rbuf: Vec::new(),
            rcounts: Vec::new(),
            scratch: Vec::new(),
            routes: Vec::new(),
            keep: Vec::new(),
            hist: Vec::new(),
            global: Vec::new(),
            counts: Vec::new(),
            wcounts: Vec::new(),
            rebalances: 0,
        }
    }

    /// This rank's columns, of how many.
    pub(super) fn slab(&self) -> (std::ops::Range<usize>, usize) {
        (self.slabs.range(self.comm.rank()), self.slabs.columns())
    }

    /// The columns of copies on either side of this rank's slab.
    pub(super) fn halo_columns(&self) -> usize {
        self.halo[self.comm.rank()]
    }

    /// The halo this rank's own particles need: the search's columns, plus, for each
    /// boundary particle with an mDBC ghost node (a non-zero `normal`, from the particle to
    /// its node), the columns between the particle and its node and one more (a moving body
    /// carries its nodes across a column between two re-sorts).
    fn own_halo<T: Real, const D: usize>(
        &self,
        p: &Particles<T, D>,
        column: &dyn Fn(&Vector<T, D>) -> usize,
    ) -> usize {
        let ghost = (0..p.len())
            .filter(|&i| self.owned[i] && p.kind[i].is_boundary())
            .filter(|&i| p.normal[i] != Vector::<T, D>::zeros())
            .map(|i| column(&p.pos[i]).abs_diff(column(&(p.pos[i] + p.normal[i]))) + 1)
            .max()
            .unwrap_or(0);
        self.search_cols + ghost
    }

    /// Reorders the ownership flags like the particles (new index `k` holds old `order[k]`),
    /// through a kept buffer (no allocation once grown).
    pub(super) fn permute_owned(&mut self, order: &[usize]) {
        self.keep.clear();
        self.keep.extend(order.iter().map(|&i| self.owned[i]));
        std::mem::swap(&mut self.owned, &mut self.keep);
    }

    /// True when this rank's slab holds cell column `col`.
    pub(super) fn owns_column(&self, col: usize) -> bool {
        self.slabs.owner(col) == self.comm.rank()
    }

    /// Owned particles in this rank's arrays.
    pub(super) fn owned_count(&self) -> usize {
        self.owned.iter().filter(|&&o| o).count()
    }

    /// Drops the particles this rank does not own (all arrays, integrator state included).
    pub(super) fn drop_copies<T: Real, const D: usize>(
        &mut self,
        p: &mut Particles<T, D>,
        istate: StateVisit<'_, T, D>,
    ) {
        self.keep.clone_from(&self.owned);
        retain_particles(p, istate, &self.keep);
        self.owned.retain(|&o| o);
    }

    /// The re-sort's exchange, on every rank at once: drops the copies, rebalances the slabs
    /// if the largest holds more work than [`REBALANCE_IMBALANCE`] over the mean, sends the
    /// owned particles that left the slab to their new owner, then the copies every other
    /// rank's halo needs. A particle's work is one plus its pair count of the last
    /// evaluation, `pairs[i]` (a dam break's empty walls cost little, its water much;
    /// `pairs` empty or zero: the particle count). The caller re-sorts and then calls
    /// [`Partition::set_routes`].
    pub(super) fn redistribute<T: Real, const D: usize>(
        &mut self,
        p: &mut Particles<T, D>,
        istate: StateVisit<'_, T, D>,
        column: &dyn Fn(&Vector<T, D>) -> usize,
        pairs: &[u32],
    ) {
        // Rebalance on the global work per column.
        let columns = self.slabs.columns();
        self.hist.clear();
        self.hist.resize(columns, 0.0);
        for (i, x) in p.pos.iter().enumerate() {
            if self.owned[i] {
                self.hist[column(x)] += 1.0 + pairs.get(i).map_or(0.0, |&n| f64::from(n));
            }
        }
        self.drop_copies(p, istate);
        all_sum(self.comm.as_ref(), &self.hist, &mut self.global);
        self.counts.clear();
        self.counts.extend(self.global.iter().map(|&c| c as u64));
        let counts = &self.counts;
        if self.slabs.imbalance(counts) > REBALANCE_IMBALANCE {
            let next = Slabs::balanced(counts, self.slabs.ranks());
            if self.slabs.imbalance(counts) - next.imbalance(counts) > 1e-9 {
                self.slabs = next;
                self.rebalances += 1;
            }
        }
        // Migration.
        let me = self.comm.rank();
        self.routes.clear();
        for (i, x) in p.pos.iter().enumerate() {
            let r = self.slabs.owner(column(x));
            if r != me {
                self.routes.push((r as u32, i as u32));
            }
        }
        self.keep.clear();
        self.keep.resize(p.len(), true);
        for &(_, i) in &self.routes {
            self.keep[i as usize] = false;
        }
        self.send_routes(p, istate);
        retain_particles(p, istate, &self.keep);
        self.owned.clear();
        self.owned.resize(p.len(), true);
        append_particles(p, istate, &self.rbuf);
        self.owned.resize(p.len(), true);
        // Halos: each rank's width from its own particles, known to every rank.
        let own = self.own_halo(p, column) as f64;
        self.comm.all_gather(&[own], &mut self.scratch);
        self.halo.clear();
        self.halo.extend(self.scratch.iter().map(|&h| h as usize));
        self.routes.clear();
        for (i, x) in p.pos.iter().enumerate() {
            route_to_halos(&self.slabs, me, &self.halo, column(x), i, &mut self.routes);
        }
        self.send_routes(p, istate);
        append_particles(p, istate, &self.rbuf);
        self.owned.resize(p.len(), false);
    }

    /// Packs the particles of `routes` (stably sorted by rank) and exchanges them; the
    /// received records are left in `rbuf`.
    fn send_routes<T: Real, const D: usize>(
        &mut self,
        p: &Particles<T, D>,
        istate: StateVisit<'_, T, D>,
    ) {
        self.routes.sort_by_key(|&(r, _)| r);
        let n = self.comm.size();
        self.send_counts.clear();
        self.send_counts.resize(n, 0);
        self.sbuf.clear();
        let width = record_width(istate);
        for &(r, i) in &self.routes {
            pack_particle(p, istate, i as usize, &mut self.sbuf);
            self.send_counts[r as usize] += width;
        }
        self.comm.exchange(
            &self.sbuf,
            &self.send_counts,
            &mut self.rbuf,
            &mut self.rcounts,
        );
    }

    /// After the re-sort: the local indices of the owned particles every other rank holds
    /// copies of, and of this rank's copies, each grouped by rank in the local order.
    pub(super) fn set_routes<T: Real, const D: usize>(
        &mut self,
        p: &Particles<T, D>,
        column: &dyn Fn(&Vector<T, D>) -> usize,
    ) {
        let (n, me) = (self.comm.size(), self.comm.rank());
        self.routes.clear();
        for (i, x) in p.pos.iter().enumerate() {
            if self.owned[i] {
                route_to_halos(&self.slabs, me, &self.halo, column(x), i, &mut self.routes);
            }
        }
        self.routes.sort_by_key(|&(r, _)| r);
        self.send_idx.clear();
        self.send_counts.clear();
        self.send_counts.resize(n, 0);
        for &(r, i) in &self.routes {
            self.send_idx.push(i);
            self.send_counts[r as usize] += 1;
        }
        self.routes.clear();
        for (i, x) in p.pos.iter().enumerate() {
            if !self.owned[i] {
                let r = self.slabs.owner(column(x));
                self.routes.push((r as u32, i as u32));
            }
        }
        self.routes.sort_by_key(|&(r, _)| r);
        self.recv_idx.clear();
        self.recv_counts.clear();
        self.recv_counts.resize(n, 0);
        for &(r, i) in &self.routes {
            self.recv_idx.push(i);
            self.recv_counts[r as usize] += 1;
        }
    }

    /// Sends the owners' values of some fields to the ranks holding copies: `get(i, buf)`
    /// appends owned particle `i`'s `width` values to `buf`. [`Partition::received`] then
    /// gives each copy's values.
    pub(super) fn send(&mut self, width: usize, get: impl Fn(usize, &mut Vec<f64>)) {
        self.sbuf.clear();
        for &i in &self.send_idx {
            get(i as usize, &mut self.sbuf);
        }
        self.wcounts.clear();
        self.wcounts
            .extend(self.send_counts.iter().map(|c| c * width));
        self.comm
            .exchange(&self.sbuf, &self.wcounts, &mut self.rbuf, &mut self.rcounts);
        assert_eq!(
            self.rbuf.len(),
            self.recv_idx.len() * width,
            "a halo refresh received another number of values than the halo holds"
        );
    }

    /// The values of the last [`Partition::send`] for each copy: (local index, values).
    pub(super) fn received(&self, width: usize) -> impl Iterator<Item = (usize, &[f64])> {
        self.recv_idx
            .iter()
            .zip(self.rbuf.chunks_exact(width.max(1)))
            .map(|(&i, v)| (i as usize, v))
    }

    /// This rank's copies (local indices).
    pub(super) fn copies(&self) -> &[u32] {
        &self.recv_idx
    }
}

/// Refreshes the copies' positions, velocities and densities from their owners.
pub(super) fn refresh_state<T: Real, const D: usize>(c: &mut Common<T, D>) {
    let Some(part) = c.dist.as_deref_mut() else {
        return;
    };
    let p = &mut c.particles;
    let (pos, vel, rho) = (&p.pos, &p.vel, &p.rho);
    part.send(2 * D + 1, |i, b| {
        b.extend(pos[i].iter().map(|v| v.to_f64_lossless()));
        b.extend(vel[i].iter().map(|v| v.to_f64_lossless()));
        b.push(rho[i].to_f64_lossless());
    });
    for (i, v) in part.received(2 * D + 1) {
        for k in 0..D {
            p.pos[i][k] = T::lit(v[k]);
            p.vel[i][k] = T::lit(v[D + k]);
        }
        p.rho[i] = T::lit(v[2 * D]);
    }
}

/// Refreshes the copies' mDBC results (density, the velocity of the viscous term, the
/// switch) from their owners.
pub(super) fn refresh_mdbc<T: Real, const D: usize>(c: &mut Common<T, D>) {
    let Some(part) = c.dist.as_deref_mut() else {
        return;
    };
    let (rho, vi, on) = (&c.particles.rho, &c.vel_int, &c.mdbc_on);
    part.send(D + 2, |i, b| {
        b.push(rho[i].to_f64_lossless());
        b.extend(vi[i].iter().map(|v| v.to_f64_lossless()));
        b.push(f64::from(u8::from(on[i])));
    });
    for (i, v) in part.received(D + 2) {
        c.particles.rho[i] = T::lit(v[0]);
        for k in 0..D {
            c.vel_int[i][k] = T::lit(v[1 + k]);
        }
        c.mdbc_on[i] = v[D + 1] != 0.0;
    }
}

/// Refreshes the copies' entries of the per-particle vectors `v` from their owners.
pub(super) fn refresh_vectors<T: Real, const D: usize>(
    part: &mut Partition,
    v: &mut [Vector<T, D>],
) {
    part.send(D, |i, b| b.extend(v[i].iter().map(|c| c.to_f64_lossless())));
    for (i, x) in part.received(D) {
        for k in 0..D {
            v[i][k] = T::lit(x[k]);
        }
    }
}

/// Refreshes the copies' Shepard sums from their owners.
pub(super) fn refresh_shepard<T: Real, const D: usize>(c: &mut Common<T, D>) {
    let Some(part) = c.dist.as_deref_mut() else {
        return;
    };
    let sh = &c.shepard;
    part.send(1, |i, b| b.push(sh[i].to_f64_lossless()));
    for (i, v) in part.received(1) {
        c.shepard[i] = T::lit(v[0]);
    }
}

/// Zeroes the copies' rates (their lists are empty: what the pair loop left there is not a
/// rate of anything), so that the time step's maxima see only owned particles' rates.
pub(super) fn zero_copy_rates<T: Real, const D: usize>(c: &mut Common<T, D>) {
    let Some(part) = c.dist.as_deref() else {
        return;
    };
    for &i in part.copies() {
        let i = i as usize;
        c.acc[i] = Vector::<T, D>::zeros();
        c.drho[i] = T::zero();
        c.visc_dt[i] = T::zero();
        c.pairs[i] = 0;
    }
}

/// Sizes the per-particle buffers of `c` for its current particle count (after a
/// redistribution changed it); growing reserves a tenth more, so that small changes of the
/// count do not allocate at every re-sort.
pub(super) fn resize_buffers<T: Real, const D: usize>(c: &mut Common<T, D>) {
    fn fit<X: Clone>(v: &mut Vec<X>, n: usize, x: X) {
        if v.capacity() < n {
            v.reserve(n + n / 10 - v.len());
        }
        v.resize(n, x);
    }
    let n = c.particles.len();
    let z = Vector::<T, D>::zeros();
    fit(&mut c.acc, n, z);
    fit(&mut c.drho, n, T::zero());
    fit(&mut c.rec, n * record_len(D), T::zero());
    fit(&mut c.visc_dt, n, T::zero());
    fit(&mut c.pairs, n, 0);
    if c.pressure_gradient == PressureGradient::Corrected {
        fit(&mut c.shepard, n, T::zero());
    }
    if let Some(f) = c.velocity_filter.as_mut() {
        f.resize(n);
    }
    if let Some(sh) = c.shifting.as_mut() {
        sh.resize(n);
    }
    if matches!(c.boundary, BoundaryMethod::Mdbc(_)) {
        fit(&mut c.ghost_pos, n, z);
        fit(&mut c.mdbc_rho, n, T::zero());
        fit(&mut c.vel_int, n, z);
        fit(&mut c.mdbc_on, n, true);
    }
}

/// The number of values [`pack_particle`] writes per particle.
fn record_width<T: Real, const D: usize>(istate: StateVisit<'_, T, D>) -> usize {
    let mut w = 5 * D + 6;
    istate(&mut |a| {
        w += match a {
            StateArrayMut::Vectors(_) => D,
            StateArrayMut::Scalars(_) => 1,
        }
    });
    w
}

fn push_vec<T: Real, const D: usize>(b: &mut Vec<f64>, v: &Vector<T, D>) {
    b.extend(v.iter().map(|c| c.to_f64_lossless()));
}

fn read_vec<T: Real, const D: usize>(r: &[f64], at: &mut usize) -> Vector<T, D> {
    let v = Vector::<T, D>::from_fn(|k, _| T::lit(r[*at + k]));
    *at += D;
    v
}

/// Appends particle `i`, with its integrator state, to `b` (every value as `f64`).
fn pack_particle<T: Real, const D: usize>(
    p: &Particles<T, D>,
    istate: StateVisit<'_, T, D>,
    i: usize,
    b: &mut Vec<f64>,
) {
    push_vec(b, &p.pos[i]);
    push_vec(b, &p.vel[i]);
    push_vec(b, &p.pos_ref[i]);
    push_vec(b, &p.normal[i]);
    push_vec(b, &p.normal_ref[i]);
    b.push(p.rho[i].to_f64_lossless());
    b.push(p.press[i].to_f64_lossless());
    b.push(p.mass[i].to_f64_lossless());
    b.push(f64::from(p.kind[i] as u8));
    b.push(f64::from(p.id[i]));
    b.push(f64::from(p.motion[i]));
    istate(&mut |a| match a {
        StateArrayMut::Vectors(v) => push_vec(b, &v[i]),
        StateArrayMut::Scalars(v) => b.push(v[i].to_f64_lossless()),
    });
}

/// Appends the particles packed in `recs` by [`pack_particle`].
fn append_particles<T: Real, const D: usize>(
    p: &mut Particles<T, D>,
    istate: StateVisit<'_, T, D>,
    recs: &[f64],
) {
    let width = record_width(istate);
    for r in recs.chunks_exact(width) {
        let mut at = 0;
        p.pos.push(read_vec(r, &mut at));
        p.vel.push(read_vec(r, &mut at));
        p.pos_ref.push(read_vec(r, &mut at));
        p.normal.push(read_vec(r, &mut at));
        p.normal_ref.push(read_vec(r, &mut at));
        p.rho.push(T::lit(r[at]));
        p.press.push(T::lit(r[at + 1]));
        p.mass.push(T::lit(r[at + 2]));
        p.kind.push(match r[at + 3] as u8 {
            0 => ParticleKind::Fluid,
            1 => ParticleKind::FixedBoundary,
            _ => ParticleKind::MovingBoundary,
        });
        p.id.push(r[at + 4] as u32);
        p.motion.push(r[at + 5] as u32);
        at += 6;
        istate(&mut |a| match a {
            StateArrayMut::Vectors(v) => v.push(read_vec(r, &mut at)),
            StateArrayMut::Scalars(v) => {
                v.push(T::lit(r[at]));
                at += 1;
            }
        });
    }
}

fn retain_by<X: Copy>(v: &mut Vec<X>, keep: &[bool]) {
    let mut w = 0;
    for i in 0..v.len() {
        if keep[i] {
            v[w] = v[i];
            w += 1;
        }
    }
    v.truncate(w);
}

/// Keeps the particles with `keep[i]` (in their order), in every array.
fn retain_particles<T: Real, const D: usize>(
    p: &mut Particles<T, D>,
    istate: StateVisit<'_, T, D>,
    keep: &[bool],
) {
    retain_by(&mut p.pos, keep);
    retain_by(&mut p.vel, keep);
    retain_by(&mut p.pos_ref, keep);
    retain_by(&mut p.normal, keep);
    retain_by(&mut p.normal_ref, keep);
    retain_by(&mut p.rho, keep);
    retain_by(&mut p.press, keep);
    retain_by(&mut p.mass, keep);
    retain_by(&mut p.kind, keep);
    retain_by(&mut p.id, keep);
    retain_by(&mut p.motion, keep);
    istate(&mut |a| match a {
        StateArrayMut::Vectors(v) => retain_by(v, keep),
        StateArrayMut::Scalars(v) => retain_by(v, keep),
    });
}

/// A copy of `p` in id order.
pub(super) fn sorted_by_id<T: Real, const D: usize>(p: &Particles<T, D>) -> Particles<T, D> {
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_unstable_by_key(|&i| p.id[i]);
    let mut q = p.clone();
    q.permute(&order, &mut crate::particles::PermuteScratch::default());
    q
}

/// The blow-up every rank reports: of the ranks' first offenders `bad` (id, kind,
/// quantity, value), the one with the lowest id.
pub(super) fn first_bad_of_all(
    part: &mut Partition,
    bad: Option<(u32, ParticleKind, BlowUpQuantity, f64)>,
) -> Option<(u32, ParticleKind, BlowUpQuantity, f64)> {
    let quantities = [
        BlowUpQuantity::Position,
        BlowUpQuantity::Velocity,
        BlowUpQuantity::Density,
        BlowUpQuantity::OutsideDomain,
    ];
    let rec = match bad {
        Some((id, k, q, v)) => {
            let qi = quantities.iter().position(|&x| x == q).unwrap_or(0);
            [1.0, f64::from(id), f64::from(k as u8), qi as f64, v]
        }
        None => [0.0; 5],
    };
    part.comm.all_gather(&rec, &mut part.scratch);
    part.scratch
        .chunks_exact(5)
        .filter(|r| r[0] != 0.0)
        .min_by(|a, b| a[1].total_cmp(&b[1]))
        .map(|r| {
            let kind = match r[2] as u8 {
                0 => ParticleKind::Fluid,
                1 => ParticleKind::FixedBoundary,
                _ => ParticleKind::MovingBoundary,
            };
            (r[1] as u32, kind, quantities[r[3] as usize], r[4])
        })
}

/// [`crate::probe::GaugeSource::share_row`] over the ranks of `comm`: each value from the
/// rank that measured it (the first that says so), on every rank.
pub(super) fn share_row(comm: &dyn Communicator, row: &mut [f64], mine: &[bool]) {
    let n = row.len();
    let mut local = Vec::with_capacity(2 * n);
    local.extend_from_slice(row);
    local.extend(mine.iter().map(|&m| f64::from(u8::from(m))));
    let mut all = Vec::new();
    comm.all_gather(&local, &mut all);
    for (j, v) in row.iter_mut().enumerate() {
        if let Some(r) = all.chunks_exact(2 * n).find(|r| r[n + j] != 0.0) {
            *v = r[j];
        }
    }
}

/// Every rank's `p` (any particle sets, one per rank), collected on rank 0 in id order
/// (`None` on the other ranks); every rank must call it.
pub(super) fn gather_set<T: Real, const D: usize>(
    comm: &dyn Communicator,
    p: &Particles<T, D>,
) -> Option<Particles<T, D>> {
    let none = &mut |_: &mut dyn FnMut(StateArrayMut<'_, T, D>)| {};
    let mut send = Vec::new();
    for i in 0..p.len() {
        pack_particle(p, none, i, &mut send);
    }
    let mut counts = vec![0; comm.size()];
    counts[0] = send.len();
    let (mut recv, mut rc) = (Vec::new(), Vec::new());
    comm.exchange(&send, &counts, &mut recv, &mut rc);
    if comm.rank() != 0 {
        return None;
    }
    let mut all = Particles::new();
    append_particles(&mut all, none, &recv);
    Some(sorted_by_id(&all))
}

/// The particles of `p` with `owned[i]`, into `out` (its buffers reused).
pub(super) fn owned_into<T: Real, const D: usize>(
    p: &Particles<T, D>,
    owned: &[bool],
    out: &mut Particles<T, D>,
) {
    out.clone_from(p);
    if !owned.is_empty() {
        let none = &mut |_: &mut dyn FnMut(StateArrayMut<'_, T, D>)| {};
        retain_particles(out, none, owned);
    }
}
