//! One scenario, a fixed number of times, for instruction counts under callgrind:
//! `cargo bench -p raglines-benches --bench profile --no-run`, then
//! `valgrind --tool=callgrind target/release/deps/profile-* <name> <sigma index> <runs>`.
//! Prints the (sample, line) pairs one evaluation sums and the time per grid. Also
//! `-- parametrize` (the maps on large meshes, timed) and `-- classes` (the test meshes'
//! maps, quality and fit).

mod scenarios;

use raglines::{Smoothness, Surface};
use std::hint::black_box;

fn main() {
    scenarios::enter_repository_root();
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
    if name == "parametrize" {
        parametrize();
        return;
    }
    if name == "classes" {
        classes();
        return;
    }
    if name == "hash" {
        // A fingerprint of every scenario's grid (positions and normals, bit for bit), to show
        // that a change leaves the outputs as they were.
        for s in scenarios::all() {
            let surface = Surface::new(s.lines, Smoothness::new(s.sigma).unwrap()).unwrap();
            let mesh = surface.evaluate_grid(s.grid.0, s.grid.1).unwrap();
            let bits = mesh
                .positions
                .iter()
                .chain(&mesh.normals)
                .map(|x| x.to_bits());
            let hash = bits.fold(0xcbf2_9ce4_8422_2325_u64, |h, b| {
                (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
            });
            println!("{} sigma={} {hash:016x}", s.name, s.sigma);
        }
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
    let surface = Surface::new(scenario.lines, smoothness).unwrap();
    let start = std::time::Instant::now();
    for _ in 0..runs {
        black_box(evaluate(&surface, nu, nv));
    }
    let pairs = surface.evaluate_grid(nu, nv).unwrap().pairs;
    eprintln!(
        "{} sigma {}: {pairs} pairs, {:.2} ms per grid",
        scenario.name,
        scenario.sigma,
        start.elapsed().as_secs_f64() * 1e3 / runs as f64
    );
}

/// One grid, apart so that callgrind can count it (`--toggle-collect='profile::evaluate'`).
#[inline(never)]
fn evaluate(surface: &Surface, nu: usize, nv: usize) -> raglines::Mesh {
    surface.evaluate_grid(nu, nv).unwrap()
}

/// Times the parametrizations computed from the mesh on the benchmark meshes, natively, and
/// writes them as OBJ files for `benches/parametrize.mjs` (the same in wasm).
fn parametrize() {
    use scenarios::common::shapes;
    use std::fmt::Write;
    std::fs::create_dir_all("target/bench").unwrap();
    for (name, mesh) in [
        ("dumbbell-30k", shapes::dumbbell(30_000)),
        ("concave-blob-30k", shapes::concave_blob(30_000)),
        ("cap-85k", shapes::hemisphere_cap(85_000)),
        ("s-strip-85k", shapes::s_strip(85_000)),
        ("bent-tube-30k", shapes::bent_tube(30_000)),
        ("eared-body-30k", shapes::eared_body(30_000)),
    ] {
        let start = std::time::Instant::now();
        let fit = raglines::MeshLines::new(&mesh, raglines::EdgeSelection::All, None);
        let seconds = start.elapsed().as_secs_f64();
        match fit {
            Ok(fit) => println!(
                "{name}: {} vertices, {} in {seconds:.2} s natively; {} folded, area ratio {:.2}-{:.2}",
                mesh.positions.len(),
                fit.parametrization.name(),
                fit.quality.folded_faces,
                fit.quality.area_ratio[0],
                fit.quality.area_ratio[1]
            ),
            Err(e) => println!("{name}: {e} ({seconds:.2} s)"),
        }
        let mut obj = String::new();
        for p in &mesh.positions {
            writeln!(obj, "v {} {} {}", p.x, p.y, p.z).unwrap();
        }
        for face in mesh.faces() {
            writeln!(obj, "f {} {} {}", face[0] + 1, face[1] + 1, face[2] + 1).unwrap();
        }
        std::fs::write(format!("target/bench/{name}.obj"), obj).unwrap();
    }
}

/// For each of the test meshes (about 2,000 vertices, as `tests/suite/embedding.rs` builds them):
/// the parametrization auto picks, its folds and area ratios, the map's time, and the best
/// relative RMS distance from the vertices to the surface over the tests' sigmas.
fn classes() {
    use raglines::{EdgeSelection, MeshLines, PolygonMesh};
    use scenarios::common::shapes::*;
    const N: usize = 2000;
    let meshes: [(&str, PolygonMesh); 15] = [
        ("eared body", eared_body(N)),
        ("dumbbell", dumbbell(N)),
        ("concave blob", concave_blob(N)),
        ("noisy sphere", noisy_sphere(N, 5)),
        ("hemisphere cap", hemisphere_cap(N)),
        ("saddle", saddle(N)),
        ("tilted relief", tilted_relief(N)),
        ("s strip", s_strip(N)),
        ("partial tube (200 degrees)", partial_tube(N)),
        ("bent tube", bent_tube(N)),
        ("flared tube", flared_tube(N)),
        ("torus knot", torus_knot_tube(N)),
        ("plate with a hole", plate_with_hole(N)),
        ("atlas", with_atlas()),
        ("two parts", two_parts()),
    ];
    let mut refused = Vec::new();
    println!("| mesh | vertices | map | map s | folded | area ratio | best RMS (sigma) |");
    println!("|---|---:|---|---:|---:|---|---|");
    for (name, mesh) in meshes {
        let start = std::time::Instant::now();
        let fit = MeshLines::new(&mesh, EdgeSelection::All, None);
        let seconds = start.elapsed().as_secs_f64();
        let fit = match fit {
            Ok(fit) => fit,
            Err(e) => {
                println!(
                    "| {name} | {} | refused (below) | {seconds:.2} | | | |",
                    mesh.positions.len()
                );
                refused.push(format!("{name}: {e}"));
                continue;
            }
        };
        let mut best = (f64::INFINITY, 0.0);
        for sigma in [0.0005, 0.001, 0.002] {
            let surface = Surface::new(fit.lines.clone(), Smoothness::new(sigma).unwrap()).unwrap();
            let rms = surface
                .distance_to_points(&mesh.positions, &fit.vertex_uv)
                .unwrap()
                .relative_rms();
            if rms < best.0 {
                best = (rms, sigma);
            }
        }
        let q = fit.quality;
        println!(
            "| {name} | {} | {} | {seconds:.2} | {} of {} | {:.2}-{:.2} | {:.1e} ({}) |",
            mesh.positions.len(),
            fit.parametrization.name(),
            q.folded_faces,
            q.faces,
            q.area_ratio[0],
            q.area_ratio[1],
            best.0,
            best.1
        );
    }
    println!();
    for message in refused {
        println!("- {message}");
    }
}
