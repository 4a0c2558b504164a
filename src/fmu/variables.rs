//! The gear FMU's variable table: the one list of its variables. Value reference = position.

use fmi_glue::Variable;

use super::{GearFmu, MassParam};

/// `pitting.level`'s description: the meaning of each value, as tools show it. A unit test
/// holds it to [`PittingLevel`]'s names and pit counts.
pub const PITTING_LEVEL_DESCRIPTION: &str = "Preset pit layout: 0 = healthy (no pits), \
     1 = slight (4 pits in layer 1), 2 = moderate (8 pits in layer 1, 4 in layer 2), \
     3 = severe (8 pits in layer 1, 8 in layer 2); ignored when pitting.custom is not blank";

type V = Variable<GearFmu>;

fn teeth(z: i32) -> u32 {
    u32::try_from(z).unwrap_or(0)
}

/// Appends the provenance note of the reconstructed Table 1 values to a description.
macro_rules! concat_desc {
    ($a:literal) => {
        concat!($a, " (reconstructed default, see documentation)")
    };
}

/// Every variable of the gear FMU, in value-reference order.
pub static VARIABLES: [V; 56] = [
    // Inputs.
    V::real(
        "pinion.tau",
        "Accelerating torque on the pinion shaft (= -flange.tau, MSL convention)",
        |m| m.pinion_tau,
        Some(|m, x| m.pinion_tau = x),
    )
    .input()
    .unit("N.m"),
    V::real(
        "gear.tau",
        "Accelerating torque on the gear shaft (a load is negative; start balances pinion.tau)",
        |m| m.gear_tau,
        Some(|m, x| m.gear_tau = x),
    )
    .input()
    .unit("N.m"),
    // Outputs: computed from the internal states only (no direct feedthrough).
    V::real(
        "pinion.phi",
        "Pinion angle (0 when pitted tooth 0 enters contact; unbounded)",
        |m| m.out.pinion_phi,
        None,
    )
    .output()
    .unit("rad"),
    V::real("pinion.w", "Pinion speed", |m| m.out.pinion_w, None)
        .output()
        .unit("rad/s")
        .display_unit("rpm"),
    V::real("gear.phi", "Gear angle", |m| m.out.gear_phi, None)
        .output()
        .unit("rad"),
    V::real("gear.w", "Gear speed", |m| m.out.gear_w, None)
        .output()
        .unit("rad/s")
        .display_unit("rpm"),
    V::real(
        "pinion.y",
        "Pinion displacement on its bearing along the line of action",
        |m| m.out.pinion_y,
        None,
    )
    .output()
    .unit("m"),
    V::real("pinion.v_y", "Pinion velocity along the line of action", |m| m.out.pinion_v_y, None)
        .output()
        .unit("m/s"),
    V::real(
        "pinion.a_y",
        "Pinion acceleration along the line of action (point value)",
        |m| m.out.pinion_a_y,
        None,
    )
    .output()
    .unit("m/s2"),
    V::real(
        "sensor.a_y",
        "Accelerometer signal: pinion.a_y behind the anti-aliasing Butterworth low-pass",
        |m| m.out.sensor_a_y,
        None,
    )
    .output()
    .unit("m/s2"),
    V::real("gear.y", "Gear displacement along the line of action", |m| m.out.gear_y, None)
        .output()
        .unit("m"),
    V::real("gear.v_y", "Gear velocity along the line of action", |m| m.out.gear_v_y, None)
        .output()
        .unit("m/s"),
    V::real("gear.a_y", "Gear acceleration along the line of action", |m| m.out.gear_a_y, None)
        .output()
        .unit("m/s2"),
    V::real(
        "mesh.force",
        "Mesh force k*dte + c*d(dte)/dt (0 when the teeth separate)",
        |m| m.out.mesh_force,
        None,
    )
    .output()
    .unit("N"),
    V::real(
        "mesh.stiffness",
        "Time-varying mesh stiffness k(pinion.phi) from the potential energy method",
        |m| m.out.mesh_stiffness,
        None,
    )
    .output()
    .unit("N/m"),
    V::real(
        "mesh.dte",
        "Dynamic transmission error along the line of action",
        |m| m.out.mesh_dte,
        None,
    )
    .output()
    .unit("m"),
    V::integer(
        "mesh.pairs_in_contact",
        "Tooth pairs in contact",
        |m| i32::try_from(m.out.pairs_in_contact).unwrap_or(i32::MAX),
        None,
    )
    .output(),
    // Geometry and material (fixed).
    V::integer(
        "pinion.teeth",
        concat_desc!("Teeth of the driving, pitted pinion z1"),
        |m| i32::try_from(m.geometry.pinion_teeth).unwrap_or(i32::MAX),
        Some(|m, x| m.geometry.pinion_teeth = teeth(x)),
    )
    .parameter()
    .min(1.0),
    V::integer(
        "gear.teeth",
        concat_desc!("Teeth of the driven gear z2"),
        |m| i32::try_from(m.geometry.gear_teeth).unwrap_or(i32::MAX),
        Some(|m, x| m.geometry.gear_teeth = teeth(x)),
    )
    .parameter()
    .min(1.0),
    V::real(
        "module",
        concat_desc!("Module m"),
        |m| m.geometry.module,
        Some(|m, x| m.geometry.module = x),
    )
    .parameter()
    .unit("m")
    .display_unit("mm")
    .min(0.0),
    V::real(
        "pressure_angle",
        concat_desc!("Pressure angle alpha0"),
        |m| m.geometry.pressure_angle,
        Some(|m, x| m.geometry.pressure_angle = x),
    )
    .parameter()
    .unit("rad")
    .display_unit("deg")
    .min(0.0)
    .max(std::f64::consts::FRAC_PI_2),
    V::real(
        "addendum_coefficient",
        concat_desc!("Addendum coefficient ha* (tip radius r + ha*·m)"),
        |m| m.geometry.addendum_coefficient,
        Some(|m, x| m.geometry.addendum_coefficient = x),
    )
    .parameter()
    .min(0.0),
    V::real(
        "clearance_coefficient",
        concat_desc!("Clearance coefficient c* of the rack: cutter tip radius c*/(1 - sin alpha0)·m; root radius r - (ha* + c*)·m where no dedendum_coefficient is given"),
        |m| m.geometry.clearance_coefficient,
        Some(|m, x| m.geometry.clearance_coefficient = x),
    )
    .parameter()
    .min(0.0),
    V::real(
        "face_width",
        concat_desc!("Face width L"),
        |m| m.geometry.face_width,
        Some(|m, x| m.geometry.face_width = x),
    )
    .parameter()
    .unit("m")
    .display_unit("mm")
    .min(0.0),
    V::real(
        "youngs_modulus",
        concat_desc!("Young's modulus E of both gears"),
        |m| m.geometry.youngs_modulus,
        Some(|m, x| m.geometry.youngs_modulus = x),
    )
    .parameter()
    .unit("Pa")
    .min(0.0),
    V::real(
        "poisson_ratio",
        concat_desc!("Poisson's ratio nu of both gears"),
        |m| m.geometry.poisson_ratio,
        Some(|m, x| m.geometry.poisson_ratio = x),
    )
    .parameter()
    .min(0.0)
    .max(0.5),
    V::real(
        "density",
        concat_desc!("Density of both bodies (enters masses and inertias that are not set)"),
        |m| m.density,
        Some(|m, x| m.density = x),
    )
    .parameter()
    .unit("kg/m3")
    .min(0.0),
    V::real(
        "pinion.bore_radius",
        concat_desc!("Pinion hub bore radius (fillet-foundation term, derived inertia)"),
        |m| m.geometry.pinion_bore_radius,
        Some(|m, x| m.geometry.pinion_bore_radius = x),
    )
    .parameter()
    .unit("m")
    .display_unit("mm")
    .min(0.0),
    V::real(
        "gear.bore_radius",
        concat_desc!("Gear hub bore radius (fillet-foundation term, derived inertia)"),
        |m| m.geometry.gear_bore_radius,
        Some(|m, x| m.geometry.gear_bore_radius = x),
    )
    .parameter()
    .unit("m")
    .display_unit("mm")
    .min(0.0),
    // Bodies: derived from the geometry until set.
    V::real(
        "pinion.mass",
        "Pinion mass m1; until set, the steel annulus between pitch and bore radius of the current geometry",
        |m| m.mass(MassParam::PinionMass),
        Some(|m, x| m.set_mass(MassParam::PinionMass, x)),
    )
    .parameter()
    .unit("kg")
    .min(0.0),
    V::real(
        "pinion.inertia",
        "Pinion polar moment of inertia I1; until set, derived like pinion.mass",
        |m| m.mass(MassParam::PinionInertia),
        Some(|m, x| m.set_mass(MassParam::PinionInertia, x)),
    )
    .parameter()
    .unit("kg.m2")
    .min(0.0),
    V::real(
        "gear.mass",
        "Gear mass m2; until set, derived like pinion.mass",
        |m| m.mass(MassParam::GearMass),
        Some(|m, x| m.set_mass(MassParam::GearMass, x)),
    )
    .parameter()
    .unit("kg")
    .min(0.0),
    V::real(
        "gear.inertia",
        "Gear polar moment of inertia I2; until set, derived like pinion.mass",
        |m| m.mass(MassParam::GearInertia),
        Some(|m, x| m.set_mass(MassParam::GearInertia, x)),
    )
    .parameter()
    .unit("kg.m2")
    .min(0.0),
    V::real(
        "pinion.bearing_stiffness",
        "Pinion bearing stiffness along the line of action (Meng et al. 2020)",
        |m| m.dynamics.pinion_bearing_stiffness,
        Some(|m, x| m.dynamics.pinion_bearing_stiffness = x),
    )
    .parameter()
    .unit("N/m")
    .min(0.0),
    V::real(
        "gear.bearing_stiffness",
        "Gear bearing stiffness along the line of action (Meng et al. 2020)",
        |m| m.dynamics.gear_bearing_stiffness,
        Some(|m, x| m.dynamics.gear_bearing_stiffness = x),
    )
    .parameter()
    .unit("N/m")
    .min(0.0),
    V::real(
        "pinion.bearing_damping",
        "Pinion bearing damping (Meng et al. 2020)",
        |m| m.dynamics.pinion_bearing_damping,
        Some(|m, x| m.dynamics.pinion_bearing_damping = x),
    )
    .parameter()
    .unit("N.s/m")
    .min(0.0),
    V::real(
        "gear.bearing_damping",
        "Gear bearing damping (Meng et al. 2020)",
        |m| m.dynamics.gear_bearing_damping,
        Some(|m, x| m.dynamics.gear_bearing_damping = x),
    )
    .parameter()
    .unit("N.s/m")
    .min(0.0),
    V::real(
        "mesh.damping_ratio",
        "Mesh damping ratio zeta: c_m = 2 zeta sqrt(mean healthy k * m_e); may change between steps",
        |m| m.dynamics.mesh_damping_ratio,
        Some(|m, x| {
            m.dynamics.mesh_damping_ratio = x;
            m.damping_changed = true;
        }),
    )
    .tunable_parameter()
    .min(0.0),
    // Pitting of pinion tooth 0.
    // An Integer, not an FMI Enumeration: libcosim and Ecos drop Enumeration variables
    // silently, which would simulate a healthy gear whatever the user asked for.
    V::integer(
        "pitting.level",
        PITTING_LEVEL_DESCRIPTION,
        |m| m.pitting_level,
        Some(|m, x| m.pitting_level = x),
    )
    .parameter()
    .min(0.0)
    .max(3.0),
    V::real(
        "pitting.u",
        "Preset pits: centre height u of layer 1, along the tooth centre line from the base circle",
        |m| m.pit_shape.u,
        Some(|m, x| m.pit_shape.u = x),
    )
    .parameter()
    .unit("m")
    .display_unit("mm")
    .min(0.0),
    V::real(
        "pitting.a",
        "Preset pits: semi-axis a across the face width",
        |m| m.pit_shape.a,
        Some(|m, x| m.pit_shape.a = x),
    )
    .parameter()
    .unit("m")
    .display_unit("mm")
    .min(0.0),
    V::real(
        "pitting.b",
        "Preset pits: semi-axis b along the tooth height (layer 2 at u + 2b)",
        |m| m.pit_shape.b,
        Some(|m, x| m.pit_shape.b = x),
    )
    .parameter()
    .unit("m")
    .display_unit("mm")
    .min(0.0),
    V::real(
        "pitting.depth",
        "Preset pits: depth",
        |m| m.pit_shape.depth,
        Some(|m, x| m.pit_shape.depth = x),
    )
    .parameter()
    .unit("m")
    .display_unit("mm")
    .min(0.0),
    V::string(
        "pitting.custom",
        "Custom pit list overriding the preset: 'u,z,a,b,depth; ...' in mm (z across the face)",
        |m| &m.pitting_custom,
        Some(|m, x| m.pitting_custom = x.to_owned()),
    )
    .parameter(),
    // Initial state.
    V::real(
        "pinion.phi_start",
        "Pinion angle at the start time",
        |m| m.pinion_phi_start,
        Some(|m, x| m.pinion_phi_start = x),
    )
    .parameter()
    .unit("rad"),
    V::real(
        "pinion.w_start",
        "Pinion speed at the start time (gear speed follows from the ratio)",
        |m| m.pinion_w_start,
        Some(|m, x| m.pinion_w_start = x),
    )
    .parameter()
    .unit("rad/s")
    .display_unit("rpm"),
    // Numerics and sensor.
    V::real(
        "solver.max_step",
        "Internal step grid: Taylor series steps of order 12, split exactly at tooth entry/exit and pit edges",
        |m| m.dynamics.max_step,
        Some(|m, x| m.dynamics.max_step = x),
    )
    .parameter()
    .unit("s")
    .min(0.0),
    V::real(
        "sensor.cutoff",
        "Accelerometer anti-aliasing Butterworth low-pass: -3 dB frequency",
        |m| m.dynamics.sensor.cutoff,
        Some(|m, x| m.dynamics.sensor.cutoff = x),
    )
    .parameter()
    .unit("Hz")
    .min(0.0),
    V::integer(
        "sensor.order",
        "Accelerometer low-pass order (even, 2 to 8)",
        |m| i32::try_from(m.dynamics.sensor.order).unwrap_or(i32::MAX),
        Some(|m, x| m.dynamics.sensor.order = usize::try_from(x).unwrap_or(0)),
    )
    .parameter()
    .min(2.0)
    .max(8.0),
    // Profile shift, tip alteration and operating centre distance (ISO 21771 terms),
    // appended so that the value references above stay what they were.
    V::real(
        "pinion.profile_shift",
        "Profile shift coefficient x1 of the pinion (root radius r - (h_fP1* - x1)·m)",
        |m| m.geometry.pinion_profile_shift,
        Some(|m, x| m.geometry.pinion_profile_shift = x),
    )
    .parameter(),
    V::real(
        "gear.profile_shift",
        "Profile shift coefficient x2 of the gear (root radius r - (h_fP2* - x2)·m)",
        |m| m.geometry.gear_profile_shift,
        Some(|m, x| m.geometry.gear_profile_shift = x),
    )
    .parameter(),
    V::real(
        "pinion.tip_alteration",
        "Tip alteration coefficient k1 of the pinion: tip radius r + (ha* + x1 + k1)·m (negative shortens the tip)",
        |m| m.geometry.pinion_tip_alteration,
        Some(|m, x| m.geometry.pinion_tip_alteration = x),
    )
    .parameter(),
    V::real(
        "gear.tip_alteration",
        "Tip alteration coefficient k2 of the gear: tip radius r + (ha* + x2 + k2)·m (negative shortens the tip)",
        |m| m.geometry.gear_tip_alteration,
        Some(|m, x| m.geometry.gear_tip_alteration = x),
    )
    .parameter(),
    V::real(
        "centre_distance",
        "Operating centre distance a_w; 0 = the zero-backlash distance of the profile shifts (standard m(z1+z2)/2 without shift)",
        |m| m.geometry.centre_distance.unwrap_or(0.0),
        Some(|m, x| m.geometry.centre_distance = (x != 0.0).then_some(x)),
    )
    .parameter()
    .unit("m")
    .display_unit("mm")
    .min(0.0),
    // Per-gear dedendum of the basic rack profile (ISO 53 / ISO 21771), appended so that the
    // value references above stay what they were.
    V::real(
        "pinion.dedendum_coefficient",
        "Dedendum coefficient h_fP1* of the basic rack profile that cut the pinion (the cutter's addendum): root radius r - (h_fP1* - x1)·m; 0 = addendum_coefficient + clearance_coefficient",
        |m| m.geometry.pinion_dedendum_coefficient.unwrap_or(0.0),
        Some(|m, x| m.geometry.pinion_dedendum_coefficient = (x != 0.0).then_some(x)),
    )
    .parameter()
    .min(0.0),
    V::real(
        "gear.dedendum_coefficient",
        "Dedendum coefficient h_fP2* of the basic rack profile that cut the gear (the cutter's addendum): root radius r - (h_fP2* - x2)·m; 0 = addendum_coefficient + clearance_coefficient",
        |m| m.geometry.gear_dedendum_coefficient.unwrap_or(0.0),
        Some(|m, x| m.geometry.gear_dedendum_coefficient = (x != 0.0).then_some(x)),
    )
    .parameter()
    .min(0.0),
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pitting::PittingLevel;

    #[test]
    fn pitting_level_description_names_every_preset_with_its_value_and_pit_counts() {
        for (value, level) in PittingLevel::ALL.iter().enumerate() {
            let (layer1, layer2) = level.pits_per_layer();
            let counts = match (layer1, layer2) {
                (0, _) => "no pits".to_owned(),
                (n, 0) => format!("{n} pits in layer 1"),
                (n, m) => format!("{n} pits in layer 1, {m} in layer 2"),
            };
            let item = format!("{value} = {} ({counts})", level.name());
            assert!(
                PITTING_LEVEL_DESCRIPTION.contains(&item),
                "`{item}` missing from the pitting.level description"
            );
        }
        let v = &VARIABLES[crate::fmu::vr("pitting.level") as usize];
        assert_eq!(v.description, PITTING_LEVEL_DESCRIPTION);
        assert_eq!(
            (v.min, v.max),
            (Some(0.0), Some(PittingLevel::ALL.len() as f64 - 1.0))
        );
    }
}
