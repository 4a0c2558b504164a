//! Geometry and pit-window facts of the default (reconstructed) 18/47 pair, as one JSON object
//! on stdout, for the report generator (`bash scripts/report.sh`): the report quotes these
//! numbers next to the target paper's instead of typing them in.
//!
//! ```sh
//! cargo run --release --example report_facts -- --u 1.9 --a 0.3 --b 0.2 --depth 0.4
//! ```
//!
//! Angles are pinion angles θ1 in degrees from the pitted tooth's entry into contact; the pit
//! window edges are the θ1 at which the contact height on that tooth (along the tooth centre
//! line from the base-circle root point, the pits' convention) equals u − b, u + b (where
//! layers 1 and 2 touch) and u + 3b (top of layer 2).
//!
//! `geometry_sets` sets the standard geometry (the defaults, used for every figure and
//! spectrum) beside the paper-fitted calibration (`GearPairParams::paper_fitted`: shortened tips
//! fitted to the paper's four angles) and the fit with the module freed as well, each with its
//! angles and the fit's residuals (docs/geometry.md, "The paper-fitted set").

use anyhow::{Context, Result};
use clap::Parser;
use pitted_gear_pair::geometry::{
    GearPair, GearPairParams, PAPER_PIT_WINDOW, fit_to_paper_angles, paper_angle_residuals,
};
use pitted_gear_pair::pitting::{PitLayout, PitShape, PittingLevel};
use pitted_gear_pair::tvms::{MeshStiffness, MeshStiffnessTable, TvmsOptions};

#[derive(Parser, Debug)]
#[command(about = "Geometry and pit-window facts as JSON, for the report")]
struct Args {
    /// Pit centre height u of layer 1 above the base-circle root point, mm.
    #[arg(long, default_value_t = 1.9)]
    u: f64,
    /// Pit semi-axis a across the face width, mm.
    #[arg(long, default_value_t = 0.3)]
    a: f64,
    /// Pit semi-axis b along the tooth height, mm.
    #[arg(long, default_value_t = 0.2)]
    b: f64,
    /// Pit depth, mm.
    #[arg(long, default_value_t = 0.4)]
    depth: f64,
}

fn main() -> Result<()> {
    let args = Args::parse();
    let params = GearPairParams::default();
    let pair = GearPair::new(params).context("default geometry")?;
    let shape = PitShape {
        u: args.u * 1e-3,
        a: args.a * 1e-3,
        b: args.b * 1e-3,
        depth: args.depth * 1e-3,
    };
    let angle_at = |height_mm: f64| -> Result<f64> {
        pair.pinion_angle_at_contact_height(height_mm * 1e-3)
            .map(f64::to_degrees)
            .with_context(|| format!("no flank point at height {height_mm} mm"))
    };

    // Where the layers touch the pit width is zero, but the beam terms still see the pits below
    // the contact point: the reduction there is sampled exactly, not off a table of angles
    // (the width has square-root edges, so a neighbouring sample would overstate it).
    let touch = angle_at(args.u + args.b)?.to_radians();
    let k_healthy =
        MeshStiffnessTable::build(&pair, &PitLayout::healthy(), &TvmsOptions::default())
            .context("healthy TVMS")?
            .mesh_stiffness(touch);
    let mut mean = Vec::new();
    let mut pits = Vec::new();
    let mut at_touch = Vec::new();
    for level in PittingLevel::ALL {
        let (layer1, layer2) = level.pits_per_layer();
        pits.push(format!("\"{level}\": [{layer1}, {layer2}]"));
        let layout = PitLayout::preset(level, &shape, params.face_width);
        let table = MeshStiffnessTable::build(&pair, &layout, &TvmsOptions::default())
            .with_context(|| format!("{level} TVMS"))?;
        mean.push(format!("\"{level}\": {:e}", table.mean_stiffness()));
        let k = table.mesh_stiffness(touch);
        at_touch.push(format!("\"{level}\": {:e}", (k_healthy - k) / k_healthy));
    }

    let fields = [
        ("pinion_teeth", f64::from(params.pinion_teeth)),
        ("gear_teeth", f64::from(params.gear_teeth)),
        ("module_mm", params.module * 1e3),
        ("pressure_angle_deg", params.pressure_angle.to_degrees()),
        ("addendum_coefficient", params.addendum_coefficient),
        ("clearance_coefficient", params.clearance_coefficient),
        (
            "pinion_dedendum_coefficient",
            pair.pinion().dedendum_coefficient(),
        ),
        (
            "gear_dedendum_coefficient",
            pair.gear().dedendum_coefficient(),
        ),
        ("pinion_root_radius_mm", pair.pinion().root_radius() * 1e3),
        ("gear_root_radius_mm", pair.gear().root_radius() * 1e3),
        ("face_width_mm", params.face_width * 1e3),
        ("youngs_modulus_pa", params.youngs_modulus),
        ("poisson_ratio", params.poisson_ratio),
        ("pinion_bore_radius_mm", params.pinion_bore_radius * 1e3),
        ("gear_bore_radius_mm", params.gear_bore_radius * 1e3),
        ("pinion_pitch_radius_mm", pair.pinion().pitch_radius() * 1e3),
        ("pinion_base_radius_mm", pair.pinion().base_radius() * 1e3),
        ("contact_ratio", pair.contact_ratio()),
        ("mesh_pitch_deg", pair.mesh_pitch_angle().to_degrees()),
        ("engagement_deg", pair.engagement_angle().to_degrees()),
        (
            "double_contact_deg",
            pair.double_contact_angle().to_degrees(),
        ),
        ("pitch_point_deg", pair.pitch_point_angle().to_degrees()),
        ("u_mm", args.u),
        ("a_mm", args.a),
        ("b_mm", args.b),
        ("depth_mm", args.depth),
        ("theta_u_minus_b_deg", angle_at(args.u - args.b)?),
        ("theta_u_plus_b_deg", angle_at(args.u + args.b)?),
        ("theta_u_plus_3b_deg", angle_at(args.u + 3.0 * args.b)?),
    ];
    let mut out: Vec<String> = fields
        .iter()
        .map(|(name, value)| format!("\"{name}\": {value:e}"))
        .collect();
    out.push(format!("\"mean_stiffness\": {{{}}}", mean.join(", ")));
    out.push(format!("\"pits_per_layer\": {{{}}}", pits.join(", ")));
    out.push(format!(
        "\"reduction_at_touch\": {{{}}}",
        at_touch.join(", ")
    ));
    out.push(format!("\"geometry_sets\": {}", geometry_sets()?));
    println!("{{{}}}", out.join(", "));
    Ok(())
}

/// The standard, the paper-fitted and the free-module fitted geometry as a JSON object.
fn geometry_sets() -> Result<String> {
    let free = fit_to_paper_angles(&GearPairParams::default(), true).context("free-module fit")?;
    let sets = [
        (
            "standard",
            GearPairParams::default(),
            "the defaults: every figure, spectrum and the FMU",
        ),
        (
            "paper_fitted",
            GearPairParams::paper_fitted(),
            "calibration: tips fitted to the paper's four angles, module 3.5 mm kept",
        ),
        (
            "fitted_free_module",
            free.params,
            "calibration with the module freed as well (then u = 1.9 mm is off the pitch line)",
        ),
    ];
    let mut items = Vec::new();
    for (name, params, use_) in sets {
        let pair = GearPair::new(params).with_context(|| format!("{name} geometry"))?;
        let residuals = paper_angle_residuals(&params)?;
        let angles: Vec<String> = PAPER_PIT_WINDOW
            .iter()
            .map(|&(h, _)| {
                pair.pinion_angle_at_contact_height(h)
                    .map(|t| format!("{:e}", t.to_degrees()))
                    .context("pit height off the flank")
            })
            .collect::<Result<_>>()?;
        let rms = (residuals.iter().map(|r| r * r).sum::<f64>() / 4.0).sqrt();
        let max = residuals.iter().fold(0.0f64, |a, r| a.max(r.abs()));
        let fields = [
            ("module_mm", params.module * 1e3),
            ("pinion_tip_alteration", params.pinion_tip_alteration),
            ("gear_tip_alteration", params.gear_tip_alteration),
            (
                "pinion_addendum",
                params.addendum_coefficient + params.pinion_tip_alteration,
            ),
            (
                "gear_addendum",
                params.addendum_coefficient + params.gear_tip_alteration,
            ),
            ("contact_ratio", pair.contact_ratio()),
            ("engagement_deg", pair.engagement_angle().to_degrees()),
            ("residual_rms_deg", rms),
            ("residual_max_deg", max),
        ];
        let mut body: Vec<String> = fields
            .iter()
            .map(|(k, v)| format!("\"{k}\": {v:e}"))
            .collect();
        body.push(format!("\"pit_window_deg\": [{}]", angles.join(", ")));
        body.push(format!(
            "\"residuals_deg\": [{}]",
            residuals.map(|r| format!("{r:e}")).join(", ")
        ));
        body.push(format!("\"use\": \"{use_}\""));
        items.push(format!("\"{name}\": {{{}}}", body.join(", ")));
    }
    Ok(format!("{{{}}}", items.join(", ")))
}
