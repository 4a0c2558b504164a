//! Time-varying mesh stiffness of the default (reconstructed) 18/47 pair over one pinion
//! revolution, as CSV on stdout (`theta_deg,mesh_stiffness`, N/m), and optionally the
//! paper-style figures.
//!
//! ```text
//! cargo run --release --example tvms -- --level severe --step-deg 0.1
//! cargo run --release --example tvms -- --level slight --u 2.1 --a 0.4 --plot target/tvms.png
//! cargo run --release --example tvms -- --plot target/tvms.png --sweeps target/
//! cargo run --release --example tvms -- --geometry paper-fitted --level severe
//! cargo run --release --example tvms -- --x1 0.3 --x2 -0.1 --k2 -0.05 --centre-distance 114.5
//! cargo run --release --example tvms -- --hf1 1.3 --hf2 1.4
//! ```
//!
//! `--geometry` picks the standard defaults or the paper-fitted calibration
//! (`GearPairParams::paper_fitted`); `--x1`, `--x2`, `--k1`, `--k2`, `--hf1`, `--hf2` and
//! `--centre-distance` (mm; omitted = zero backlash) then override its profile shifts, tip
//! alterations, dedendum coefficients (omitted = ha* + c*) and operating centre distance.
//!
//! `--plot` draws the TVMS of the four levels over the pitted tooth's engagement
//! [0°, ε·360°/z1] with a Δk panel; `--sweeps DIR` writes `tvms_sweep_{u,a,b}.png` (Δk of the
//! `--sweep-level` preset for several u, a and b: the paper's three sensitivity studies).

use anyhow::{Context, Result, anyhow, bail};
use clap::Parser;
use clap::ValueEnum;
use pitted_gear_pair::geometry::{GearPair, GearPairParams};
use pitted_gear_pair::pitting::{PitLayout, PitShape, PittingLevel};
use pitted_gear_pair::tvms::{MeshStiffness, MeshStiffnessTable, TvmsOptions};
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::io::Write;
use std::path::{Path, PathBuf};

#[derive(Parser, Debug)]
#[command(about = "TVMS of the pitted 18/47 spur gear pair (CSV on stdout)")]
struct Args {
    /// Pitting level of pinion tooth 0.
    #[arg(long, default_value = "healthy")]
    level: PittingLevel,
    /// Angle step of the CSV, degrees of pinion rotation.
    #[arg(long, default_value_t = 0.1)]
    step_deg: f64,
    /// Pit layer-1 centre height u above the base-circle root point, mm.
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
    /// Custom pit layout "u,z,a,b,depth; ..." in mm (overrides --level and the pit sizes).
    #[arg(long)]
    pits: Option<String>,
    /// Model the base/root circle mismatch (off in the target paper).
    #[arg(long)]
    mismatch: bool,
    /// Draw the four levels over the pitted tooth's engagement, with a Δk panel, to this PNG.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Write the u, a and b sweep figures into this directory.
    #[arg(long)]
    sweeps: Option<PathBuf>,
    /// Preset used by the sweep figures.
    #[arg(long, default_value = "slight")]
    sweep_level: PittingLevel,
    /// Base geometry: the standard defaults or the paper-fitted calibration.
    #[arg(long, value_enum, default_value_t = Geometry::Standard)]
    geometry: Geometry,
    /// Profile shift coefficient x1 of the pinion (overrides the base geometry's).
    #[arg(long, allow_hyphen_values = true)]
    x1: Option<f64>,
    /// Profile shift coefficient x2 of the gear.
    #[arg(long, allow_hyphen_values = true)]
    x2: Option<f64>,
    /// Tip alteration coefficient k1 of the pinion (tip radius r + (ha* + x1 + k1)·m).
    #[arg(long, allow_hyphen_values = true)]
    k1: Option<f64>,
    /// Tip alteration coefficient k2 of the gear.
    #[arg(long, allow_hyphen_values = true)]
    k2: Option<f64>,
    /// Dedendum coefficient h_fP1* of the pinion's basic rack profile (root radius
    /// r − (h_fP1* − x1)·m; omitted: ha* + c*).
    #[arg(long)]
    hf1: Option<f64>,
    /// Dedendum coefficient h_fP2* of the gear's basic rack profile (omitted: ha* + c*).
    #[arg(long)]
    hf2: Option<f64>,
    /// Operating centre distance, mm (omitted: the zero-backlash distance of the shifts).
    #[arg(long)]
    centre_distance: Option<f64>,
}

/// The base parameter set of `--geometry`.
#[derive(Clone, Copy, Debug, ValueEnum)]
enum Geometry {
    /// The defaults (the reconstruction of the paper's Table 1, standard teeth).
    Standard,
    /// The defaults with the tips fitted to the paper's four angles.
    PaperFitted,
}

impl Args {
    fn params(&self) -> GearPairParams {
        let mut p = match self.geometry {
            Geometry::Standard => GearPairParams::default(),
            Geometry::PaperFitted => GearPairParams::paper_fitted(),
        };
        for (slot, value) in [
            (&mut p.pinion_profile_shift, self.x1),
            (&mut p.gear_profile_shift, self.x2),
            (&mut p.pinion_tip_alteration, self.k1),
            (&mut p.gear_tip_alteration, self.k2),
        ] {
            if let Some(v) = value {
                *slot = v;
            }
        }
        if self.hf1.is_some() {
            p.pinion_dedendum_coefficient = self.hf1;
        }
        if self.hf2.is_some() {
            p.gear_dedendum_coefficient = self.hf2;
        }
        if let Some(mm) = self.centre_distance {
            p.centre_distance = Some(mm * 1e-3);
        }
        p
    }
}

fn main() -> Result<()> {
    let args = Args::parse();
    if !(args.step_deg.is_finite() && args.step_deg > 0.0 && args.step_deg <= 360.0) {
        bail!("--step-deg must be in (0, 360], got {}", args.step_deg);
    }
    let pair = GearPair::new(args.params())?;
    let options = TvmsOptions {
        base_root_mismatch: args.mismatch,
        ..TvmsOptions::default()
    };
    let shape = PitShape {
        u: args.u * 1e-3,
        a: args.a * 1e-3,
        b: args.b * 1e-3,
        depth: args.depth * 1e-3,
    };
    let face = pair.params().face_width;
    let layout = match &args.pits {
        Some(text) => text.parse::<PitLayout>()?,
        None => PitLayout::preset(args.level, &shape, face),
    };
    let table = MeshStiffnessTable::build(&pair, &layout, &options)?;

    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    writeln!(out, "theta_deg,mesh_stiffness")?;
    let steps = (360.0 / args.step_deg - 1e-9).ceil() as usize;
    for i in 0..steps {
        let deg = i as f64 * args.step_deg;
        writeln!(out, "{deg},{}", table.mesh_stiffness(deg.to_radians()))?;
    }
    out.flush()?;

    if args.plot.is_some() || args.sweeps.is_some() {
        plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular())
            .map_err(|_| anyhow!("the embedded DejaVu Sans font did not load"))?;
    }
    if let Some(path) = &args.plot {
        let curves = PittingLevel::ALL
            .iter()
            .map(|&level| {
                let t = MeshStiffnessTable::build(
                    &pair,
                    &PitLayout::preset(level, &shape, face),
                    &options,
                )?;
                Ok((level.to_string(), t))
            })
            .collect::<Result<Vec<_>>>()?;
        let end = pair.engagement_angle().to_degrees();
        let title = format!(
            "TVMS of the pitted tooth's engagement (u = {} mm, a = {} mm, b = {} mm, δ = {} mm)",
            args.u, args.a, args.b, args.depth
        );
        draw_levels(path, &title, &curves, (0.0, end), &pair, &shape)
            .with_context(|| format!("drawing {}", path.display()))?;
        eprintln!("wrote {}", path.display());
    }
    if let Some(dir) = &args.sweeps {
        std::fs::create_dir_all(dir)?;
        let sweeps: [(&str, &str, Vec<f64>); 3] = [
            ("u", "centre height u", vec![1.7, 1.9, 2.1, 2.3]),
            ("a", "semi-axis a (width)", vec![0.1, 0.2, 0.3, 0.4, 0.5]),
            ("b", "semi-axis b (height)", vec![0.1, 0.15, 0.2, 0.25, 0.3]),
        ];
        for (key, label, values) in sweeps {
            let mut curves = Vec::new();
            for v in values {
                let mut s = shape;
                match key {
                    "u" => s.u = v * 1e-3,
                    "a" => s.a = v * 1e-3,
                    _ => s.b = v * 1e-3,
                }
                let t = MeshStiffnessTable::build(
                    &pair,
                    &PitLayout::preset(args.sweep_level, &s, face),
                    &options,
                )?;
                curves.push((format!("{key} = {v} mm"), t));
            }
            let healthy = MeshStiffnessTable::build(&pair, &PitLayout::healthy(), &options)?;
            let path = dir.join(format!("tvms_sweep_{key}.png"));
            let title = format!(
                "Sensitivity to the pit {label}: {} pitting, other pit sizes at their defaults",
                args.sweep_level
            );
            draw_sweep(&path, &title, &healthy, &curves, (12.0, 26.0))
                .with_context(|| format!("drawing {}", path.display()))?;
            eprintln!("wrote {}", path.display());
        }
    }
    Ok(())
}

type Curves = [(String, MeshStiffnessTable)];

fn sample(t: &MeshStiffnessTable, (lo, hi): (f64, f64), n: usize) -> Vec<(f64, f64)> {
    // Open ends, so the curve shows the branch inside the engagement, not the next segment.
    (0..=n)
        .map(|i| {
            let deg = lo + (hi - lo) * (i as f64 / n as f64).clamp(1e-7, 1.0 - 1e-7);
            (deg, t.mesh_stiffness(deg.to_radians()))
        })
        .collect()
}

/// (θ, (k − k_ref)/10⁶) for two samplings on the same θ grid.
fn difference(k: &[(f64, f64)], reference: &[(f64, f64)]) -> Vec<(f64, f64)> {
    k.iter()
        .zip(reference)
        .map(|(p, q)| (p.0, (p.1 - q.1) / 1e6))
        .collect()
}

const N: usize = 4000;

/// Distinguishable on white (no yellow).
const SWEEP_COLOURS: [RGBColor; 6] = [
    RGBColor(0, 90, 200),
    RGBColor(230, 120, 0),
    RGBColor(0, 150, 60),
    RGBColor(200, 0, 40),
    RGBColor(120, 60, 170),
    RGBColor(90, 60, 30),
];

const DK_LABEL: &str = "Δk = k − k_healthy (10⁶ N/m)";

/// One curve of a panel.
struct Series<'a> {
    name: &'a str,
    points: Vec<(f64, f64)>,
    colour: RGBColor,
    width: u32,
}

/// A panel with θ1 in degrees on x, the series drawn in order (later on top), dashed vertical
/// marks, and a legend.
fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    range: (f64, f64),
    y_desc: &str,
    series: &[Series],
    marks: &[f64],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let (lo, hi) = series
        .iter()
        .flat_map(|s| s.points.iter())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.1), b.max(p.1))
        });
    let (lo, hi) = if hi > 0.0 && lo > 0.0 {
        (lo, hi)
    } else {
        (lo.min(0.0), hi.max(0.0))
    };
    let pad = 0.06 * (hi - lo).max(1e-3);
    let y = (lo - pad)..(hi + pad);
    let mut chart = ChartBuilder::on(area)
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(90)
        .build_cartesian_2d(range.0..range.1, y.clone())?;
    chart
        .configure_mesh()
        .x_desc("pinion angle θ1 (°)")
        .y_desc(y_desc)
        .label_style(("sans-serif", 20))
        .axis_desc_style(("sans-serif", 22))
        .draw()?;
    for s in series {
        let colour = s.colour;
        chart
            .draw_series(LineSeries::new(
                s.points.iter().copied(),
                colour.stroke_width(s.width),
            ))?
            .label(s.name)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 25, y)], colour.stroke_width(3))
            });
    }
    for &m in marks {
        chart.draw_series(DashedLineSeries::new(
            [(m, y.start), (m, y.end)],
            6,
            4,
            BLACK.mix(0.5).stroke_width(1),
        ))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font(("sans-serif", 20))
        .draw()?;
    Ok(())
}

fn draw_levels(
    path: &Path,
    title: &str,
    curves: &Curves,
    range: (f64, f64),
    pair: &GearPair,
    shape: &PitShape,
) -> Result<()> {
    // A user naming out/figs/tvms.png expects the folder to appear, as --sweeps does.
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    let root = BitMapBackend::new(path, (1400, 1050)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 26))?;
    let (top, bottom) = root.split_vertically(620);
    let data: Vec<Vec<(f64, f64)>> = curves.iter().map(|(_, t)| sample(t, range, N)).collect();
    let colours = [BLACK, BLUE, RGBColor(0, 150, 0), RED];
    // Severest first and widest, mildest on top, so identical curves (moderate = severe in
    // layer 1) both stay visible.
    let k: Vec<Series> = curves
        .iter()
        .zip(&data)
        .enumerate()
        .rev()
        .map(|(i, ((name, _), d))| Series {
            name,
            points: d.iter().map(|p| (p.0, p.1 / 1e8)).collect(),
            colour: colours[i % colours.len()],
            width: 1 + i as u32,
        })
        .collect();
    draw_panel(&top, range, "mesh stiffness k (10⁸ N/m)", &k, &[])?;
    let dk: Vec<Series> = curves
        .iter()
        .zip(&data)
        .enumerate()
        .skip(1)
        .rev()
        .map(|(i, ((name, _), d))| Series {
            name,
            points: difference(d, &data[0]),
            colour: colours[i % colours.len()],
            width: 2 * i as u32,
        })
        .collect();
    // Where the contact height crosses u − b, u + b and u + 3b (the pit layers' edges).
    let marks: Vec<f64> = [-1.0, 1.0, 3.0]
        .iter()
        .filter_map(|k| pair.pinion_angle_at_contact_height(shape.u + k * shape.b))
        .map(f64::to_degrees)
        .collect();
    draw_panel(&bottom, range, DK_LABEL, &dk, &marks)?;
    root.present()?;
    Ok(())
}

fn draw_sweep(
    path: &Path,
    title: &str,
    healthy: &MeshStiffnessTable,
    curves: &Curves,
    range: (f64, f64),
) -> Result<()> {
    let root = BitMapBackend::new(path, (1400, 700)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 24))?;
    let h = sample(healthy, range, N);
    let dk: Vec<Series> = curves
        .iter()
        .enumerate()
        .map(|(i, (name, t))| Series {
            name,
            points: difference(&sample(t, range, N), &h),
            colour: SWEEP_COLOURS[i % SWEEP_COLOURS.len()],
            width: 2,
        })
        .collect();
    draw_panel(&root, range, DK_LABEL, &dk, &[])?;
    root.present()?;
    Ok(())
}
