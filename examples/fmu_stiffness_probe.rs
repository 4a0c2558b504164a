//! Prints the TVMS engine's mesh stiffness at given pinion angles, for checking the FMU's
//! `mesh.stiffness` output from a host (the fmpy smoke test): one angle per line on stdin
//! (rad, any value), `k` in N/m on stdout with round-trip precision. Default parameters;
//! `--level healthy|slight|moderate|severe` picks the preset pit layout.
//!
//! ```text
//! printf '0\n0.1\n' | cargo run --release --example fmu_stiffness_probe -- --level severe
//! ```

use std::io::{BufRead, Write};

use anyhow::{Context, Result};
use pitted_gear_pair::geometry::{GearPair, GearPairParams};
use pitted_gear_pair::pitting::{PitLayout, PitShape, PittingLevel};
use pitted_gear_pair::tvms::{MeshStiffness, MeshStiffnessTable, TvmsOptions};

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let level = match args.as_slice() {
        [] => PittingLevel::Healthy,
        [flag, level] if flag == "--level" => {
            level.parse().map_err(|e| anyhow::anyhow!("{e:?}"))?
        }
        _ => anyhow::bail!("usage: fmu_stiffness_probe [--level healthy|slight|moderate|severe]"),
    };
    let params = GearPairParams::default();
    let pair = GearPair::new(params)?;
    let layout = PitLayout::preset(level, &PitShape::default(), params.face_width);
    let table = MeshStiffnessTable::build(&pair, &layout, &TvmsOptions::default())?;
    let mut out = std::io::stdout().lock();
    for line in std::io::stdin().lock().lines() {
        let line = line?;
        let theta: f64 = line
            .trim()
            .parse()
            .with_context(|| format!("not an angle: {line:?}"))?;
        writeln!(out, "{:e}", table.mesh_stiffness(theta))?;
    }
    Ok(())
}
