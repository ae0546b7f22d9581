//! Native benchmarks of grid evaluation: every scenario of issue 3 in each build (the culled
//! kernel, and the exact global sum with tolerance 0). `make bench` runs these, then the same
//! scenarios in headless Chromium, and prints one table.

mod scenarios;

use criterion::{criterion_group, criterion_main, Criterion};
use raglines::{Smoothness, Surface};
use std::hint::black_box;
use std::io::Write;

/// The exact sum of the 30,000-edge scenarios would take seconds per grid: above this many
/// pairs, the exact build is timed on a coarser grid and reported per pair.
const EXACT_PAIRS_LIMIT: u64 = 300_000_000;

fn bench(c: &mut Criterion) {
    scenarios::enter_repository_root();
    let all = scenarios::all();
    std::fs::create_dir_all("target/bench").unwrap();
    let json: Vec<_> = all.iter().map(|s| s.to_json()).collect();
    std::fs::write(
        "target/bench/scenarios.json",
        serde_json::to_string(&json).unwrap(),
    )
    .unwrap();
    let mut meta = std::fs::File::create("target/bench/native-pairs.tsv").unwrap();
    let mut group = c.benchmark_group("grid");
    group
        .sample_size(10)
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(2));
    for s in &all {
        for (build, tolerance) in [("culled", raglines::DEFAULT_TOLERANCE), ("exact", 0.0)] {
            let mut surface =
                Surface::new(s.lines.clone(), Smoothness::new(s.sigma).unwrap()).unwrap();
            surface.set_tolerance(tolerance).unwrap();
            let mut grid = s.grid;
            if tolerance == 0.0 {
                while (grid.0 * grid.1 * s.lines.len()) as u64 > EXACT_PAIRS_LIMIT {
                    grid = (grid.0 / 2, grid.1 / 2);
                }
            }
            let pairs = surface.evaluate_grid(grid.0, grid.1).unwrap().pairs;
            let id = format!("{}/{}/{}/{}", s.name, s.sigma, build, grid.0);
            writeln!(
                meta,
                "{id}\t{}\t{}\t{}x{}\t{}",
                s.name,
                s.lines.len(),
                grid.0,
                grid.1,
                pairs
            )
            .unwrap();
            group.bench_function(&id, |b| {
                b.iter(|| black_box(surface.evaluate_grid(grid.0, grid.1).unwrap()))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
