//! Particle snapshots as legacy VTK files (`.vtk`, ASCII `POLYDATA`), which ParaView, VisIt
//! and the `vtkio` crate read.
//!
//! Layout (VTK file formats, "Simple Legacy Formats", version 2.0 header): the points are the
//! particle positions, always written with three coordinates (2D `(x, z)` is written as
//! `(x, 0, z)`, the DualSPHysics convention, so that "up" is `z` in both dimensions); one
//! `VERTICES` cell per particle so that ParaView shows the points without a glyph filter; point
//! data `Velocity` (vector, m/s, same embedding), `Density` (kg/m^3), `Pressure` (Pa), `Kind`
//! (0 fluid, 1 fixed boundary, 2 moving boundary, [`ParticleKind`] as `u8`) and `Id` (original
//! index). ASCII is chosen over binary for portability and readability; at 17 significant
//! digits per value a snapshot of 10^5 particles is about 10 MB.

use crate::particles::{ParticleKind, Particles};
use crate::real::Real;
use std::io::{self, Write};

/// Embeds a `D`-vector in 3D (2D `(x, z)` becomes `(x, 0, z)`, 1D `x` becomes `(x, 0, 0)`).
fn embed<const D: usize>(c: [f64; D]) -> [f64; 3] {
    match D {
        1 => [c[0], 0.0, 0.0],
        2 => [c[0], 0.0, c[1]],
        _ => [c[0], c[1], c[2]],
    }
}

/// Writes `particles` to `w` as a legacy ASCII VTK `POLYDATA` file with title `title` (one
/// line; line breaks are replaced by spaces, and it is cut to the format's 256 characters).
///
/// # Errors
/// The writer's I/O error.
///
/// ```
/// use sphwave::io::write_vtk_legacy;
/// use sphwave::particles::{ParticleKind, Particles};
/// use nalgebra::SVector;
/// let mut p = Particles::<f64, 2>::new();
/// p.push(ParticleKind::Fluid, SVector::from([0.1, 0.2]), SVector::zeros(), 1000.0, 0.4);
/// let mut out = Vec::new();
/// write_vtk_legacy(&mut out, &p, "t = 0 s").unwrap();
/// let text = String::from_utf8(out).unwrap();
/// assert!(text.contains("POINTS 1 double"));
/// assert!(text.contains("0.1 0 0.2"));
/// ```
pub fn write_vtk_legacy<T: Real, const D: usize, W: Write>(
    mut w: W,
    particles: &Particles<T, D>,
    title: &str,
) -> io::Result<()> {
    let n = particles.len();
    let title: String = title
        .chars()
        .map(|c| if c == '\n' || c == '\r' { ' ' } else { c })
        .take(255)
        .collect();
    writeln!(w, "# vtk DataFile Version 2.0")?;
    writeln!(w, "{title}")?;
    writeln!(w, "ASCII")?;
    writeln!(w, "DATASET POLYDATA")?;
    writeln!(w, "POINTS {n} double")?;
    let vec3 = |v: &crate::dim::Vector<T, D>| {
        let mut c = [0.0; D];
        for (k, ck) in c.iter_mut().enumerate() {
            *ck = v[k].to_f64_lossless();
        }
        embed(c)
    };
    for x in &particles.pos {
        let [a, b, c] = vec3(x);
        writeln!(w, "{a} {b} {c}")?;
    }
    writeln!(w, "VERTICES {n} {}", 2 * n)?;
    for i in 0..n {
        writeln!(w, "1 {i}")?;
    }
    writeln!(w, "POINT_DATA {n}")?;
    writeln!(w, "VECTORS Velocity double")?;
    for v in &particles.vel {
        let [a, b, c] = vec3(v);
        writeln!(w, "{a} {b} {c}")?;
    }
    let scalars = |w: &mut W, name: &str, ty: &str, vals: &mut dyn Iterator<Item = String>| {
        writeln!(w, "SCALARS {name} {ty} 1")?;
        writeln!(w, "LOOKUP_TABLE default")?;
        for v in vals {
            writeln!(w, "{v}")?;
        }
        io::Result::Ok(())
    };
    scalars(
        &mut w,
        "Density",
        "double",
        &mut particles
            .rho
            .iter()
            .map(|r| r.to_f64_lossless().to_string()),
    )?;
    scalars(
        &mut w,
        "Pressure",
        "double",
        &mut particles
            .press
            .iter()
            .map(|p| p.to_f64_lossless().to_string()),
    )?;
    scalars(
        &mut w,
        "Kind",
        "int",
        &mut particles.kind.iter().map(|k| (*k as u8).to_string()),
    )?;
    scalars(
        &mut w,
        "Id",
        "int",
        &mut particles.id.iter().map(|i| i.to_string()),
    )?;
    Ok(())
}

/// Counts of each particle kind (fluid, fixed boundary, moving boundary), for reports.
pub fn kind_counts<T: Real, const D: usize>(particles: &Particles<T, D>) -> [usize; 3] {
    let mut c = [0; 3];
    for k in &particles.kind {
        c[match k {
            ParticleKind::Fluid => 0,
            ParticleKind::FixedBoundary => 1,
            ParticleKind::MovingBoundary => 2,
        }] += 1;
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::SVector;

    #[test]
    fn three_d_layout_and_counts() {
        let mut p = Particles::<f32, 3>::new();
        for i in 0..3 {
            let kind = if i == 0 {
                ParticleKind::FixedBoundary
            } else {
                ParticleKind::Fluid
            };
            p.push(
                kind,
                SVector::from([i as f32, 1.0, 2.0]),
                SVector::from([0.5, 0.0, -0.5]),
                1000.0,
                1.0,
            );
        }
        let mut out = Vec::new();
        write_vtk_legacy(&mut out, &p, "a\nb").unwrap();
        let t = String::from_utf8(out).unwrap();
        assert_eq!(t.lines().nth(1), Some("a b"));
        assert!(t.contains("POINTS 3 double\n0 1 2\n1 1 2\n2 1 2\n"));
        assert!(t.contains("VERTICES 3 6\n"));
        assert!(t.contains("SCALARS Kind int 1\nLOOKUP_TABLE default\n1\n0\n0\n"));
        assert_eq!(kind_counts(&p), [2, 1, 0]);
    }
}
