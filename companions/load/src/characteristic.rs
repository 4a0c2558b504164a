//! The load characteristic, free of any FFI: an accelerating torque opposing the shaft
//! speed, `tau = −(c0·tanh(w/w_s) + c1·w + c2·w·|w|)`. The tanh replaces sign(w) so the
//! Coulomb part is smooth through standstill (a start from rest sees no torque jump).

/// Coefficients of the load characteristic (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadCharacteristic {
    /// Coulomb (constant) torque c0, N·m.
    pub coulomb: f64,
    /// Viscous coefficient c1, N·m·s/rad.
    pub viscous: f64,
    /// Quadratic (fan/propeller) coefficient c2, N·m·s²/rad².
    pub quadratic: f64,
    /// Speed over which the Coulomb part rises to tanh(1) ≈ 76 % of c0, rad/s.
    pub smoothing_speed: f64,
}

/// Pinion speed of the paper's operating point, rad/s (30 Hz).
pub const NOMINAL_PINION_SPEED: f64 = 2.0 * std::f64::consts::PI * 30.0;
/// Gear shaft speed at that point, rad/s (ratio 47/18).
pub const NOMINAL_SPEED: f64 = NOMINAL_PINION_SPEED * 18.0 / 47.0;
/// Load torque at that point, N·m: the paper's 20 N·m at the pinion times z2/z1.
pub const NOMINAL_TORQUE: f64 = 20.0 * 47.0 / 18.0;

impl Default for LoadCharacteristic {
    /// c0 = 10 N·m, c1 = 0.1 N·m·s/rad, w_s = 1 rad/s, and c2 chosen so the load takes
    /// exactly [`NOMINAL_TORQUE`] at [`NOMINAL_SPEED`] (c2 ≈ 6.717e-3 N·m·s²/rad²).
    fn default() -> Self {
        let (coulomb, viscous, smoothing_speed) = (10.0, 0.1, 1.0);
        let w = NOMINAL_SPEED;
        let quadratic =
            (NOMINAL_TORQUE - coulomb * (w / smoothing_speed).tanh() - viscous * w) / (w * w);
        LoadCharacteristic {
            coulomb,
            viscous,
            quadratic,
            smoothing_speed,
        }
    }
}

/// A coefficient the load cannot use.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("parameter `{name}` = {value}: {reason}")]
pub struct LoadError {
    /// FMU variable name of the parameter.
    pub name: &'static str,
    /// The rejected value.
    pub value: f64,
    /// What it must satisfy.
    pub reason: &'static str,
}

impl LoadCharacteristic {
    /// Checks the coefficients (finite, the smoothing speed positive); the error names the
    /// parameter by its FMU name. Negative c0..c2 are allowed (a driving load).
    pub fn validate(&self) -> Result<(), LoadError> {
        let named = [
            ("c0", self.coulomb),
            ("c1", self.viscous),
            ("c2", self.quadratic),
            ("w_smooth", self.smoothing_speed),
        ];
        if let Some((name, value)) = named.into_iter().find(|(_, v)| !v.is_finite()) {
            return Err(LoadError {
                name,
                value,
                reason: "must be finite",
            });
        }
        if self.smoothing_speed <= 0.0 {
            return Err(LoadError {
                name: "w_smooth",
                value: self.smoothing_speed,
                reason: "must be positive",
            });
        }
        Ok(())
    }

    /// Accelerating torque on the shaft at speed `w` (rad/s), N·m.
    pub fn torque(&self, w: f64) -> f64 {
        -(self.coulomb * (w / self.smoothing_speed).tanh()
            + self.viscous * w
            + self.quadratic * w * w.abs())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_takes_the_papers_torque_at_30_hz() {
        let l = LoadCharacteristic::default();
        assert!((l.torque(NOMINAL_SPEED) + NOMINAL_TORQUE).abs() < 1e-12);
        assert!((NOMINAL_TORQUE - 52.2222).abs() < 1e-4);
        assert!((l.quadratic - 6.7167e-3).abs() < 1e-6, "{}", l.quadratic);
    }

    #[test]
    fn opposes_motion_in_both_directions_and_is_smooth_at_rest() {
        let l = LoadCharacteristic::default();
        assert_eq!(l.torque(0.0), 0.0);
        for w in [1e-3, 0.5, 10.0, 100.0] {
            assert!(l.torque(w) < 0.0);
            assert_eq!(l.torque(-w), -l.torque(w));
        }
        // Slope at rest is finite: c0/w_s + c1.
        let slope = (l.torque(1e-6) - l.torque(-1e-6)) / 2e-6;
        assert!((slope + l.coulomb / l.smoothing_speed + l.viscous).abs() < 1e-6);
    }

    #[test]
    fn bad_coefficients_are_named() {
        let l = LoadCharacteristic {
            smoothing_speed: 0.0,
            ..LoadCharacteristic::default()
        };
        assert!(l.validate().unwrap_err().to_string().contains("w_smooth"));
    }
}
