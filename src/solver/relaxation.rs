//! Relaxation zones: fluid velocities blended towards a target wave (generation) or towards
//! rest (absorption) after every step.
//!
//! Inside a zone `[x0, x1]` along the first axis, after a step of `dt` ending at `t`, every
//! fluid particle's horizontal velocity `u` (and, with [`RelaxationZone::vertical`], its
//! vertical velocity `w`) becomes
//! `u <- u + c (u_T - u)`, `c = min(1, r dt) f(s)`, `s = (x - x0) / (x1 - x0)`,
//! where `u_T` is the target's velocity at the particle and `t`, `r` the relaxation rate (1/s)
//! and `f` the weight of [`RelaxationWeight`]. This is the velocity blending
//! `u = C u_T + (1 - C) u_SPH` of Altomare et al. (2018), with their coefficient `C`
//! proportional to the step (DualSPHysics's `coefdt`, 1000 /s by default there and here for a
//! generating zone; 10 /s for an absorbing one, where a fast blend reflects), so that the
//! forcing is a rate and the result does not depend on how many steps a period takes.
//! The target velocity has the Lagrangian mean drift of the target wave subtracted
//! ([`crate::wave::WaveKinematics::drift`], Altomare et al. 2018's drift correction): without
//! it the zone pumps water along the tank at the mass-transport velocity and the level in the
//! zone falls. Only velocities are relaxed; the free surface follows through continuity.

use std::fmt;
use std::sync::Arc;

use crate::error::{ConfigError, require_positive};
use crate::wave::WaveKinematics;

/// The weight `f(s)` across a zone, `s = 0` at `x0` and `s = 1` at `x1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RelaxationWeight {
    /// Altomare et al. (2018) (DualSPHysics's relaxation zones, parameters `psi` and `beta`,
    /// 0.9 and 1 by default): symmetric about the centre, 1 there and 0 at both ends,
    /// `f = (tanh(beta (q + psi)) - tanh(beta (q - psi)) - f1) / (2 tanh(beta psi) - f1)`,
    /// `q = 2 s - 1`, `f1 = tanh(beta (1 + psi)) - tanh(beta (1 - psi))`. For a generating zone
    /// between the tank's end wall and the working section: it forces neither next to the wall
    /// nor at the zone's inner edge.
    Altomare {
        /// Plateau half-width `psi` (-, in (0, 1]).
        psi: f64,
        /// Steepness `beta` (-, > 0).
        beta: f64,
    },
    /// Jacobsen, Fuhrman & Fredsøe (2012) (waves2Foam):
    /// `f = (exp(s^p) - 1) / (exp(1) - 1)`, exponent `p = 3.5`, rising from 0 at `x0` to 1 at
    /// `x1`: for an absorbing zone in front of the end wall.
    Jacobsen {
        /// Exponent `p` (-, > 0).
        exponent: f64,
    },
}

impl RelaxationWeight {
    /// Altomare et al. (2018) with their defaults `psi = 0.9`, `beta = 1`.
    pub const ALTOMARE: Self = Self::Altomare {
        psi: 0.9,
        beta: 1.0,
    };
    /// Jacobsen et al. (2012) with their exponent 3.5.
    pub const JACOBSEN: Self = Self::Jacobsen { exponent: 3.5 };

    /// The weight at `s` (-, clamped to `[0, 1]`).
    ///
    /// ```
    /// use sphwave::solver::RelaxationWeight;
    /// let a = RelaxationWeight::ALTOMARE;
    /// assert!((a.value(0.5) - 1.0).abs() < 1e-15 && a.value(0.0).abs() < 1e-15);
    /// let j = RelaxationWeight::JACOBSEN;
    /// assert!(j.value(0.0).abs() < 1e-15 && (j.value(1.0) - 1.0).abs() < 1e-15);
    /// ```
    pub fn value(&self, s: f64) -> f64 {
        let s = s.clamp(0.0, 1.0);
        match *self {
            Self::Altomare { psi, beta } => {
                let q = 2.0 * s - 1.0;
                let f1 = (beta * (1.0 + psi)).tanh() - (beta * (1.0 - psi)).tanh();
                let num = (beta * (q + psi)).tanh() - (beta * (q - psi)).tanh() - f1;
                (num / (2.0 * (beta * psi).tanh() - f1)).max(0.0)
            }
            Self::Jacobsen { exponent } => {
                (s.powf(exponent).exp() - 1.0) / (std::f64::consts::E - 1.0)
            }
        }
    }

    fn validate(&self, field: &str) -> Result<(), ConfigError> {
        match *self {
            Self::Altomare { psi, beta } => {
                if psi.is_nan() || psi <= 0.0 || psi > 1.0 {
                    return Err(ConfigError::out_of_range(
                        format!("{field}.psi"),
                        psi,
                        "in (0, 1]",
                    ));
                }
                require_positive(&format!("{field}.beta"), beta).map(|_| ())
            }
            Self::Jacobsen { exponent } => {
                require_positive(&format!("{field}.exponent"), exponent).map(|_| ())
            }
        }
    }
}

/// A relaxation zone (see the module documentation): the zone `[x0, x1]` (m, along the first
/// axis), its weight, rate and target.
#[derive(Clone)]
pub struct RelaxationZone {
    x0: f64,
    x1: f64,
    weight: RelaxationWeight,
    rate: f64,
    vertical: bool,
    drift: bool,
    target: Option<Arc<dyn WaveKinematics>>,
    x_origin: f64,
    swl: f64,
}

impl fmt::Debug for RelaxationZone {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("RelaxationZone")
            .field("x0", &self.x0)
            .field("x1", &self.x1)
            .field("weight", &self.weight)
            .field("rate", &self.rate)
            .field("vertical", &self.vertical)
            .field("drift", &self.drift)
            .field("target", &self.target)
            .field("x_origin", &self.x_origin)
            .field("swl", &self.swl)
            .finish()
    }
}

impl RelaxationZone {
    /// The default rate `r` of a generating zone (1/s): DualSPHysics's `coefdt` (Altomare et
    /// al. 2018).
    pub const DEFAULT_RATE: f64 = 1000.0;

    /// The default rate of an absorbing zone (1/s). Measured in the default tank (T = 0.8 s,
    /// a zone one wavelength long with Jacobsen's weight, `examples/relaxation.rs`): reflection
    /// coefficient 0.012 at 5 /s, 0.008 at 10, 0.017 at 20, 0.036 at 100 and 0.077 at 1000,
    /// where the damping zone with `beta = 10` reflects 0.016. Fast relaxation makes the zone's
    /// edge a reflector; for other periods scale it as `8 / T`.
    pub const DEFAULT_ABSORBING_RATE: f64 = 10.0;

    /// An absorbing zone from `x0` to `x1 > x0` (m): velocities relaxed towards rest, with
    /// weight `weight`, at [`RelaxationZone::DEFAULT_ABSORBING_RATE`], horizontal and
    /// vertical.
    ///
    /// # Errors
    /// [`ConfigError::OutOfRange`] naming `relaxation.x1` or the weight's parameter.
    pub fn absorbing(x0: f64, x1: f64, weight: RelaxationWeight) -> Result<Self, ConfigError> {
        if !(x0.is_finite() && x1.is_finite() && x1 > x0) {
            return Err(ConfigError::out_of_range(
                "relaxation.x1",
                x1,
                format!("finite and > x0 = {x0}"),
            ));
        }
        weight.validate("relaxation.weight")?;
        Ok(Self {
            x0,
            x1,
            weight,
            rate: Self::DEFAULT_ABSORBING_RATE,
            vertical: true,
            drift: false,
            target: None,
            x_origin: 0.0,
            swl: 0.0,
        })
    }

    /// A generating zone from `x0` to `x1 > x0` (m): velocities relaxed towards `target`, whose
    /// `x = 0` is at `x_origin` (m) and whose still water level is at height `swl` (m, along
    /// the last axis), with the drift correction, horizontal velocity only (as DualSPHysics's
    /// default `coefdir = (1, 0, 0)`), at the default rate.
    ///
    /// # Errors
    /// As [`RelaxationZone::absorbing`], and naming `relaxation.x_origin` or
    /// `relaxation.swl` when not finite.
    pub fn generating(
        x0: f64,
        x1: f64,
        weight: RelaxationWeight,
        target: Arc<dyn WaveKinematics>,
        x_origin: f64,
        swl: f64,
    ) -> Result<Self, ConfigError> {
        crate::wave::require_finite("relaxation.x_origin", x_origin)?;
        crate::wave::require_finite("relaxation.swl", swl)?;
        let mut z = Self::absorbing(x0, x1, weight)?;
        z.rate = Self::DEFAULT_RATE;
        z.vertical = false;
        z.drift = true;
        z.target = Some(target);
        z.x_origin = x_origin;
        z.swl = swl;
        Ok(z)
    }

    /// Sets the rate `r` (1/s, > 0; the per-step blend is `min(1, r dt)` times the weight).
    ///
    /// # Errors
    /// [`ConfigError::OutOfRange`] naming `relaxation.rate`.
    pub fn rate(mut self, rate: f64) -> Result<Self, ConfigError> {
        require_positive("relaxation.rate", rate)?;
        self.rate = rate;
        Ok(self)
    }

    /// Relaxes the vertical velocity too (`true`) or only the horizontal one.
    pub fn vertical(mut self, on: bool) -> Self {
        self.vertical = on;
        self
    }

    /// Subtracts the target's drift from its horizontal velocity (`true`, the default of a
    /// generating zone) or not.
    pub fn drift_correction(mut self, on: bool) -> Self {
        self.drift = on;
        self
    }

    /// The zone's extent `(x0, x1)` (m).
    pub fn extent(&self) -> (f64, f64) {
        (self.x0, self.x1)
    }

    /// The blend `c` (-) at `x` (m) for a step `dt` (s): 0 outside the zone.
    #[inline]
    pub fn blend(&self, x: f64, dt: f64) -> f64 {
        if x <= self.x0 || x >= self.x1 {
            return 0.0;
        }
        (self.rate * dt).min(1.0) * self.weight.value((x - self.x0) / (self.x1 - self.x0))
    }

    /// The relaxed `(u, w)` (m/s) of a fluid particle at `(x, z)` (m, `z` along the last axis)
    /// with velocity `(u, w)` after a step of `dt` (s) ending at `t` (s).
    #[inline]
    pub fn relax(&self, (x, z): (f64, f64), (u, w): (f64, f64), t: f64, dt: f64) -> (f64, f64) {
        let c = self.blend(x, dt);
        if c == 0.0 {
            return (u, w);
        }
        let (ut, wt) = match &self.target {
            None => (0.0, 0.0),
            Some(wave) => {
                let (xw, zw) = (x - self.x_origin, z - self.swl);
                let (mut ut, wt) = wave.velocity(xw, zw, t);
                if self.drift {
                    ut -= wave.drift(zw, t);
                }
                (ut, wt)
            }
        };
        let u = u + c * (ut - u);
        let w = if self.vertical { w + c * (wt - w) } else { w };
        (u, w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wave::{AiryWave, G, LinearWave};

    #[test]
    fn altomare_weight_is_symmetric_with_its_published_shape() {
        let a = RelaxationWeight::ALTOMARE;
        for i in 0..=20 {
            let s = i as f64 / 20.0;
            // Symmetric by construction of q = 2s - 1 and the odd tanh: round-off only.
            assert!((a.value(s) - a.value(1.0 - s)).abs() < 1e-15);
        }
        // psi = 0.9, beta = 1 at q = 0.5 (s = 0.75): (tanh 1.4 + tanh 0.4 - f1) / (2 tanh 0.9
        // - f1), f1 = tanh 1.9 - tanh 0.1, evaluated independently (Python) to 0.709570.
        assert!(
            (a.value(0.75) - 0.709_570).abs() < 1e-6,
            "{}",
            a.value(0.75)
        );
        // Monotone from the edge to the centre.
        for i in 0..10 {
            assert!(a.value(i as f64 / 20.0) < a.value((i + 1) as f64 / 20.0));
        }
    }

    #[test]
    fn jacobsen_weight_rises_from_zero_to_one() {
        let j = RelaxationWeight::JACOBSEN;
        // s = 0.5: (exp(0.5^3.5) - 1) / (e - 1) = 0.053782 (evaluated independently, Python).
        assert!((j.value(0.5) - 0.053_782).abs() < 1e-6, "{}", j.value(0.5));
        assert!(j.value(1.5) == j.value(1.0) && j.value(-1.0) == 0.0);
    }

    #[test]
    fn a_generating_zone_relaxes_at_its_rate_towards_the_drift_corrected_target() {
        let wave = LinearWave::from_period(0.8, 0.3, G).unwrap();
        let airy = AiryWave::new(0.04, 0.0, wave).unwrap();
        let target: Arc<dyn WaveKinematics> = Arc::new(airy);
        let z = RelaxationZone::generating(0.0, 1.0, RelaxationWeight::ALTOMARE, target, 0.0, 0.3)
            .unwrap();
        // At the centre (weight 1) with r dt = 0.2: one fifth of the way to the target.
        let (x, zz, t, dt) = (0.5, 0.2, 1.3, 2e-4);
        let (ut, _) = WaveKinematics::velocity(&airy, x, zz - 0.3, t);
        let ut = ut - airy.drift(zz - 0.3, t);
        let (u, w) = z.relax((x, zz), (0.1, 0.05), t, dt);
        assert!((u - (0.1 + 0.2 * (ut - 0.1))).abs() < 1e-15, "{u}");
        // Horizontal only by default.
        assert_eq!(w, 0.05);
        // Outside the zone and at its edges: untouched.
        assert_eq!(z.relax((1.0, zz), (0.1, 0.05), t, dt), (0.1, 0.05));
        assert_eq!(z.relax((-0.1, zz), (0.1, 0.05), t, dt), (0.1, 0.05));
        // A long step blends fully, never beyond.
        let (u, _) = z.relax((x, zz), (0.1, 0.05), t, 1.0);
        assert!((u - ut).abs() < 1e-15);
    }

    #[test]
    fn bad_zones_are_refused_with_the_field_named() {
        let e = RelaxationZone::absorbing(1.0, 1.0, RelaxationWeight::JACOBSEN).unwrap_err();
        assert!(e.to_string().contains("relaxation.x1"), "{e}");
        let bad = RelaxationWeight::Altomare {
            psi: 1.5,
            beta: 1.0,
        };
        let e = RelaxationZone::absorbing(0.0, 1.0, bad).unwrap_err();
        assert!(e.to_string().contains("relaxation.weight.psi"), "{e}");
        let z = RelaxationZone::absorbing(0.0, 1.0, RelaxationWeight::JACOBSEN).unwrap();
        let e = z.rate(f64::NAN).unwrap_err();
        assert!(e.to_string().contains("relaxation.rate"), "{e}");
    }
}
