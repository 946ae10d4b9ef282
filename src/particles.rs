//! Struct-of-arrays particle storage.
//!
//! One `Vec` per field, all of the same length. The solver permutes every field together when
//! it re-sorts the particles by cell (see [`Particles::permute`]), so a field added here must
//! be added to `permute` as well. `id` keeps each particle's original index across re-sorts.

use crate::dim::Vector;
use crate::real::Real;

/// What a particle is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum ParticleKind {
    /// Fluid particle: moves with the flow.
    Fluid = 0,
    /// Fixed boundary particle (DBC): fixed position, density by continuity.
    FixedBoundary = 1,
    /// Moving boundary particle: position and velocity prescribed by a motion.
    MovingBoundary = 2,
}

impl ParticleKind {
    /// True for fluid particles.
    #[inline(always)]
    pub fn is_fluid(self) -> bool {
        self == ParticleKind::Fluid
    }
    /// True for fixed or moving boundary particles.
    #[inline(always)]
    pub fn is_boundary(self) -> bool {
        self != ParticleKind::Fluid
    }
}

/// The particle set: positions (m), velocities (m/s), densities (kg/m^3), pressures (Pa),
/// masses (kg), kinds, original ids, the motion index of moving boundary particles, their
/// reference positions and the mDBC normals (the integrator's state is its own:
/// [`crate::integrator::IntegratorState`]).
#[derive(Debug, Clone)]
pub struct Particles<T: Real, const D: usize> {
    /// Positions (m).
    pub pos: Vec<Vector<T, D>>,
    /// Velocities (m/s).
    pub vel: Vec<Vector<T, D>>,
    /// Densities (kg/m^3).
    pub rho: Vec<T>,
    /// Pressures (Pa), from the equation of state.
    pub press: Vec<T>,
    /// Masses (kg).
    pub mass: Vec<T>,
    /// Particle kinds.
    pub kind: Vec<ParticleKind>,
    /// Original index of each particle (stable across re-sorting).
    pub id: Vec<u32>,
    /// Index of the motion driving a moving boundary particle (`u32::MAX` for none).
    pub motion: Vec<u32>,
    /// Reference (initial) position of each particle, used by prescribed motions (m).
    pub pos_ref: Vec<Vector<T, D>>,
    /// mDBC boundary normal (m): the vector from a boundary particle to its ghost node, i.e.
    /// twice the vector to the nearest point of the boundary interface (English et al. 2022,
    /// Comput. Part. Mech. 9; DualSPHysics `boundnormal`). Zero for fluid particles and for
    /// boundary particles without a ghost node. Set by the scene builders
    /// ([`crate::scene::assign_normals`]).
    pub normal: Vec<Vector<T, D>>,
    /// The normal at the reference position (m), carried by a prescribed motion.
    pub normal_ref: Vec<Vector<T, D>>,
}

/// Scratch buffers for [`Particles::permute`], kept by the solver so re-sorting does not
/// allocate.
#[derive(Debug, Clone)]
pub struct PermuteScratch<T: Real, const D: usize> {
    vec: Vec<Vector<T, D>>,
    scalar: Vec<T>,
    kind: Vec<ParticleKind>,
    index: Vec<u32>,
}

impl<T: Real, const D: usize> Default for PermuteScratch<T, D> {
    fn default() -> Self {
        Self {
            vec: Vec::new(),
            scalar: Vec::new(),
            kind: Vec::new(),
            index: Vec::new(),
        }
    }
}

impl<T: Real, const D: usize> PermuteScratch<T, D> {
    /// Reorders one more per-particle array of vectors like [`Particles::permute`] (new index
    /// `k` holds old entry `order[k]`), through these buffers.
    pub fn permute_vectors(&mut self, v: &mut Vec<Vector<T, D>>, order: &[usize]) {
        gather(v, &mut self.vec, order);
    }

    /// Reorders one more per-particle array of scalars like [`Particles::permute`].
    pub fn permute_scalars(&mut self, v: &mut Vec<T>, order: &[usize]) {
        gather(v, &mut self.scalar, order);
    }

    /// Bytes held by the buffers.
    pub fn bytes(&self) -> usize {
        self.vec.capacity() * std::mem::size_of::<Vector<T, D>>()
            + self.scalar.capacity() * std::mem::size_of::<T>()
            + self.kind.capacity()
            + self.index.capacity() * 4
    }
}

fn gather<X: Copy>(field: &mut Vec<X>, scratch: &mut Vec<X>, order: &[usize]) {
    scratch.clear();
    scratch.extend(order.iter().map(|&i| field[i]));
    std::mem::swap(field, scratch);
}

impl<T: Real, const D: usize> Default for Particles<T, D> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real, const D: usize> Particles<T, D> {
    /// An empty set.
    pub fn new() -> Self {
        Self {
            pos: Vec::new(),
            vel: Vec::new(),
            rho: Vec::new(),
            press: Vec::new(),
            mass: Vec::new(),
            kind: Vec::new(),
            id: Vec::new(),
            motion: Vec::new(),
            pos_ref: Vec::new(),
            normal: Vec::new(),
            normal_ref: Vec::new(),
        }
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// True if empty.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Appends one particle at rest-state velocity `vel`, density `rho` and mass `mass`.
    pub fn push(
        &mut self,
        kind: ParticleKind,
        pos: Vector<T, D>,
        vel: Vector<T, D>,
        rho: T,
        mass: T,
    ) {
        self.id.push(self.pos.len() as u32);
        self.pos.push(pos);
        self.vel.push(vel);
        self.rho.push(rho);
        self.press.push(T::zero());
        self.mass.push(mass);
        self.kind.push(kind);
        self.motion.push(u32::MAX);
        self.pos_ref.push(pos);
        self.normal.push(Vector::<T, D>::zeros());
        self.normal_ref.push(Vector::<T, D>::zeros());
    }

    /// Number of fluid particles.
    pub fn fluid_count(&self) -> usize {
        self.kind.iter().filter(|k| k.is_fluid()).count()
    }

    /// Reorders every field so that new index `k` holds old particle `order[k]`.
    pub fn permute(&mut self, order: &[usize], s: &mut PermuteScratch<T, D>) {
        gather(&mut self.pos, &mut s.vec, order);
        gather(&mut self.vel, &mut s.vec, order);
        gather(&mut self.pos_ref, &mut s.vec, order);
        gather(&mut self.normal, &mut s.vec, order);
        gather(&mut self.normal_ref, &mut s.vec, order);
        gather(&mut self.rho, &mut s.scalar, order);
        gather(&mut self.press, &mut s.scalar, order);
        gather(&mut self.mass, &mut s.scalar, order);
        gather(&mut self.kind, &mut s.kind, order);
        gather(&mut self.id, &mut s.index, order);
        gather(&mut self.motion, &mut s.index, order);
    }

    /// Total mass (kg), summed in index order.
    pub fn total_mass(&self) -> T {
        self.mass.iter().fold(T::zero(), |a, &m| a + m)
    }

    /// Total linear momentum of the fluid particles (kg m/s), summed in id order so that the
    /// value does not depend on the current sort.
    pub fn fluid_momentum(&self) -> Vector<T, D> {
        let mut idx: Vec<usize> = (0..self.len())
            .filter(|&i| self.kind[i].is_fluid())
            .collect();
        idx.sort_unstable_by_key(|&i| self.id[i]);
        idx.iter().fold(Vector::<T, D>::zeros(), |a, &i| {
            a + self.vel[i] * self.mass[i]
        })
    }

    /// Kinetic energy of the fluid particles (J), summed in id order.
    pub fn fluid_kinetic_energy(&self) -> T {
        let mut idx: Vec<usize> = (0..self.len())
            .filter(|&i| self.kind[i].is_fluid())
            .collect();
        idx.sort_unstable_by_key(|&i| self.id[i]);
        idx.iter().fold(T::zero(), |a, &i| {
            a + T::lit(0.5) * self.mass[i] * self.vel[i].norm_squared()
        })
    }
}
