//! Evaluating a grid again allocates nothing but its output, and nothing at all into reused
//! buffers (native only: the count comes
//! from a global allocator wrapper).
//!
//! Only this thread's allocations count: the test harness's main thread allocates while the
//! test runs (its timeout queue, its channel), and on a loaded machine that lands in the window.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::*;
use raglines::{Smoothness, Surface};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    // A const-initialized Cell has no destructor, so reading it never allocates.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// How many allocations this thread has made so far.
fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // try_with: the allocator also serves threads whose locals are being torn down.
        let _ = ALLOCATIONS.try_with(|count| count.set(count.get() + 1));
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn evaluating_a_grid_again_allocates_only_its_output() {
    // A closed mesh's edges on the sphere, for the sphere's own grid walk.
    let ball = icosphere(2);
    let uv = raglines::Parametrization::Spherical(None)
        .apply(&ball)
        .unwrap();
    let sphere = edge_lines(&ball, &face_edges(&ball), &uv.uv, uv.topology);
    let mut cases: Vec<_> = [("table1", 0.05), ("table4", 0.02), ("table2", 1e-3)]
        .map(|(name, sigma)| (name, fixture(name).lines, sigma))
        .into();
    cases.extend([("sphere", sphere.clone(), 0.01), ("sphere", sphere, 0.003)]);
    for (name, lines, sigma) in cases {
        let mut surface = Surface::new(lines, Smoothness::new(sigma).unwrap()).unwrap();
        let _ = surface.evaluate_grid(96, 80).unwrap();
        let before = allocations();
        let mesh = surface.evaluate_grid(96, 80).unwrap();
        let count = allocations() - before;
        // positions, normals, indices
        assert_eq!(
            count, 3,
            "{name} sigma={sigma}: {count} allocations for one grid"
        );
        assert_eq!(mesh.positions.len(), 3 * 96 * 80);
        // Into buffers that held a grid of this size already: nothing at all, and the values
        // of a fresh evaluation in every vertex (NaN is what was there before).
        let mut rows = raglines::GridRows::default();
        surface
            .evaluate_rows_into(96, 80, 0..80, &mut rows)
            .unwrap();
        rows.positions.fill(f32::NAN);
        rows.normals.fill(f32::NAN);
        let before = allocations();
        surface
            .evaluate_rows_into(96, 80, 0..80, &mut rows)
            .unwrap();
        assert_eq!(allocations() - before, 0, "{name}: into reused buffers");
        assert_eq!(
            (&rows.positions, &rows.normals),
            (&mesh.positions, &mesh.normals)
        );
        // The same after a change of sigma, which re-prepares the lines (that allocates).
        surface
            .set_smoothness(Smoothness::new(sigma * 2.0).unwrap())
            .unwrap();
        let _ = surface.evaluate_grid(96, 80).unwrap();
        let before = allocations();
        let _ = surface.evaluate_grid(96, 80).unwrap();
        assert_eq!(allocations() - before, 3, "{name} after a new sigma");
    }
}

#[test]
fn a_height_field_into_reused_buffers_allocates_nothing_and_writes_every_vertex() {
    let FlatLines { p0, p1, .. } = fixture_arrays(&fixture("table1").json);
    let field =
        raglines::HeightField::from_arrays(&p0, &p1, Smoothness::new(5.0).unwrap()).unwrap();
    let domain = raglines::PlanarDomain::new(-50.0, 50.0, -50.0, 50.0).unwrap();
    let mesh = field.evaluate_mesh(domain, 40, 33).unwrap();
    let mut rows = raglines::GridRows::default();
    field
        .evaluate_mesh_rows_into(domain, 40, 33, 0..33, &mut rows)
        .unwrap();
    rows.positions.fill(f32::NAN);
    rows.normals.fill(f32::NAN);
    let before = allocations();
    field
        .evaluate_mesh_rows_into(domain, 40, 33, 0..33, &mut rows)
        .unwrap();
    assert_eq!(allocations() - before, 0);
    assert_eq!(
        (&rows.positions, &rows.normals),
        (&mesh.positions, &mesh.normals)
    );
    // A bad grid leaves the buffers as they were.
    let kept = rows.clone();
    assert!(field
        .evaluate_mesh_rows_into(domain, 1, 33, 0..33, &mut rows)
        .is_err());
    assert_eq!(rows, kept);
}
