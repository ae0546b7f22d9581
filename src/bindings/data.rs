//! The JavaScript API for real data: mesh files and height grids in, lines with parameters out.

use super::{check_keys, f32_array, js_error, named_option};
use crate::{
    mesh_edges, read_mesh, Axis, DistanceReport, EdgeSelection, Error, MeshLines, Parametrization,
    PolygonMesh,
};
use glam::{DVec2, DVec3};
use js_sys::{Float64Array, Object, Reflect};
use serde::Deserialize;
use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const TYPES: &'static str = r#"
/** Which edges of a mesh become lines and how its vertices get their parameters. */
export interface MeshLineOptions {
  /** "all" (default); { minDihedral: degrees }: only edges whose two faces meet at least that
   * far from flat, plus boundary edges; { fraction, seed? }: a seeded random part of the edges. */
  edges?: "all" | { minDihedral: number } | { fraction: number; seed?: number };
  /** Default "auto": see InputMesh.autoParametrization. */
  parametrization?: "auto" | "planar" | "best-fit" | "cylindrical" | "spherical" | "texcoords";
  /** cylindrical only: the axis (default: found from the face normals). */
  axis?: { origin: [number, number, number]; direction: [number, number, number] };
  /** spherical only: the centre (default: the vertices' centroid). */
  center?: [number, number, number];
}

/** A mesh's edges as lines: pass { p0, p1, uv0, uv1 } and { topology } to new Surface. */
export interface MeshLines {
  p0: Float64Array;
  p1: Float64Array;
  uv0: Float64Array;
  uv1: Float64Array;
  topology: "plane" | "cylinder" | "sphere";
  /** The parametrization used ("auto" resolved). */
  parametrization: string;
  lineCount: number;
  /** x, y, z per mesh vertex. */
  vertexPositions: Float64Array;
  /** u, v per mesh vertex: with vertexPositions, what Surface.distanceToPoints takes. */
  vertexUv: Float64Array;
}

/** Distances from data points to a surface, measured at each point's own parameters. */
export interface DistanceReport {
  rms: number;
  max: number;
  /** The point with the largest distance. */
  maxVertex: number;
  /** Diagonal of the points' bounding box. */
  diagonal: number;
  count: number;
  /** rms / diagonal. */
  relativeRms: number;
  /** max / diagonal. */
  relativeMax: number;
}
"#;

/// Sets `key: value` pairs on a new object.
pub(crate) fn object(entries: &[(&str, JsValue)]) -> JsValue {
    let object = Object::new();
    for (key, value) in entries {
        // Setting a property of a fresh plain object cannot fail.
        let _ = Reflect::set(&object, &JsValue::from_str(key), value);
    }
    object.into()
}

pub(crate) fn distance_object(report: &DistanceReport) -> JsValue {
    object(&[
        ("rms", report.rms.into()),
        ("max", report.max.into()),
        ("maxVertex", (report.max_vertex as f64).into()),
        ("diagonal", report.diagonal.into()),
        ("count", (report.count as f64).into()),
        ("relativeRms", report.relative_rms().into()),
        ("relativeMax", report.relative_max().into()),
    ])
}

/// Flat `x, y, z` numbers as points, checking the length.
pub(crate) fn points3(argument: &'static str, values: &[f64]) -> Result<Vec<DVec3>, JsError> {
    check_stride(argument, values, 3)?;
    Ok(values.chunks_exact(3).map(DVec3::from_slice).collect())
}

/// Flat `u, v` numbers as points, checking the length.
pub(crate) fn points2(argument: &'static str, values: &[f64]) -> Result<Vec<DVec2>, JsError> {
    check_stride(argument, values, 2)?;
    Ok(values.chunks_exact(2).map(DVec2::from_slice).collect())
}

fn check_stride(argument: &'static str, values: &[f64], stride: usize) -> Result<(), JsError> {
    if values.len() % stride == 0 {
        Ok(())
    } else {
        Err(js_error(Error::NotMultiple {
            argument,
            len: values.len(),
            stride,
        }))
    }
}

fn f64_array<T: Copy>(items: &[T], flat: impl Fn(T) -> Vec<f64>) -> JsValue {
    let values: Vec<f64> = items.iter().flat_map(|&t| flat(t)).collect();
    Float64Array::from(&values[..]).into()
}

/// A polygon mesh read from a file or made from a height grid. Free it with `.free()`.
#[wasm_bindgen(js_name = InputMesh)]
pub struct JsInputMesh {
    mesh: PolygonMesh,
    format: &'static str,
}

#[wasm_bindgen(js_class = InputMesh)]
impl JsInputMesh {
    /// Reads an OBJ, PLY (ASCII or binary), OFF or STL file: the format from `fileName`'s
    /// extension when given, else from the content. Errors name the file's position.
    pub fn read(bytes: &[u8], file_name: Option<String>) -> Result<JsInputMesh, JsError> {
        let (mesh, format) = read_mesh(bytes, file_name.as_deref()).map_err(js_error)?;
        Ok(JsInputMesh {
            mesh,
            format: format.name(),
        })
    }

    /// "OBJ", "PLY", "OFF", "STL" or "heights".
    #[wasm_bindgen(getter)]
    pub fn format(&self) -> String {
        self.format.to_string()
    }

    /// The number of vertices.
    #[wasm_bindgen(getter, js_name = vertexCount)]
    pub fn vertex_count(&self) -> usize {
        self.mesh.positions.len()
    }

    /// The number of faces.
    #[wasm_bindgen(getter, js_name = faceCount)]
    pub fn face_count(&self) -> usize {
        self.mesh.face_count()
    }

    /// The number of undirected edges.
    #[wasm_bindgen(getter, js_name = edgeCount)]
    pub fn edge_count(&self) -> usize {
        mesh_edges(&self.mesh, EdgeSelection::All).map_or(0, |e| e.len())
    }

    /// Whether every edge is in exactly two faces (a closed surface).
    #[wasm_bindgen(getter)]
    pub fn closed(&self) -> bool {
        self.mesh.is_closed()
    }

    /// Whether the file gave texture coordinates.
    #[wasm_bindgen(getter, js_name = hasTexcoords)]
    pub fn has_texcoords(&self) -> bool {
        self.mesh.texcoords.is_some()
    }

    /// x, y, z per vertex (a copy).
    #[wasm_bindgen(getter)]
    pub fn positions(&self) -> js_sys::Float32Array {
        let values: Vec<f32> = self
            .mesh
            .positions
            .iter()
            .flat_map(|p| p.as_vec3().to_array())
            .collect();
        f32_array(&values)
    }

    /// What "auto" picks for this mesh: "texcoords" if the file has them, "spherical" for a
    /// closed mesh, "planar" for a height field over xy, "best-fit" for one over a tilted
    /// plane, else "cylindrical".
    #[wasm_bindgen(getter, js_name = autoParametrization)]
    pub fn auto_parametrization(&self) -> String {
        Parametrization::auto(&self.mesh).name().to_string()
    }

    /// Lines along the mesh's edges, each undirected edge once, with parameters for every
    /// endpoint and every vertex.
    #[wasm_bindgen(unchecked_return_type = "MeshLines")]
    pub fn lines(
        &self,
        #[wasm_bindgen(unchecked_param_type = "MeshLineOptions | undefined")] options: JsValue,
    ) -> Result<JsValue, JsError> {
        let (selection, parametrization) = line_options(&options)?;
        let result = MeshLines::new(&self.mesh, selection, parametrization).map_err(js_error)?;
        let lines = result.lines.lines();
        Ok(object(&[
            ("p0", f64_array(lines, |l| l.p0.to_array().to_vec())),
            ("p1", f64_array(lines, |l| l.p1.to_array().to_vec())),
            ("uv0", f64_array(lines, |l| l.uv0.to_array().to_vec())),
            ("uv1", f64_array(lines, |l| l.uv1.to_array().to_vec())),
            ("topology", result.lines.topology().name().into()),
            ("parametrization", result.parametrization.name().into()),
            ("lineCount", (lines.len() as f64).into()),
            (
                "vertexPositions",
                f64_array(&self.mesh.positions, |p| p.to_array().to_vec()),
            ),
            (
                "vertexUv",
                f64_array(&result.vertex_uv, |q| q.to_array().to_vec()),
            ),
        ]))
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AxisOption {
    origin: [f64; 3],
    direction: [f64; 3],
}

/// Reads MeshLineOptions.
fn line_options(options: &JsValue) -> Result<(EdgeSelection, Option<Parametrization>), JsError> {
    if options.is_undefined() || options.is_null() {
        return Ok((EdgeSelection::All, None));
    }
    let example = "{ edges: \"all\", parametrization: \"auto\" }";
    check_keys(
        options,
        "options",
        &["edges", "parametrization", "axis", "center"],
        example,
    )?;
    let edges = Reflect::get(options, &JsValue::from_str("edges")).unwrap_or(JsValue::UNDEFINED);
    let selection = if edges.is_undefined() || edges.as_string().as_deref() == Some("all") {
        EdgeSelection::All
    } else if edges.is_object() {
        check_keys(
            &edges,
            "options.edges",
            &["minDihedral", "fraction", "seed"],
            "{ minDihedral: 30 }",
        )?;
        let degrees: Option<f64> = named_option(&edges, "options.edges", "minDihedral")?;
        let fraction: Option<f64> = named_option(&edges, "options.edges", "fraction")?;
        let seed: Option<u32> = named_option(&edges, "options.edges", "seed")?;
        match (degrees, fraction) {
            (Some(degrees), None) => EdgeSelection::MinDihedral { degrees },
            (None, Some(fraction)) => EdgeSelection::Fraction {
                fraction,
                seed: u64::from(seed.unwrap_or(0)),
            },
            _ => {
                return Err(JsError::new(
                    "options.edges: give either minDihedral (degrees) or fraction (with an optional seed)",
                ))
            }
        }
    } else {
        return Err(JsError::new(
            "options.edges: expected \"all\", { minDihedral: degrees } or { fraction, seed }",
        ));
    };
    let name: Option<String> = named_option(options, "options", "parametrization")?;
    let axis: Option<AxisOption> = named_option(options, "options", "axis")?;
    let center: Option<[f64; 3]> = named_option(options, "options", "center")?;
    let parametrization = match name.as_deref().unwrap_or("auto") {
        "auto" => None,
        "planar" => Some(Parametrization::Planar(None)),
        "best-fit" => Some(Parametrization::BestFitPlane),
        "cylindrical" => Some(Parametrization::Cylindrical(axis.map(|a| Axis {
            origin: DVec3::from_array(a.origin),
            direction: DVec3::from_array(a.direction),
        }))),
        "spherical" => Some(Parametrization::Spherical(center.map(DVec3::from_array))),
        "texcoords" => Some(Parametrization::TexCoords),
        other => {
            return Err(JsError::new(&format!(
                "options.parametrization: unknown parametrization {other:?}; expected \"auto\", \"planar\", \"best-fit\", \"cylindrical\", \"spherical\" or \"texcoords\""
            )))
        }
    };
    Ok((selection, parametrization))
}
