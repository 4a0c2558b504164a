//! The worked example "calculation of profile shifted spur gears" of the KHK Gear Technical
//! Reference (KHK Kohara Gear Industry; the same example is in SDP/SI, "Elements of Metric
//! Gear Technology"), shared by the geometry tests.

use pitted_gear_pair::geometry::GearPairParams;

/// Its centre distance modification coefficient y = (a_w − a)/m.
pub const WORKING_CENTRE_DISTANCE_FACTOR: f64 = 0.83329;

/// Its tabulated root diameters d_f1, d_f2, mm: r − (ha* + c* − x)·m with ha* + c* = 1.25.
pub const ROOT_DIAMETERS_MM: [f64; 2] = [32.100, 66.660];

/// m = 3 mm, α0 = 20°, z = 12/24, x = 0.6/0.36, the standard rack (ha* = 1, c* = 0.25), tips
/// shortened to keep the standard clearance (h_a1 = (1 + y − x2) m, h_a2 = (1 + y − x1) m, i.e.
/// k = y − (x1 + x2)); bores of this project's choosing (the example has none).
pub fn params() -> GearPairParams {
    let k = WORKING_CENTRE_DISTANCE_FACTOR - (0.6 + 0.36);
    GearPairParams {
        pinion_teeth: 12,
        gear_teeth: 24,
        module: 3e-3,
        pinion_profile_shift: 0.6,
        gear_profile_shift: 0.36,
        pinion_tip_alteration: k,
        gear_tip_alteration: k,
        pinion_bore_radius: 8e-3,
        gear_bore_radius: 20e-3,
        ..GearPairParams::default()
    }
}
