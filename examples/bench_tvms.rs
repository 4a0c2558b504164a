//! Benchmark of the TVMS engine: build time of the full-revolution table, cost of one k(θ)
//! lookup, and the table's accuracy against a converged direct computation. Prints medians.
//!
//! ```text
//! cargo run --release --example bench_tvms
//! ```

use pitted_gear_pair::geometry::{GearPair, GearPairParams};
use pitted_gear_pair::pitting::{PitLayout, PitShape, PittingLevel};
use pitted_gear_pair::tvms::{MeshStiffness, MeshStiffnessTable, TvmsOptions};
use std::f64::consts::TAU;
use std::hint::black_box;
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() -> anyhow::Result<()> {
    let pair = GearPair::new(GearPairParams::default())?;
    let options = TvmsOptions::default();
    let shape = PitShape::default();
    println!(
        "options: quadrature_nodes {}, table_step {:.3}°, margin {:.2}°",
        options.quadrature_nodes,
        options.table_step.to_degrees(),
        options.margin.to_degrees()
    );
    for level in PittingLevel::ALL {
        let layout = PitLayout::preset(level, &shape, pair.params().face_width);
        let builds: Vec<f64> = (0..31)
            .map(|_| {
                let t0 = Instant::now();
                let table = MeshStiffnessTable::build(&pair, &layout, &options);
                let dt = t0.elapsed().as_secs_f64();
                black_box(table).expect("default build succeeds");
                dt
            })
            .collect();
        let table = MeshStiffnessTable::build(&pair, &layout, &options)?;

        // Lookups at pseudo-random angles over several revolutions (no pattern to predict).
        let thetas: Vec<f64> = (0..100_000u64)
            .map(|i| {
                let x = i.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 11;
                (x as f64 / (1u64 << 53) as f64) * 4.0 * TAU - TAU
            })
            .collect();
        let lookups: Vec<f64> = (0..21)
            .map(|_| {
                let t0 = Instant::now();
                let mut sum = 0.0;
                for &th in &thetas {
                    sum += table.mesh_stiffness(black_box(th));
                }
                black_box(sum);
                t0.elapsed().as_secs_f64() / thetas.len() as f64
            })
            .collect();

        // An integrator's access pattern: θ increasing in small steps.
        let sequential: Vec<f64> = (0..21)
            .map(|_| {
                let t0 = Instant::now();
                let mut sum = 0.0;
                for i in 0..thetas.len() {
                    sum += table.mesh_stiffness(black_box(i as f64 * 1e-4));
                }
                black_box(sum);
                t0.elapsed().as_secs_f64() / thetas.len() as f64
            })
            .collect();

        // Accuracy against the direct computation with 64 Gauss nodes per piece.
        let converged = MeshStiffnessTable::build(
            &pair,
            &layout,
            &TvmsOptions {
                quadrature_nodes: 64,
                ..options
            },
        )?;
        let worst = (0..20_000)
            .map(|i| i as f64 * TAU / 20_000.0 + 1e-7)
            .map(|th| {
                let k = table.mesh_stiffness(th);
                let reference: f64 = converged
                    .breakdown(th)
                    .iter()
                    .map(|b| b.compliance.stiffness())
                    .sum();
                ((k - reference) / reference).abs()
            })
            .fold(0.0, f64::max);
        println!(
            "{level:>8}: build median {:.2} ms (min {:.2}), k(θ) median {:.1} ns random / {:.1} ns sequential, max rel error vs converged {worst:.2e}, mean k {:.6e} N/m",
            median(builds.clone()) * 1e3,
            builds.iter().copied().fold(f64::INFINITY, f64::min) * 1e3,
            median(lookups) * 1e9,
            median(sequential) * 1e9,
            table.mean_stiffness()
        );
    }
    Ok(())
}
