//! What the dynamics is given: the gear geometry it needs, the bodies, bearings and damping,
//! and the integrator's settings, with their defaults and validation.

use super::error::{DynamicsError, non_negative, positive};
use crate::geometry::GearPair;
use crate::sensor::{ButterworthLowPass, SensorParams};

/// Default internal step, s: one sample of the paper's 51.2 kHz acquisition (see
/// [`DynamicsParams::max_step`]).
pub const DEFAULT_MAX_STEP: f64 = 1.0 / 51_200.0;

/// Default Runge–Kutta steps per internal step (see [`DynamicsParams::rk_substeps`]).
pub const DEFAULT_RK_SUBSTEPS: u32 = 4;
/// Default largest h·|λ| of a Taylor step (see [`DynamicsParams::taylor_h_omega`]).
pub const DEFAULT_TAYLOR_H_OMEGA: f64 = 1.35;

/// Most Runge–Kutta steps per internal step.
pub const MAX_RK_SUBSTEPS: u32 = 1024;

/// What the dynamics needs of the gear geometry: base radii and tooth numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeshGeometry {
    /// Pinion base-circle radius r_b1, m.
    pub pinion_base_radius: f64,
    /// Gear base-circle radius r_b2, m.
    pub gear_base_radius: f64,
    /// Pinion tooth number z1.
    pub pinion_teeth: u32,
    /// Gear tooth number z2.
    pub gear_teeth: u32,
}

impl MeshGeometry {
    /// Validates the geometry (radii finite and positive, tooth numbers positive).
    pub fn validate(&self) -> Result<(), DynamicsError> {
        positive("pinion_base_radius", self.pinion_base_radius)?;
        positive("gear_base_radius", self.gear_base_radius)?;
        if self.pinion_teeth == 0 {
            return Err(DynamicsError::InvalidParameter {
                name: "pinion.teeth",
                value: 0.0,
                reason: "must be positive",
            });
        }
        if self.gear_teeth == 0 {
            return Err(DynamicsError::InvalidParameter {
                name: "gear.teeth",
                value: 0.0,
                reason: "must be positive",
            });
        }
        Ok(())
    }

    /// Equivalent mass of the torsional mesh mode, m_e = I1·I2/(I1·r_b2² + I2·r_b1²), kg.
    pub fn equivalent_mass(&self, pinion_inertia: f64, gear_inertia: f64) -> f64 {
        let (r1, r2) = (self.pinion_base_radius, self.gear_base_radius);
        pinion_inertia * gear_inertia / (pinion_inertia * r2 * r2 + gear_inertia * r1 * r1)
    }
}

impl From<&GearPair> for MeshGeometry {
    fn from(pair: &GearPair) -> Self {
        Self {
            pinion_base_radius: pair.pinion().base_radius(),
            gear_base_radius: pair.gear().base_radius(),
            pinion_teeth: pair.pinion().teeth(),
            gear_teeth: pair.gear().teeth(),
        }
    }
}

/// Mass (kg) and polar moment of inertia (kg·m²) of a solid steel-like annulus.
///
/// An inner radius at or beyond the outer one leaves no material: zero mass and inertia, not
/// the negative values the formula would give (a gear's geometry check refuses such a bore,
/// but a host reads the derived masses before that check runs).
pub fn annulus_mass_inertia(
    outer_radius: f64,
    inner_radius: f64,
    face_width: f64,
    density: f64,
) -> (f64, f64) {
    let (ro2, ri2) = (outer_radius * outer_radius, inner_radius * inner_radius);
    let area_over_pi = ro2 - ri2;
    // NaN: two radii whose squares both overflow.
    if area_over_pi.is_nan() || area_over_pi <= 0.0 || face_width == 0.0 || density == 0.0 {
        return (0.0, 0.0);
    }
    let mass = density * std::f64::consts::PI * area_over_pi * face_width;
    (mass, 0.5 * mass * (ro2 + ri2))
}

/// Physical and numerical parameters of the 4-DOF model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicsParams {
    /// Pinion mass m1, kg.
    pub pinion_mass: f64,
    /// Pinion polar moment of inertia I1, kg·m².
    pub pinion_inertia: f64,
    /// Gear mass m2, kg.
    pub gear_mass: f64,
    /// Gear polar moment of inertia I2, kg·m².
    pub gear_inertia: f64,
    /// Pinion bearing stiffness k1 along the line of action, N/m.
    pub pinion_bearing_stiffness: f64,
    /// Gear bearing stiffness k2, N/m.
    pub gear_bearing_stiffness: f64,
    /// Pinion bearing damping c1, N·s/m.
    pub pinion_bearing_damping: f64,
    /// Gear bearing damping c2, N·s/m.
    pub gear_bearing_damping: f64,
    /// Mesh damping ratio ζ (c_m = 2ζ·sqrt(k̄·m_e)), dimensionless.
    pub mesh_damping_ratio: f64,
    /// Internal step, s: the grid of committed states, independent of the communication
    /// points. The default, 1/51 200 s, is one Taylor step (order 12) within h·|λ| ≤ 1.35 for the
    /// fastest eigenvalue (the highest mode at the largest stiffness); the Taylor integrator
    /// splits a step into equal substeps when the model is faster or the pinion would rotate
    /// beyond its stiffness cell. Convergence figures: `examples/bench_dynamics.rs` and the
    /// README.
    pub max_step: f64,
    /// How the internal steps are integrated.
    pub integrator: Integrator,
    /// Runge–Kutta method of the Runge–Kutta steps (the [`Integrator::RungeKutta`]
    /// integrator, and the Taylor integrator's steps next to pit edges or when the teeth may
    /// separate).
    pub method: RungeKutta,
    /// Runge–Kutta steps per internal step (shortened 32-fold within two of them of a pit
    /// edge). The default 4 gives 4.9 µs steps, h·ω = 0.31 for the highest mode.
    pub rk_substeps: u32,
    /// Largest h·|λ| of a Taylor step for the fastest eigenvalue λ of the model (the highest
    /// mode at the largest stiffness, or the filter poles); longer internal steps are split
    /// into equal Taylor steps. The default 1.35 truncates the order-12 series at
    /// 1.35^13/13! ≈ 7·10⁻⁹ of that motion per step and lets one step span the default
    /// internal step.
    pub taylor_h_omega: f64,
    /// Accelerometer filter.
    pub sensor: SensorParams,
}

/// How the internal steps are integrated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Integrator {
    /// Taylor series of order 12 on polynomial cells of the stiffness (the default): exact
    /// splits at tooth entry/exit by Newton's method on the series; Runge–Kutta next to pit
    /// edges (square-root edges that no polynomial follows), when the teeth may separate,
    /// and on a stiffness that does not repeat every revolution.
    #[default]
    TaylorSeries,
    /// [`DynamicsParams::rk_substeps`] steps of [`DynamicsParams::method`] per internal
    /// step everywhere: the reference the Taylor integrator is checked against.
    RungeKutta,
}

/// Explicit Runge–Kutta methods available for the substeps; both keep their order across
/// the stiffness jumps because the steps split there.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RungeKutta {
    /// Classic fourth-order method, 4 stages.
    Classic4,
    /// Butcher's sixth-order method, 7 stages (the default): ~2× the cost of an RK4 step and
    /// ~100× more accurate at the default 4.9 µs Runge–Kutta step.
    #[default]
    Butcher6,
}

/// Density of steel used by [`DynamicsParams::default`], kg/m³.
pub const STEEL_DENSITY: f64 = 7850.0;

impl DynamicsParams {
    /// Bodies as solid annuli between pitch radius and bore radius of face width `face_width`
    /// (m) and `density` (kg/m³); bearings and damping from the literature
    /// (k1 = k2 = 6.56·10⁸ N/m, c1 = c2 = 1.8·10³ N·s/m, ζ = 0.07, Meng et al. 2020).
    pub fn from_dimensions(
        pinion_pitch_radius: f64,
        pinion_bore_radius: f64,
        gear_pitch_radius: f64,
        gear_bore_radius: f64,
        face_width: f64,
        density: f64,
    ) -> Self {
        let (m1, i1) =
            annulus_mass_inertia(pinion_pitch_radius, pinion_bore_radius, face_width, density);
        let (m2, i2) =
            annulus_mass_inertia(gear_pitch_radius, gear_bore_radius, face_width, density);
        Self {
            pinion_mass: m1,
            pinion_inertia: i1,
            gear_mass: m2,
            gear_inertia: i2,
            pinion_bearing_stiffness: 6.56e8,
            gear_bearing_stiffness: 6.56e8,
            pinion_bearing_damping: 1.8e3,
            gear_bearing_damping: 1.8e3,
            mesh_damping_ratio: 0.07,
            max_step: DEFAULT_MAX_STEP,
            integrator: Integrator::default(),
            method: RungeKutta::default(),
            rk_substeps: DEFAULT_RK_SUBSTEPS,
            taylor_h_omega: DEFAULT_TAYLOR_H_OMEGA,
            sensor: SensorParams::default(),
        }
    }

    /// Bodies of `pair` as solid annuli between pitch and bore radius over the face width, of
    /// `density` (kg/m³); bearing and damping defaults as in
    /// [`from_dimensions`](Self::from_dimensions).
    pub fn from_geometry(pair: &GearPair, density: f64) -> Self {
        Self::from_dimensions(
            pair.pinion().pitch_radius(),
            pair.pinion().bore_radius(),
            pair.gear().pitch_radius(),
            pair.gear().bore_radius(),
            pair.params().face_width,
            density,
        )
    }

    /// Checks every parameter; the error names the first bad one.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        positive("pinion.mass", self.pinion_mass)?;
        positive("pinion.inertia", self.pinion_inertia)?;
        positive("gear.mass", self.gear_mass)?;
        positive("gear.inertia", self.gear_inertia)?;
        positive("pinion.bearing_stiffness", self.pinion_bearing_stiffness)?;
        positive("gear.bearing_stiffness", self.gear_bearing_stiffness)?;
        non_negative("pinion.bearing_damping", self.pinion_bearing_damping)?;
        non_negative("gear.bearing_damping", self.gear_bearing_damping)?;
        non_negative("mesh.damping_ratio", self.mesh_damping_ratio)?;
        positive("solver.max_step", self.max_step)?;
        if !(self.taylor_h_omega > 0.0 && self.taylor_h_omega <= 4.0) {
            return Err(DynamicsError::InvalidParameter {
                name: "taylor_h_omega",
                value: self.taylor_h_omega,
                reason: "must be in (0, 4]",
            });
        }
        if !(1..=MAX_RK_SUBSTEPS).contains(&self.rk_substeps) {
            return Err(DynamicsError::InvalidParameter {
                name: "rk_substeps",
                value: f64::from(self.rk_substeps),
                reason: "must be between 1 and 1024",
            });
        }
        ButterworthLowPass::new(self.sensor)?;
        Ok(())
    }
}

impl Default for DynamicsParams {
    /// The reconstructed 18/47, m = 3.5 mm pair: pitch radii 31.5 / 82.25 mm, bores 15 / 25 mm,
    /// face width 20 mm, steel (m1 ≈ 0.3784 kg, I1 ≈ 2.3032·10⁻⁴ kg·m², m2 ≈ 3.0285 kg,
    /// I2 ≈ 1.1190·10⁻² kg·m²).
    fn default() -> Self {
        Self::from_dimensions(0.0315, 0.015, 0.08225, 0.025, 0.020, STEEL_DENSITY)
    }
}

/// Precomputed coefficients of the right-hand side.
#[derive(Clone, Copy, Debug)]
pub(super) struct Coefficients {
    pub(super) rb1: f64,
    pub(super) rb2: f64,
    pub(super) inv_i1: f64,
    pub(super) inv_i2: f64,
    pub(super) inv_m1: f64,
    pub(super) inv_m2: f64,
    pub(super) k1: f64,
    pub(super) k2: f64,
    pub(super) c1: f64,
    pub(super) c2: f64,
    pub(super) mesh_damping: f64,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::GearPairParams;

    #[test]
    fn defaults_are_the_annuli_of_the_default_pair() {
        let pair = GearPair::new(GearPairParams::default()).unwrap();
        let from_pair = DynamicsParams::from_geometry(&pair, STEEL_DENSITY);
        let d = DynamicsParams::default();
        for (a, b) in [
            (from_pair.pinion_mass, d.pinion_mass),
            (from_pair.pinion_inertia, d.pinion_inertia),
            (from_pair.gear_mass, d.gear_mass),
            (from_pair.gear_inertia, d.gear_inertia),
        ] {
            assert!((a - b).abs() < 1e-12 * b);
        }
        // The figures of docs/parameters.md, to their printed digits.
        assert!((d.pinion_mass - 0.3784).abs() < 5e-5);
        assert!((d.pinion_inertia - 2.3032e-4).abs() < 5e-9);
        assert!((d.gear_mass - 3.0285).abs() < 5e-5);
        assert!((d.gear_inertia - 1.1190e-2).abs() < 5e-7);
        let g = MeshGeometry::from(&pair);
        assert_eq!((g.pinion_teeth, g.gear_teeth), (18, 47));
        assert!((g.equivalent_mass(d.pinion_inertia, d.gear_inertia) - 0.2305).abs() < 5e-5);
    }
}
