//! Helpers for the tests of the JS API (wasm only): JS objects and arrays, thrown errors.

use js_sys::{Array, Float32Array, Object, Reflect};
use wasm_bindgen::{JsCast, JsError, JsValue};

pub fn object(entries: &[(&str, JsValue)]) -> JsValue {
    let o = Object::new();
    for (k, v) in entries {
        Reflect::set(&o, &JsValue::from_str(k), v).unwrap();
    }
    o.into()
}

pub fn f32s(values: &[f64]) -> JsValue {
    let v: Vec<f32> = values.iter().map(|&x| x as f32).collect();
    Float32Array::from(&v[..]).into()
}

pub fn plain(values: &[f64]) -> JsValue {
    values
        .iter()
        .map(|&x| JsValue::from_f64(x))
        .collect::<Array>()
        .into()
}

pub fn get(o: &JsValue, key: &str) -> JsValue {
    Reflect::get(o, &JsValue::from_str(key)).unwrap()
}

/// The message of a thrown error, which must be a real JS `Error`.
#[track_caller]
pub fn message<T>(result: Result<T, JsError>) -> String {
    let value = JsValue::from(result.err().expect("expected an error"));
    assert!(
        value.is_instance_of::<js_sys::Error>(),
        "not an Error: {value:?}"
    );
    String::from(value.unchecked_into::<js_sys::Error>().message())
}

#[track_caller]
pub fn assert_error<T>(result: Result<T, JsError>, words: &[&str]) {
    let text = message(result);
    for w in words {
        assert!(text.contains(w), "message {text:?} lacks {w:?}");
    }
}
