//! The JavaScript API (SPEC.md) as the browser sees it: typed arrays and plain arrays in,
//! results equal to the native core, and a clear `Error` for every bad input.

use crate::bindings::{height_field::JsHeightField, surface::JsSurface};
use crate::test_support::js::*;
use crate::test_support::*;
use glam::DVec2;
use js_sys::{Array, Float32Array, Float64Array, Reflect, Uint32Array};
use raglines::{HeightField, LineArrays, LineSet, Smoothness, Surface, Topology};
use wasm_bindgen::{JsCast, JsValue};

/// Table 4 (torus) as flat arrays, rounded to f32 so typed and plain inputs carry equal values.
fn table4() -> [Vec<f64>; 4] {
    let FlatLines { p0, p1, uv } = fixture_arrays(&fixture("table4").json);
    let (uv0, uv1) = uv.unwrap();
    [p0, p1, uv0, uv1].map(|a| a.iter().map(|&x| x as f32 as f64).collect())
}

fn lines_js(a: &[Vec<f64>; 4], convert: fn(&[f64]) -> JsValue) -> JsValue {
    object(&[
        ("p0", convert(&a[0])),
        ("p1", convert(&a[1])),
        ("uv0", convert(&a[2])),
        ("uv1", convert(&a[3])),
    ])
}

fn torus_options(sigma: f64) -> JsValue {
    object(&[("topology", "torus".into()), ("sigma", sigma.into())])
}

#[wasm_bindgen_test::wasm_bindgen_test]
fn typed_and_plain_arrays_give_the_native_results() {
    let a = table4();
    let typed = JsSurface::new(lines_js(&a, f32s), torus_options(0.1)).unwrap();
    let plain_surface = JsSurface::new(lines_js(&a, plain), torus_options(0.1)).unwrap();
    let float64 = JsSurface::new(
        lines_js(&a, |v| Float64Array::from(v).into()),
        torus_options(0.1),
    )
    .unwrap();
    assert_eq!(
        (typed.line_count(), typed.topology()),
        (16, "torus".to_string())
    );
    let arrays = LineArrays {
        p0: &a[0],
        p1: &a[1],
        uv0: Some(&a[2]),
        uv1: Some(&a[3]),
    };
    let native = Surface::new(
        LineSet::from_arrays(&arrays, Topology::Torus, None).unwrap(),
        Smoothness::new(0.1).unwrap(),
    )
    .unwrap();
    let u = [0.1, 0.5, 0.93, 1.7];
    let v = [0.0, 0.25, 0.6, -0.2];
    let expected = native.evaluate_at(&u, &v).unwrap();
    for s in [&typed, &plain_surface, &float64] {
        assert_eq!(
            s.evaluate_at(f32s(&u), plain(&v)).unwrap().to_vec(),
            native.evaluate_at(&u.map(|x| x as f32 as f64), &v).unwrap()
        );
        assert_eq!(
            s.evaluate_at(Float64Array::from(&u[..]).into(), plain(&v))
                .unwrap()
                .to_vec(),
            expected
        );
    }
    // The grid object: typed arrays of the documented sizes, equal to the native mesh.
    let mesh = typed.evaluate_grid(12.0, 8.0, None).unwrap();
    let native_mesh = native.evaluate_grid(12, 8).unwrap();
    assert_eq!(
        get(&mesh, "positions")
            .unchecked_into::<Float32Array>()
            .to_vec(),
        native_mesh.positions
    );
    assert_eq!(
        get(&mesh, "normals")
            .unchecked_into::<Float32Array>()
            .to_vec(),
        native_mesh.normals
    );
    assert_eq!(
        get(&mesh, "indices")
            .unchecked_into::<Uint32Array>()
            .to_vec(),
        native_mesh.indices
    );
    assert_eq!(
        (get(&mesh, "nu").as_f64(), get(&mesh, "nv").as_f64()),
        (Some(12.0), Some(8.0))
    );
}

#[wasm_bindgen_test::wasm_bindgen_test]
fn sigma_and_stretch_setters_change_the_surface_cheaply() {
    let a = table4();
    let mut s = JsSurface::new(lines_js(&a, f32s), torus_options(0.1)).unwrap();
    let q = (f32s(&[0.3]), f32s(&[0.45]));
    let before = s.evaluate_at(q.0.clone(), q.1.clone()).unwrap().to_vec();
    s.set_sigma(0.05).unwrap();
    s.set_stretch(1.0).unwrap();
    assert_eq!((s.sigma(), s.stretch()), (0.05, 1.0));
    let fresh = JsSurface::new(
        lines_js(&a, f32s),
        object(&[
            ("topology", "torus".into()),
            ("sigma", 0.05.into()),
            ("stretch", 1.0.into()),
        ]),
    )
    .unwrap();
    let after = s.evaluate_at(q.0.clone(), q.1.clone()).unwrap().to_vec();
    assert_ne!(before, after);
    assert_eq!(after, fresh.evaluate_at(q.0, q.1).unwrap().to_vec());
}

#[wasm_bindgen_test::wasm_bindgen_test]
fn set_smoothness_sets_both_at_once_and_a_refused_pair_changes_nothing() {
    let a = table4();
    let mut s = JsSurface::new(lines_js(&a, f32s), torus_options(0.1)).unwrap();
    let q = (f32s(&[0.3, 0.8]), f32s(&[0.45, 0.1]));
    let at = |s: &JsSurface| s.evaluate_at(q.0.clone(), q.1.clone()).unwrap().to_vec();
    let fresh = |sigma: f64, stretch: f64| {
        let options = object(&[
            ("topology", "torus".into()),
            ("sigma", sigma.into()),
            ("stretch", stretch.into()),
        ]);
        at(&JsSurface::new(lines_js(&a, f32s), options).unwrap())
    };
    s.set_smoothness(object(&[("sigma", 0.05.into()), ("stretch", 1.0.into())]))
        .unwrap();
    assert_eq!((s.sigma(), s.stretch()), (0.05, 1.0));
    assert_eq!(at(&s), fresh(0.05, 1.0));
    // Either may be left out: it keeps its value.
    s.set_smoothness(object(&[("stretch", 0.25.into())]))
        .unwrap();
    assert_eq!((s.sigma(), s.stretch()), (0.05, 0.25));
    s.set_smoothness(object(&[("sigma", 0.08.into())])).unwrap();
    assert_eq!((s.sigma(), s.stretch()), (0.08, 0.25));
    let good = at(&s);
    assert_eq!(good, fresh(0.08, 0.25));
    // A good sigma with a bad stretch changes neither; so does a misspelt key.
    for (bad, words) in [
        (
            object(&[("sigma", 0.02.into()), ("stretch", (-1.0).into())]),
            &["stretch", ">= 0"][..],
        ),
        (
            object(&[("sigma", (-0.02).into()), ("stretch", 2.0.into())]),
            &["sigma", "> 0"][..],
        ),
        (
            object(&[("sigam", 0.02.into())]),
            &["smoothness.sigam", "unknown"][..],
        ),
        (
            object(&[("sigma", "0.02".into())]),
            &["smoothness.sigma"][..],
        ),
        (JsValue::NULL, &["smoothness", "expected an object"][..]),
    ] {
        let m = message(s.set_smoothness(bad));
        for word in words {
            assert!(m.contains(word), "{m:?} lacks {word:?}");
        }
        assert_eq!((s.sigma(), s.stretch()), (0.08, 0.25));
        assert_eq!(at(&s), good);
    }
}

#[wasm_bindgen_test::wasm_bindgen_test]
fn every_bad_input_throws_an_error_naming_the_argument_and_the_instance_keeps_working() {
    let a = table4();
    let good = || lines_js(&a, f32s);
    let mut s = JsSurface::new(good(), torus_options(0.1)).unwrap();
    let q = || (f32s(&[0.3, 0.7]), f32s(&[0.45, 0.1]));
    let reference = s.evaluate_at(q().0, q().1).unwrap().to_vec();

    let with = |key: &str, value: JsValue| {
        let l = lines_js(&a, f32s);
        Reflect::set(&l, &JsValue::from_str(key), &value).unwrap();
        l
    };
    // Lengths, N = 0, NaN and infinity.
    assert_error(
        JsSurface::new(with("p1", f32s(&a[1][..45])), torus_options(0.1)),
        &["p1", "does not match p0"],
    );
    assert_error(
        JsSurface::new(with("uv0", f32s(&a[2][..31])), torus_options(0.1)),
        &["uv0", "multiple of 2"],
    );
    assert_error(
        JsSurface::new(
            object(&[("p0", plain(&[])), ("p1", plain(&[]))]),
            object(&[("sigma", 1.0.into())]),
        ),
        &["N = 0"],
    );
    let mut nan = a[0].clone();
    nan[7] = f64::NAN;
    assert_error(
        JsSurface::new(with("p0", f32s(&nan)), torus_options(0.1)),
        &["p0[7]", "NaN"],
    );
    let mut inf = a[3].clone();
    inf[2] = f64::INFINITY;
    assert_error(
        JsSurface::new(with("uv1", plain(&inf)), torus_options(0.1)),
        &["uv1[2]", "inf"],
    );
    // Wrong types and missing pieces.
    assert_error(
        JsSurface::new(with("p0", "1,2,3".into()), torus_options(0.1)),
        &["p0", "Float32Array"],
    );
    assert_error(
        JsSurface::new(
            with(
                "p0",
                plain(&[])
                    .unchecked_into::<Array>()
                    .concat(&Array::of1(&"x".into()))
                    .into(),
            ),
            torus_options(0.1),
        ),
        &["p0[0]", "not a number"],
    );
    assert_error(
        JsSurface::new(object(&[("p0", f32s(&a[0]))]), torus_options(0.1)),
        &["p1", "missing"],
    );
    assert_error(
        JsSurface::new(JsValue::from(3), torus_options(0.1)),
        &["lines", "object"],
    );
    assert_error(
        JsSurface::new(with("uv1", JsValue::UNDEFINED), torus_options(0.1)),
        &["uv1", "missing", "uv0"],
    );
    // Options.
    assert_error(
        JsSurface::new(good(), object(&[("sigma", 0.0.into())])),
        &["sigma", "> 0", "got 0"],
    );
    assert_error(
        JsSurface::new(good(), object(&[("sigma", (-1.0).into())])),
        &["sigma", "got -1"],
    );
    assert_error(
        JsSurface::new(good(), object(&[("sigma", f64::NAN.into())])),
        &["sigma", "NaN"],
    );
    assert_error(
        JsSurface::new(good(), JsValue::UNDEFINED),
        &["sigma", "required"],
    );
    assert_error(
        JsSurface::new(good(), object(&[("sigma", "0.1".into())])),
        &["options", "sigma"],
    );
    assert_error(
        JsSurface::new(good(), object(&[("sigam", 0.1.into())])),
        &["options.sigam", "unknown option"],
    );
    assert_error(
        JsSurface::new(
            good(),
            object(&[("sigma", 0.1.into()), ("topology", "cone".into())]),
        ),
        &["topology", "cone", "sphere"],
    );
    assert_error(
        JsSurface::new(
            good(),
            object(&[("sigma", 0.1.into()), ("stretch", (-2.0).into())]),
        ),
        &["stretch", ">= 0"],
    );
    // Resolutions and sample arrays.
    assert_error(
        s.evaluate_grid(1.0, 10.0, None),
        &["nu", "from 3 to 4096", "got 1"],
    );
    assert_error(s.evaluate_grid(10.0, 4097.0, None), &["nv", "got 4097"]);
    assert_error(
        s.evaluate_grid(10.5, 10.0, None),
        &["nu", "integer", "10.5"],
    );
    assert_error(s.evaluate_grid(f64::NAN, 10.0, None), &["nu", "NaN"]);
    assert_error(
        s.evaluate_at(f32s(&[0.1, 0.2]), f32s(&[0.3])),
        &["different lengths"],
    );
    assert_error(
        s.evaluate_at(f32s(&[0.1]), f32s(&[f64::NAN])),
        &["v[0]", "NaN"],
    );
    assert_error(
        s.evaluate_at(JsValue::NULL, f32s(&[0.1])),
        &["u", "Float32Array"],
    );
    // Setters refuse bad values and keep the old ones.
    assert_error(s.set_sigma(-0.5), &["sigma", "got -0.5"]);
    assert_error(s.set_stretch(f64::INFINITY), &["stretch", "inf"]);
    assert_error(s.set_tolerance(-1e-3), &["tolerance"]);
    assert_eq!((s.sigma(), s.stretch()), (0.1, 0.5));
    // After all that, the same instance (and module) still serves.
    assert_eq!(s.evaluate_at(q().0, q().1).unwrap().to_vec(), reference);
    assert!(JsSurface::new(good(), torus_options(0.2)).is_ok());
}

#[wasm_bindgen_test::wasm_bindgen_test]
fn the_height_field_api_matches_the_core() {
    let f = fixture("table1");
    let FlatLines { p0, p1, .. } = fixture_arrays(&f.json);
    let lines = object(&[("p0", plain(&p0)), ("p1", f32s(&p1))]);
    let mut h = JsHeightField::new(lines.clone(), object(&[("sigma", 5.0.into())])).unwrap();
    let native = HeightField::from_arrays(&p0, &p1, Smoothness::new(5.0).unwrap()).unwrap();
    assert_eq!(h.line_count(), 7);
    let x = [0.0, 20.0, -49.0, 300.0];
    let y = [5.0, -30.0, 0.0, 300.0];
    assert_eq!(
        h.evaluate_at(plain(&x), plain(&y)).unwrap().to_vec(),
        native.evaluate_at(&x, &y).unwrap()
    );
    let grid = h
        .evaluate_grid(-50.0, 50.0, -50.0, 50.0, 9.0, 5.0)
        .unwrap()
        .to_vec();
    assert_eq!(grid.len(), 45);
    assert_close(
        "grid (4, 2) is the centre",
        grid[2 * 9 + 4] as f64,
        native.height(0.0, 0.0),
        1e-4,
    );
    assert_error(
        h.evaluate_grid(0.0, 0.0, -50.0, 50.0, 9.0, 5.0),
        &["bounds", "in x"],
    );
    assert_error(
        h.evaluate_grid(-50.0, 50.0, -50.0, 50.0, 9.0, 1.0),
        &["ny", "from 2"],
    );
    assert_error(
        JsHeightField::new(
            lines.clone(),
            object(&[("sigma", 5.0.into()), ("topology", "plane".into())]),
        ),
        &["options.topology", "unknown option"],
    );
    assert_error(h.set_sigma(0.0), &["sigma"]);
    h.set_sigma(10.0).unwrap();
    let smoother = HeightField::from_arrays(&p0, &p1, Smoothness::new(10.0).unwrap()).unwrap();
    assert_eq!(
        h.evaluate_at(plain(&x), plain(&y)).unwrap().to_vec(),
        smoother.evaluate_at(&x, &y).unwrap()
    );
    let _ = DVec2::ZERO;
}

#[wasm_bindgen_test::wasm_bindgen_test]
fn tolerance_zero_is_the_exact_global_sum() {
    let a = table4();
    let exact = JsSurface::new(
        lines_js(&a, f32s),
        object(&[
            ("topology", "torus".into()),
            ("sigma", 0.02.into()),
            ("tolerance", 0.0.into()),
        ]),
    )
    .unwrap();
    let mut culled = JsSurface::new(lines_js(&a, f32s), torus_options(0.02)).unwrap();
    assert_eq!(
        (exact.tolerance(), culled.tolerance()),
        (0.0, raglines::DEFAULT_TOLERANCE)
    );
    let pairs = |s: &JsSurface| {
        get(&s.evaluate_grid(32.0, 32.0, None).unwrap(), "pairs")
            .as_f64()
            .unwrap()
    };
    assert_eq!(pairs(&exact), 16.0 * 32.0 * 32.0);
    assert!(
        pairs(&culled) < 0.5 * pairs(&exact),
        "culling kept {} pairs",
        pairs(&culled)
    );
    culled.set_tolerance(0.0).unwrap();
    assert_eq!(pairs(&culled), pairs(&exact));
}

#[wasm_bindgen_test::wasm_bindgen_test]
fn grid_indices_are_built_once_per_size_and_shared() {
    let a = table4();
    let surface = JsSurface::new(lines_js(&a, plain), torus_options(0.1)).unwrap();
    let indices = |nu: f64, nv: f64| get(&surface.evaluate_grid(nu, nv, None).unwrap(), "indices");
    let (first, again, other) = (indices(12.0, 9.0), indices(12.0, 9.0), indices(10.0, 9.0));
    assert!(
        js_sys::Object::is(&first, &again),
        "the same size returns the same array"
    );
    assert!(!js_sys::Object::is(&first, &other));
    let expected = raglines::grid::triangles(12, 9, Topology::Torus);
    assert_eq!(Uint32Array::new(&indices(12.0, 9.0)).to_vec(), expected);
    assert_eq!(Uint32Array::new(&other).length() as usize, 10 * 9 * 6);
}

#[wasm_bindgen_test::wasm_bindgen_test]
fn evaluations_refill_the_arrays_they_are_given_back() {
    use crate::bindings::output::Reused;
    let a = table4();
    let mut s = JsSurface::new(lines_js(&a, plain), torus_options(0.1)).unwrap();
    let arrays = |mesh: &JsValue| {
        ["positions", "normals"].map(|key| get(mesh, key).unchecked_into::<Float32Array>())
    };
    let first = s.evaluate_grid(12.0, 8.0, None).unwrap();
    let [positions, normals] = arrays(&first);
    let before = positions.to_vec();
    // A new sigma, into the first grid's arrays: the same arrays, now holding the new values.
    s.set_sigma(0.05).unwrap();
    let fresh = arrays(&s.evaluate_grid(12.0, 8.0, None).unwrap()).map(|a| a.to_vec());
    let again = s
        .evaluate_grid(12.0, 8.0, Some(first.unchecked_into::<Reused>()))
        .unwrap();
    let [p, n] = arrays(&again);
    assert!(js_sys::Object::is(&p, &positions) && js_sys::Object::is(&n, &normals));
    assert_ne!(before, fresh[0], "sigma 0.05 moves the surface");
    assert_eq!([p.to_vec(), n.to_vec()], fresh);
    // Another size: new arrays of that size, with that grid's values.
    let other = s
        .evaluate_grid(10.0, 8.0, Some(again.clone().unchecked_into::<Reused>()))
        .unwrap();
    let [p10, _] = arrays(&other);
    assert!(!js_sys::Object::is(&p10, &positions));
    assert_eq!(
        p10.to_vec(),
        arrays(&s.evaluate_grid(10.0, 8.0, None).unwrap())[0].to_vec()
    );
    // Not a mesh: an error naming the array, and the arrays handed back untouched.
    s.set_sigma(0.2).unwrap();
    let wrong = object(&[
        ("positions", Float64Array::new_with_length(288).into()),
        ("normals", n.clone().into()),
    ]);
    assert_error(
        s.evaluate_grid(12.0, 8.0, Some(wrong.unchecked_into::<Reused>())),
        &["reuse.positions", "Float32Array"],
    );
    assert_eq!(n.to_vec(), fresh[1]);
    // Rows into earlier rows, and a height field's mesh into an earlier one: the values of
    // fresh ones.
    let rows = s.evaluate_grid_rows(12.0, 8.0, 0.0, 4.0, None).unwrap();
    let [rows_positions, _] = arrays(&rows);
    let before_rows = rows_positions.to_vec();
    s.set_sigma(0.05).unwrap();
    let refilled = s
        .evaluate_grid_rows(12.0, 8.0, 0.0, 4.0, Some(rows.unchecked_into::<Reused>()))
        .unwrap();
    assert!(js_sys::Object::is(&arrays(&refilled)[0], &rows_positions));
    let fresh_rows = s.evaluate_grid_rows(12.0, 8.0, 0.0, 4.0, None).unwrap();
    let fresh_rows = arrays(&fresh_rows)[0].to_vec();
    assert_ne!(before_rows, fresh_rows, "sigma 0.05 moves the rows");
    assert_eq!(rows_positions.to_vec(), fresh_rows);
    let FlatLines { p0, p1, .. } = fixture_arrays(&fixture("table1").json);
    let lines = object(&[("p0", plain(&p0)), ("p1", plain(&p1))]);
    let mut h = JsHeightField::new(lines, object(&[("sigma", 5.0.into())])).unwrap();
    let mesh = |h: &JsHeightField, reuse: Option<JsValue>| {
        let reuse = reuse.map(JsCast::unchecked_into::<Reused>);
        h.evaluate_mesh(-50.0, 50.0, -50.0, 50.0, 9.0, 5.0, reuse)
            .unwrap()
    };
    let old = mesh(&h, None);
    let [old_positions, _] = arrays(&old);
    let old_values = old_positions.to_vec();
    h.set_sigma(20.0).unwrap();
    let fresh = arrays(&mesh(&h, None))[0].to_vec();
    assert_ne!(old_values, fresh, "sigma 20 moves the field");
    let refilled = arrays(&mesh(&h, Some(old)))[0].clone();
    assert!(js_sys::Object::is(&refilled, &old_positions));
    assert_eq!(refilled.to_vec(), fresh);
}

#[wasm_bindgen_test::wasm_bindgen_test]
fn exported_grid_tiles_are_records_of_the_documented_sizes() {
    let a = table4();
    let surface = JsSurface::new(lines_js(&a, plain), torus_options(0.05)).unwrap();
    let grid = surface
        .export_grid_tiles(24.0, 16.0, 0.0, 16.0, 1e8)
        .unwrap();
    assert_eq!(get(&grid, "kind").as_string().unwrap(), "flat");
    let length = |key: &str| {
        get(&grid, key)
            .dyn_into::<js_sys::Object>()
            .map(|o| {
                Reflect::get(&o, &"length".into())
                    .unwrap()
                    .as_f64()
                    .unwrap()
            })
            .unwrap()
    };
    assert_eq!(length("positions"), (3 * 24 * 16) as f64);
    let slots = length("slots");
    let exported = get(&grid, "tilesExported").as_f64().unwrap();
    use crate::eval::tile_export::{
        FLAT_LINE_WORDS, FLAT_SLOT_WORDS, FLAT_TERM_WORDS, PATCH_WORDS,
    };
    let words = |n: usize| n as f64;
    assert!(
        exported > 0.0 && slots > 0.0 && slots % words(FLAT_SLOT_WORDS) == 0.0,
        "{exported} tiles, {slots} slot words"
    );
    assert_eq!(length("terms") % words(FLAT_TERM_WORDS), 0.0);
    assert_eq!(length("patches") % words(PATCH_WORDS), 0.0);
    // The records' (sample, term) pairs: what the GPU sums.
    let pairs = get(&grid, "pairsExported").as_f64().unwrap();
    assert!(pairs >= slots / words(FLAT_SLOT_WORDS));
    // The table of lines: one record a line.
    let lines = a[0].len() / 3;
    assert_eq!(
        surface.export_line_table().unwrap().length() as usize,
        lines * FLAT_LINE_WORDS
    );
    assert_error(
        surface.export_grid_tiles(24.0, 16.0, 0.0, 16.0, -1.0),
        &["limitBytes"],
    );
    assert_error(
        surface.export_grid_tiles(2.0, 16.0, 0.0, 16.0, 1e8),
        &["nu"],
    );
}
