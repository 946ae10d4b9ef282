//! Wave kinematics as a field: the velocity of a target wave anywhere in the water, for
//! relaxation zones ([`crate::solver::RelaxationZone`]) that blend the fluid towards it.
//!
//! Linear waves (Airy and a sea of linear components) and Stokes-2 waves use the orbital
//! velocities of Dean & Dalrymple (1991), ch. 4 (see [`super::airy`], [`super::stokes2`]);
//! above the still water level the profiles are extrapolated, as DualSPHysics's relaxation
//! zones do (Altomare et al. 2018). The Lagrangian mean drift of a linear component of
//! amplitude `a` is Longuet-Higgins's (1953) mass-transport velocity for an inviscid wave,
//! `U(z) = a^2 omega k cosh(2k(z+h)) / (2 sinh^2(kh))` (Dean & Dalrymple 1991, section 7.7);
//! a relaxation zone subtracts it so that the particles inside it keep their place on
//! average (the drift correction of Altomare et al. 2018).

use std::fmt;

use super::dispersion::LinearWave;
use super::paddle::PaddleConfig;
use super::synthesis::LinearSea;
use super::{AiryWave, Stokes2Wave};

/// A wave field: velocity and elevation anywhere, in the conventions of [`crate::wave`]
/// (`x` along the direction of propagation, `z` from the still water level, positive up).
pub trait WaveKinematics: fmt::Debug + Send + Sync {
    /// Velocity `(u, w)` (m/s) at `(x, z)` (m) and time `t` (s); `z` below the bed is taken
    /// at the bed.
    fn velocity(&self, x: f64, z: f64, t: f64) -> (f64, f64);
    /// Free-surface elevation (m) at `x` (m) and time `t` (s).
    fn elevation(&self, x: f64, t: f64) -> f64;
    /// The Lagrangian mean horizontal drift (m/s) at height `z` (m, from the still water
    /// level) at time `t` (s): Longuet-Higgins (1953) summed over the linear components.
    fn drift(&self, z: f64, t: f64) -> f64;
    /// Still-water depth (m).
    fn depth(&self) -> f64;
}

/// `a^2 omega k cosh(2k(z+h)) / (2 sinh^2(kh))` (m/s), Longuet-Higgins (1953), overflow-free:
/// `cosh(2k(z+h)) / sinh^2(kh) = 2 e^{2kz} (1 + e^{-4k(z+h)}) / (1 - e^{-2kh})^2`.
pub fn stokes_drift(amplitude: f64, wave: &LinearWave, z: f64) -> f64 {
    drift_profile(amplitude, wave.omega(), wave.k(), wave.depth(), z)
}

fn drift_profile(a: f64, om: f64, k: f64, h: f64, z: f64) -> f64 {
    let z = z.max(-h);
    let d = -(-2.0 * k * h).exp_m1();
    a * a * om * k * (2.0 * k * z).exp() * (1.0 + (-4.0 * k * (z + h)).exp()) / (d * d)
}

impl WaveKinematics for AiryWave {
    fn velocity(&self, x: f64, z: f64, t: f64) -> (f64, f64) {
        let z = z.max(-self.wave().depth());
        AiryWave::velocity(self, x, z, t).unwrap_or((0.0, 0.0))
    }
    fn elevation(&self, x: f64, t: f64) -> f64 {
        AiryWave::elevation(self, x, t)
    }
    fn drift(&self, z: f64, _t: f64) -> f64 {
        stokes_drift(self.amplitude(), self.wave(), z)
    }
    fn depth(&self) -> f64 {
        self.wave().depth()
    }
}

impl WaveKinematics for Stokes2Wave {
    fn velocity(&self, x: f64, z: f64, t: f64) -> (f64, f64) {
        let z = z.max(-self.wave().depth());
        Stokes2Wave::velocity(self, x, z, t).unwrap_or((0.0, 0.0))
    }
    fn elevation(&self, x: f64, t: f64) -> f64 {
        Stokes2Wave::elevation(self, x, t)
    }
    fn drift(&self, z: f64, _t: f64) -> f64 {
        stokes_drift(0.5 * self.height(), self.wave(), z)
    }
    fn depth(&self) -> f64 {
        self.wave().depth()
    }
}

impl WaveKinematics for LinearSea {
    /// The sum of the components' Airy velocities: component `n` with amplitude `a_n` and
    /// phase `phi_n` at `x_ref` gives `u = a_n omega_n cosh(k_n(z+h))/sinh(k_n h) cos(theta)`,
    /// `w = -a_n omega_n sinh(k_n(z+h))/sinh(k_n h) sin(theta)`,
    /// `theta = omega_n t + phi_n - k_n (x - x_ref)`.
    fn velocity(&self, x: f64, z: f64, t: f64) -> (f64, f64) {
        let h = self.depth();
        let z = z.max(-h);
        let (mut u, mut w) = (0.0, 0.0);
        let (zh, xr) = (z + h, x - self.x_ref());
        for m in self.modes() {
            // `profiles` with the component's constants taken from the sea.
            let e = (m.k * z).exp();
            let b = (m.minus_2k * zh).exp();
            let s = -(m.minus_2k * zh).exp_m1();
            let (ch, sh) = (e * (1.0 + b) / m.d, e * s / m.d);
            let th = m.omega * t + m.phase - m.k * xr;
            u += m.a_omega * ch * th.cos();
            w -= m.a_omega * sh * th.sin();
        }
        (u, w)
    }
    fn elevation(&self, x: f64, t: f64) -> f64 {
        LinearSea::elevation(self, x, t)
    }
    fn drift(&self, z: f64, _t: f64) -> f64 {
        // `drift_profile` with the component's constants taken from the sea.
        let h = self.depth();
        let z = z.max(-h);
        let zh = z + h;
        self.modes()
            .iter()
            .map(|m| m.drift * (m.two_k * z).exp() * (1.0 + (m.minus_4k * zh).exp()) / m.d2)
            .sum()
    }
    fn depth(&self) -> f64 {
        LinearSea::depth(self)
    }
}

/// A wave field switched on and off by the ramp of a paddle signal ([`PaddleConfig::ramp`]:
/// half-cosine start over the ramp duration, and the stop ramp when there is one), so that a
/// relaxation zone starts the wave as gently as the paddle would. Velocities, elevation and
/// drift are scaled by the ramp factor (the drift by its square, as it is quadratic in the
/// amplitude).
#[derive(Debug)]
pub struct Ramped<W> {
    wave: W,
    envelope: PaddleConfig,
}

impl<W: WaveKinematics> Ramped<W> {
    /// `wave` scaled by `envelope.ramp(t)`.
    pub fn new(wave: W, envelope: PaddleConfig) -> Self {
        Self { wave, envelope }
    }
    /// The wave at full strength.
    pub fn wave(&self) -> &W {
        &self.wave
    }
}

impl<W: WaveKinematics> WaveKinematics for Ramped<W> {
    fn velocity(&self, x: f64, z: f64, t: f64) -> (f64, f64) {
        let r = self.envelope.ramp(t);
        if r == 0.0 {
            return (0.0, 0.0);
        }
        let (u, w) = self.wave.velocity(x, z, t);
        (r * u, r * w)
    }
    fn elevation(&self, x: f64, t: f64) -> f64 {
        self.envelope.ramp(t) * self.wave.elevation(x, t)
    }
    fn drift(&self, z: f64, t: f64) -> f64 {
        let r = self.envelope.ramp(t);
        r * r * self.wave.drift(z, t)
    }
    fn depth(&self) -> f64 {
        self.wave.depth()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wave::G;
    use crate::wave::synthesis::Component;

    fn wave() -> LinearWave {
        LinearWave::from_period(0.8, 0.3, G).unwrap()
    }

    /// `(cosh(k(z+h)) / sinh(kh), sinh(k(z+h)) / sinh(kh))` for wavenumber `k` (1/m), overflow-free
    /// (as [`super::airy`]).
    fn profiles(k: f64, h: f64, z: f64) -> (f64, f64) {
        let e = (k * z).exp();
        let b = (-2.0 * k * (z + h)).exp();
        let d = -(-2.0 * k * h).exp_m1();
        let s = -(-2.0 * k * (z + h)).exp_m1();
        (e * (1.0 + b) / d, e * s / d)
    }

    /// The velocity and drift of a sea from its cached per-component constants, bit for bit
    /// those of the formulas evaluated from the components (the form the constants were taken
    /// from): the cache changes the cost, never a result.
    #[test]
    fn a_sea_from_its_cached_constants_matches_the_direct_formulas_bitwise() {
        let h = 0.3;
        let comps: Vec<Component> = (0..12)
            .map(|n| {
                Component::new(
                    0.8 + 0.09 * n as f64,
                    0.002 + 1e-4 * n as f64,
                    0.7 * n as f64,
                )
                .unwrap()
            })
            .collect();
        let sea = LinearSea::new(comps, 0.4, h, G).unwrap();
        for i in 0..200 {
            let (x, z, t) = (0.013 * i as f64, -0.35 + 0.0021 * i as f64, 0.37 * i as f64);
            let zc = z.max(-h);
            let (mut u, mut w) = (0.0, 0.0);
            for (c, &k) in sea.components().iter().zip(sea.wavenumbers()) {
                let (ch, sh) = profiles(k, h, zc);
                let th = c.omega() * t + c.phase - k * (x - sea.x_ref());
                let aw = c.amplitude * c.omega();
                u += aw * ch * th.cos();
                w -= aw * sh * th.sin();
            }
            let drift: f64 = sea
                .components()
                .iter()
                .zip(sea.wavenumbers())
                .map(|(c, &k)| drift_profile(c.amplitude, c.omega(), k, h, z))
                .sum();
            let (cu, cw) = WaveKinematics::velocity(&sea, x, z, t);
            assert_eq!(
                (cu.to_bits(), cw.to_bits()),
                (u.to_bits(), w.to_bits()),
                "{x} {z} {t}"
            );
            assert_eq!(sea.drift(z, t).to_bits(), drift.to_bits(), "{z}");
        }
    }

    #[test]
    fn a_one_component_sea_moves_as_the_airy_wave() {
        let w = wave();
        let airy = AiryWave::new(0.04, 0.3, w).unwrap();
        // Airy: eta = a cos(omega t - k x + phi0); the sea's component at x_ref = 0 has the
        // same phase.
        let sea =
            LinearSea::new(vec![Component::new(1.25, 0.02, 0.3).unwrap()], 0.0, 0.3, G).unwrap();
        for &(x, z, t) in &[(0.1, -0.05, 0.3), (0.7, -0.29, 1.1), (1.3, 0.01, 2.0)] {
            let (ua, wa) = WaveKinematics::velocity(&airy, x, z, t);
            let (us, ws) = WaveKinematics::velocity(&sea, x, z, t);
            // Round-off of the two evaluations (the same formula rearranged): measured
            // 1e-16 m/s, bound 1e-14.
            assert!(
                (ua - us).abs() < 1e-14 && (wa - ws).abs() < 1e-14,
                "{ua} {us} {wa} {ws}"
            );
            let d = airy.drift(z, t) - sea.drift(z, t);
            assert!(d.abs() < 1e-15, "{d}");
        }
    }

    #[test]
    fn the_drift_is_longuet_higgins_mass_transport() {
        // The overflow-free form against cosh and sinh directly, bed to just above the surface.
        let w = wave();
        let (k, h, om, a) = (w.k(), w.depth(), w.omega(), 0.02);
        for &z in &[-0.3, -0.15, 0.0, 0.02] {
            let direct =
                a * a * om * k * (2.0 * k * (z + h)).cosh() / (2.0 * (k * h).sinh().powi(2));
            let got = stokes_drift(a, &w, z);
            // Two forms of one expression: relative round-off, measured 2e-16, bound 1e-13.
            assert!(((got - direct) / direct).abs() < 1e-13, "{got} {direct}");
        }
        // Depth-integrated, the drift carries the mass flux E / (rho c) = g a^2 / (2 c)
        // (Dean & Dalrymple 1991, section 7.7): Simpson over the still-water column.
        let n = 2000;
        let dz = h / n as f64;
        let mut q = 0.0;
        for i in 0..=n {
            let wgt = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            q += wgt * stokes_drift(a, &w, -h + i as f64 * dz);
        }
        q *= dz / 3.0;
        let expected = G * a * a / (2.0 * om / k);
        // Simpson's error at 2000 intervals: measured relative 1e-15, bound 1e-10.
        assert!(((q - expected) / expected).abs() < 1e-10, "{q} {expected}");
    }

    #[test]
    fn the_ramp_starts_from_rest() {
        let w = wave();
        let env = PaddleConfig::new(crate::wave::PaddleKind::Piston, 0.3, 0.0, 0.0)
            .unwrap()
            .with_ramp(1.6)
            .unwrap();
        let r = Ramped::new(AiryWave::new(0.04, 0.0, w).unwrap(), env);
        assert_eq!(r.velocity(0.2, -0.1, 0.0), (0.0, 0.0));
        assert_eq!(r.drift(-0.1, 0.0), 0.0);
        let full = WaveKinematics::velocity(r.wave(), 0.2, -0.1, 3.0);
        assert_eq!(r.velocity(0.2, -0.1, 3.0), full);
        // Half-way up the ramp the factor is 1/2, the drift a quarter of the full one.
        let full_drift = r.wave().drift(-0.1, 0.8);
        assert!((r.drift(-0.1, 0.8) - 0.25 * full_drift).abs() < 1e-15);
    }
}
