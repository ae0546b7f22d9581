//! One scenario, a fixed number of times, for instruction counts under callgrind:
//! `cargo bench --bench profile --no-run`, then
//! `valgrind --tool=callgrind target/release/deps/profile-* <name> <sigma index> <runs>`.
//! Prints the tile statistics of one evaluation.

mod scenarios;

use raglines::sphere::{SphereKernel, SphereScratch};
use raglines::tiles::{for_each_sample, Kernel};
use raglines::{grid, kernel::Prepared, Smoothness, Surface, Topology, DEFAULT_TOLERANCE};
use std::hint::black_box;

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let name = args.first().map_or("table1", String::as_str);
    if name == "json" {
        // The scenarios for benches/browser.mjs, without running the criterion benches.
        let json: Vec<_> = scenarios::all().iter().map(|s| s.to_json()).collect();
        std::fs::create_dir_all("target/bench").unwrap();
        let text = serde_json::to_string(&json).unwrap();
        std::fs::write("target/bench/scenarios.json", text).unwrap();
        return;
    }
    let index: usize = args.get(1).map_or(0, |a| a.parse().unwrap());
    let runs: usize = args.get(2).map_or(1, |a| a.parse().unwrap());
    let scenario = scenarios::all()
        .into_iter()
        .filter(|s| s.name == name)
        .nth(index)
        .expect("no such scenario");
    let smoothness = Smoothness::new(scenario.sigma).unwrap();
    let (nu, nv) = scenario.grid;
    let topology = scenario.lines.topology();
    let us: Vec<f64> = grid::axis(nu, topology.periodic_u()).collect();
    let vs: Vec<f64> = grid::axis(nv, topology.periodic_v()).collect();
    let visit = |_: usize, _: usize, s: raglines::Sample| {
        black_box(s);
    };
    let stats = if topology == Topology::Sphere {
        let sphere = SphereKernel::new(&scenario.lines, smoothness);
        let mut scratch = SphereScratch::default();
        sphere.for_each_sample(
            &mut scratch,
            &us,
            &vs,
            DEFAULT_TOLERANCE,
            Kernel::Auto,
            visit,
        )
    } else {
        let prepared = Prepared::new(&scenario.lines, smoothness);
        for_each_sample(&prepared, &us, &vs, DEFAULT_TOLERANCE, Kernel::Auto, visit)
    };
    eprintln!("{} sigma {}: {stats:?}", scenario.name, scenario.sigma);
    let surface = Surface::new(scenario.lines, smoothness).unwrap();
    let start = std::time::Instant::now();
    for _ in 0..runs {
        black_box(evaluate(&surface, nu, nv));
    }
    eprintln!(
        "{:.2} ms per grid",
        start.elapsed().as_secs_f64() * 1e3 / runs as f64
    );
}

/// One grid, apart so that callgrind can count it (`--toggle-collect='profile::evaluate'`).
#[inline(never)]
fn evaluate(surface: &Surface, nu: usize, nv: usize) -> raglines::Mesh {
    surface.evaluate_grid(nu, nv).unwrap()
}
