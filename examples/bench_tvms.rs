//! Benchmark of the TVMS engine: build time of the full-revolution table, cost of one k(θ)
//! lookup, and the table's accuracy against a converged direct computation. Prints medians.
//!
//! Times are this thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`), so time slices lost to other
//! processes on a shared machine do not count; the wall-clock medians are printed too.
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

/// This thread's CPU time, s.
fn cpu_time() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec; the clock id is a constant libc defines.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID) failed");
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

/// (CPU seconds, wall seconds) of one run of `f`.
fn timed(mut f: impl FnMut()) -> (f64, f64) {
    let (c0, w0) = (cpu_time(), Instant::now());
    f();
    (cpu_time() - c0, w0.elapsed().as_secs_f64())
}

/// Medians of the CPU and the wall times.
fn medians(runs: &[(f64, f64)]) -> (f64, f64) {
    (
        median(runs.iter().map(|r| r.0).collect()),
        median(runs.iter().map(|r| r.1).collect()),
    )
}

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
        let builds: Vec<(f64, f64)> = (0..31)
            .map(|_| {
                timed(|| {
                    let table = MeshStiffnessTable::build(&pair, &layout, &options);
                    black_box(table).expect("default build succeeds");
                })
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
        let per_call = |r: (f64, f64)| (r.0 / thetas.len() as f64, r.1 / thetas.len() as f64);
        let lookups: Vec<(f64, f64)> = (0..21)
            .map(|_| {
                per_call(timed(|| {
                    let mut sum = 0.0;
                    for &th in &thetas {
                        sum += table.mesh_stiffness(black_box(th));
                    }
                    black_box(sum);
                }))
            })
            .collect();

        // An integrator's access pattern: θ increasing in small steps.
        let sequential: Vec<(f64, f64)> = (0..21)
            .map(|_| {
                per_call(timed(|| {
                    let mut sum = 0.0;
                    for i in 0..thetas.len() {
                        sum += table.mesh_stiffness(black_box(i as f64 * 1e-4));
                    }
                    black_box(sum);
                }))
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
        let (build_cpu, build_wall) = medians(&builds);
        let (random_cpu, random_wall) = medians(&lookups);
        let (seq_cpu, seq_wall) = medians(&sequential);
        println!(
            "{level:>8}: build {:.2} ms cpu ({:.2} wall) | k(θ) random {:.1} ns cpu ({:.1} wall), \
             sequential {:.1} ns cpu ({:.1} wall) | max rel error vs converged {worst:.2e} | \
             mean k {:.6e} N/m",
            build_cpu * 1e3,
            build_wall * 1e3,
            random_cpu * 1e9,
            random_wall * 1e9,
            seq_cpu * 1e9,
            seq_wall * 1e9,
            table.mean_stiffness()
        );
    }
    Ok(())
}
