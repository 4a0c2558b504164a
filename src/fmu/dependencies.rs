//! What each output of the gear FMU depends on right after initialization, for
//! `<ModelStructure><InitialUnknowns dependencies>`.
//!
//! Declared because the FMI default ("depends on every known") makes a master see an
//! algebraic loop where there is none: motor and load read `pinion.w` and `gear.w`, which at
//! initialization depend on `pinion.w_start` and the tooth numbers only, not on the torques
//! the motor and load feed back. The lists follow `GearDynamics::initialize`: the static mesh
//! force from the input torques and the inertias, the bearing deflections it causes, the mesh
//! deflection it causes at the start angle's stiffness, and the accelerations at that state.
//! A test perturbs every known and checks that whatever changes is declared here.

/// Tooth numbers and the parameters of the base circles (and so of the speed ratio).
const BASE_CIRCLES: [&str; 4] = ["pinion.teeth", "gear.teeth", "module", "pressure_angle"];

/// Where the contacts lie: the base circles, the tip circles and the operating centre distance.
const CONTACT: [&str; 10] = [
    "pinion.teeth",
    "gear.teeth",
    "module",
    "pressure_angle",
    "addendum_coefficient",
    "pinion.profile_shift",
    "gear.profile_shift",
    "pinion.tip_alteration",
    "gear.tip_alteration",
    "centre_distance",
];

/// The mesh stiffness at the start angle: the tooth geometry, material and pits, and the root
/// circles and bores (the fillet-foundation term sees the gear body from the root down to the
/// bore).
const STIFFNESS: [&str; 24] = [
    "pinion.teeth",
    "gear.teeth",
    "module",
    "pressure_angle",
    "addendum_coefficient",
    "pinion.profile_shift",
    "gear.profile_shift",
    "pinion.tip_alteration",
    "gear.tip_alteration",
    "centre_distance",
    "clearance_coefficient",
    "pinion.dedendum_coefficient",
    "gear.dedendum_coefficient",
    "face_width",
    "youngs_modulus",
    "poisson_ratio",
    "pinion.bore_radius",
    "gear.bore_radius",
    "pitting.level",
    "pitting.u",
    "pitting.a",
    "pitting.b",
    "pitting.depth",
    "pitting.custom",
];

/// The polar inertias, and what they follow until set (pitch circle, bore, face, density).
const INERTIAS: [&str; 6] = [
    "pinion.inertia",
    "gear.inertia",
    "density",
    "pinion.bore_radius",
    "gear.bore_radius",
    "face_width",
];

/// The masses and what they follow until set.
const MASSES: [&str; 6] = [
    "pinion.mass",
    "gear.mass",
    "density",
    "pinion.bore_radius",
    "gear.bore_radius",
    "face_width",
];

/// The static mesh force: the input torques shared out by the inertias.
const FORCE: [&str; 2] = ["pinion.tau", "gear.tau"];

/// The knowns that initial unknown `unknown` depends on, `None` for a name that is not one.
pub(super) fn initial_unknown_dependencies(unknown: &str) -> Option<Vec<&'static str>> {
    let force = [&FORCE[..], &BASE_CIRCLES, &INERTIAS].concat();
    // The transmission error is read back from the state, r_b1·θ1 − r_b2·θ2 + y1 − y2, so
    // it carries the bearing deflections too.
    let deflection = [
        &force[..],
        &STIFFNESS,
        &[
            "pinion.phi_start",
            "pinion.bearing_stiffness",
            "gear.bearing_stiffness",
        ],
    ]
    .concat();
    // The mesh force adds the damping term c_m·dδ/dt: c_m follows the mean healthy stiffness
    // and the equivalent mass, dδ/dt the start speeds (zero in exact arithmetic, not in
    // floating point).
    let mesh_force = [
        &deflection[..],
        &MASSES,
        &["mesh.damping_ratio", "pinion.w_start"],
    ]
    .concat();
    let mut names = match unknown {
        "pinion.phi" => vec!["pinion.phi_start"],
        "pinion.w" => vec!["pinion.w_start"],
        "gear.w" => vec!["pinion.w_start", "pinion.teeth", "gear.teeth"],
        "pinion.v_y" | "gear.v_y" => vec![],
        "pinion.y" => [&force[..], &["pinion.bearing_stiffness"]].concat(),
        "gear.y" => [&force[..], &["gear.bearing_stiffness"]].concat(),
        "gear.phi" | "mesh.dte" => deflection,
        "mesh.stiffness" => [&STIFFNESS[..], &["pinion.phi_start"]].concat(),
        "mesh.pairs_in_contact" => [&CONTACT[..], &["pinion.phi_start"]].concat(),
        // The accelerations balance the mesh force against the bearings (stiffnesses already
        // in, masses already in; the bearing dampers act on speeds that start at zero).
        "mesh.force" | "pinion.a_y" | "gear.a_y" => mesh_force,
        // The filter starts at rest on the pinion's acceleration.
        "sensor.a_y" => [&mesh_force[..], &["sensor.cutoff", "sensor.order"]].concat(),
        _ => return None,
    };
    names.sort_unstable();
    names.dedup();
    Some(names)
}
