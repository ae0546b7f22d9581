//! The integration tests, in one binary (one link, and in wasm one browser start, instead of
//! one a file): each module tests one concern through the public API, natively and in wasm.

#[macro_use]
#[path = "../common/mod.rs"]
mod common;

// In a worker, a long test keeps no page busy: ChromeDriver stops waiting for a page whose
// main thread is blocked for 30 s.
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_dedicated_worker);

mod accuracy;
mod depth;
mod distance;
mod edges;
mod embedding;
mod errors;
mod invariants;
mod layers;
mod mesh_io;
mod paper;
mod parametrization;
mod real_data;
mod shapes;
mod sphere;
mod terrain;
