//! Arguments in from JavaScript: coordinate arrays, options objects with their keys checked,
//! row ranges and grid extents, and the core's [`Error`] out as a JS `Error`.

use crate::model::{grid_layout, Error, PlanarDomain, Smoothness, DEFAULT_STRETCH};
use core::ops::Range;
use js_sys::{Array, Float32Array, Float64Array, Object, Reflect};
use serde::de::DeserializeOwned;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

pub(crate) fn js_error(error: Error) -> JsError {
    JsError::new(&error.to_string())
}

/// Reads a coordinate array: `Float32Array`, `Float64Array` or an array of numbers.
pub(crate) fn numbers(argument: &str, value: &JsValue) -> Result<Vec<f64>, JsError> {
    if let Some(a) = value.dyn_ref::<Float64Array>() {
        return Ok(a.to_vec());
    }
    if let Some(a) = value.dyn_ref::<Float32Array>() {
        return Ok(a.to_vec().into_iter().map(f64::from).collect());
    }
    // Any other typed array (Uint16Array depth from a sensor, Int32Array heights): converted
    // element by element, as `new Float64Array(typed)` does. Not a DataView.
    if js_sys::ArrayBuffer::is_view(value) && !value.is_instance_of::<js_sys::DataView>() {
        return Ok(Float64Array::new(value).to_vec());
    }
    if Array::is_array(value) {
        let array = Array::from(value);
        return array
            .iter()
            .enumerate()
            .map(|(i, x)| {
                x.as_f64()
                    .ok_or_else(|| JsError::new(&format!("{argument}[{i}]: not a number")))
            })
            .collect();
    }
    let what = if value.is_undefined() {
        "missing"
    } else {
        "of the wrong type"
    };
    Err(JsError::new(&format!(
        "{argument}: {what}; expected a Float32Array, a Float64Array, another typed array or an array of numbers"
    )))
}

/// Reads an optional coordinate array property of the lines object.
pub(crate) fn property(object: &JsValue, name: &str) -> Result<Option<Vec<f64>>, JsError> {
    let value = Reflect::get(object, &JsValue::from_str(name)).unwrap_or(JsValue::UNDEFINED);
    if value.is_undefined() || value.is_null() {
        Ok(None)
    } else {
        numbers(name, &value).map(Some)
    }
}

pub(crate) fn required(object: &JsValue, name: &str) -> Result<Vec<f64>, JsError> {
    property(object, name)?.ok_or_else(|| {
        JsError::new(&format!(
            "{name}: missing; expected a Float32Array, a Float64Array or an array of numbers"
        ))
    })
}

pub(crate) fn lines_object(lines: &JsValue) -> Result<(), JsError> {
    if lines.is_object() {
        Ok(())
    } else {
        Err(JsError::new(
            "lines: expected an object { p0, p1, uv0, uv1 } of coordinate arrays",
        ))
    }
}

pub(crate) struct Options {
    pub(crate) topology: Option<String>,
    pub(crate) sigma: Option<f64>,
    pub(crate) stretch: Option<f64>,
    pub(crate) tolerance: Option<f64>,
    pub(crate) bounds: Option<[f64; 4]>,
}

/// Reads one option, naming it in the error: `options.sigma: invalid type: string "0.1", ...`.
pub(crate) fn option<T: DeserializeOwned>(
    object: &JsValue,
    key: &str,
) -> Result<Option<T>, JsError> {
    named_option(object, "options", key)
}

/// [`option`] of an object called `name` in messages.
pub(crate) fn named_option<T: DeserializeOwned>(
    object: &JsValue,
    name: &str,
    key: &str,
) -> Result<Option<T>, JsError> {
    let value = Reflect::get(object, &JsValue::from_str(key)).unwrap_or(JsValue::UNDEFINED);
    if value.is_undefined() {
        return Ok(None);
    }
    serde_wasm_bindgen::from_value(value)
        .map(Some)
        .map_err(|e| {
            let text = e.to_string();
            JsError::new(&format!(
                "{name}.{key}: {}",
                text.trim_start_matches("Error: ")
            ))
        })
}

/// Checks that `value` is an object whose keys are all in `known` (a misspelt key would
/// otherwise be ignored silently); `name` and `example` go into the error messages.
pub(crate) fn check_keys(
    value: &JsValue,
    name: &str,
    known: &[&str],
    example: &str,
) -> Result<(), JsError> {
    if !value.is_object() {
        return Err(JsError::new(&format!(
            "{name}: expected an object such as {example}"
        )));
    }
    for key in Object::keys(value.unchecked_ref::<Object>()).iter() {
        let key = key.as_string().unwrap_or_default();
        if !known.contains(&key.as_str()) {
            return Err(JsError::new(&format!(
                "{name}.{key}: unknown option; expected one of {}",
                known.join(", ")
            )));
        }
    }
    Ok(())
}

/// Reads an options object, refusing keys outside `known` (a misspelt `sigam` would otherwise
/// be ignored silently).
pub(crate) fn options(value: JsValue, known: &[&str]) -> Result<Options, JsError> {
    if value.is_undefined() || value.is_null() {
        return Err(JsError::new(
            "options.sigma: missing; sigma is required (a number > 0)",
        ));
    }
    check_keys(&value, "options", known, "{ sigma: 0.05 }")?;
    Ok(Options {
        topology: option(&value, "topology")?,
        sigma: option(&value, "sigma")?,
        stretch: option(&value, "stretch")?,
        tolerance: option(&value, "tolerance")?,
        bounds: option(&value, "bounds")?,
    })
}

pub(crate) fn smoothness(options: &Options) -> Result<Smoothness, JsError> {
    let sigma = options
        .sigma
        .ok_or_else(|| JsError::new("options.sigma: missing; sigma is required (a number > 0)"))?;
    Smoothness {
        sigma,
        stretch: options.stretch.unwrap_or(DEFAULT_STRETCH),
    }
    .validated()
    .map_err(js_error)
}

pub(crate) fn f32_array(values: &[f32]) -> Float32Array {
    Float32Array::from(values)
}

/// Reads a row range from JS numbers: whole numbers, start <= end (the grid checks the end).
pub(crate) fn row_range(start: f64, end: f64) -> Result<Range<usize>, JsError> {
    let whole = |x: f64| x.fract() == 0.0 && x >= 0.0 && x <= u32::MAX as f64;
    if whole(start) && whole(end) && start <= end {
        Ok(start as usize..end as usize)
    } else {
        Err(JsError::new(&format!(
            "rows: {start}..{end} is not a range of whole row numbers"
        )))
    }
}

/// Reads a height field's grid arguments.
pub(crate) fn height_grid(
    xmin: f64,
    xmax: f64,
    ymin: f64,
    ymax: f64,
    nx: f64,
    ny: f64,
) -> Result<(PlanarDomain, usize, usize), JsError> {
    let domain = PlanarDomain::new(xmin, xmax, ymin, ymax).map_err(js_error)?;
    let nx = grid_layout::resolution("nx", nx, false).map_err(js_error)?;
    let ny = grid_layout::resolution("ny", ny, false).map_err(js_error)?;
    Ok((domain, nx, ny))
}

/// Reads `{ sigma, stretch }` for `setSmoothness`: either may be left out (it keeps its value),
/// and the pair is checked as one, so a refused pair changes nothing.
pub(crate) fn smoothness_change(
    value: &JsValue,
    current: Smoothness,
) -> Result<Smoothness, JsError> {
    check_keys(
        value,
        "smoothness",
        &["sigma", "stretch"],
        "{ sigma: 0.05, stretch: 0.5 }",
    )?;
    let sigma = named_option(value, "smoothness", "sigma")?.unwrap_or(current.sigma);
    let stretch = named_option(value, "smoothness", "stretch")?.unwrap_or(current.stretch);
    Smoothness { sigma, stretch }.validated().map_err(js_error)
}
