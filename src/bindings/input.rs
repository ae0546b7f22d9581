//! The JavaScript API for real data: mesh files, height grids and depth maps in, lines out.

use super::convert::{check_keys, f32_array, js_error, named_option, numbers};
use crate::api::distance::DistanceReport;
use crate::input::depth_lines::{detect_depth_lines, DepthLineOptions, DepthMap};
use crate::input::edges::{mesh_edges, EdgeSelection};
use crate::input::embedding::mesh_coverage;
use crate::input::gray_image::GrayImage;
use crate::input::height_grid::{HeightGrid, MAX_GRID_VERTICES};
use crate::input::mesh_lines::MeshLines;
use crate::input::parametrization::{Axis, Parametrization};
use crate::input::polygon_mesh::PolygonMesh;
use crate::input::readers::read_mesh;
use crate::model::grid_layout::resolution;
use crate::model::Topology;
use crate::model::{Error, Line};
use glam::{DVec2, DVec3};
use js_sys::{Float64Array, Object, Reflect};
use serde::Deserialize;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

/// [`js_error`] with the core's parameter names (`z_scale`) turned into the JS ones
/// (`options.zScale`) by `names`.
fn js_error_named(error: Error, names: &[(&str, &'static str)]) -> JsError {
    let rename = |n: &'static str| names.iter().find(|(core, _)| *core == n).map_or(n, |p| p.1);
    js_error(match error {
        Error::InvalidParameter {
            name,
            value,
            requirement,
        } => Error::InvalidParameter {
            name: rename(name),
            value,
            requirement,
        },
        Error::InvalidArgument { argument, message } => Error::InvalidArgument {
            argument: rename(argument),
            message,
        },
        other => other,
    })
}

const GRID_NAMES: &[(&str, &str)] = &[
    ("dx", "options.dx"),
    ("dy", "options.dy"),
    ("z_scale", "options.zScale"),
];

/// The bytes of a file: a `Uint8Array` or an `ArrayBuffer`.
fn byte_array(argument: &str, value: &JsValue) -> Result<Vec<u8>, JsError> {
    if let Some(bytes) = value.dyn_ref::<js_sys::Uint8Array>() {
        Ok(bytes.to_vec())
    } else if let Some(buffer) = value.dyn_ref::<js_sys::ArrayBuffer>() {
        Ok(js_sys::Uint8Array::new(buffer).to_vec())
    } else {
        Err(JsError::new(&format!(
            "{argument}: expected the file's bytes as a Uint8Array or an ArrayBuffer"
        )))
    }
}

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

/// A `Float64Array` of `N` numbers per item.
fn f64_array<T: Copy, const N: usize>(items: &[T], flat: impl Fn(T) -> [f64; N]) -> Float64Array {
    let values: Vec<f64> = items.iter().flat_map(|&t| flat(t)).collect();
    Float64Array::from(&values[..])
}

/// A polygon mesh read from a file or made from a height grid. Free it with `.free()`.
#[wasm_bindgen(js_name = InputMesh)]
pub struct JsInputMesh {
    mesh: PolygonMesh,
    format: &'static str,
    /// Undirected edges, counted once when the mesh comes in.
    edges: usize,
}

impl JsInputMesh {
    fn new(mesh: PolygonMesh, format: &'static str) -> Self {
        let edges = mesh_edges(&mesh, EdgeSelection::All).map_or(0, |e| e.len());
        JsInputMesh {
            mesh,
            format,
            edges,
        }
    }
}

#[wasm_bindgen]
extern "C" {
    // The optional arguments' types: an `Option` of an extern type is optional in the
    // generated TypeScript, where `Option<JsValue>` with `unchecked_param_type` is required.
    #[wasm_bindgen(typescript_type = "string")]
    pub type FileNameArg;
    #[wasm_bindgen(typescript_type = "HeightGridOptions")]
    pub type HeightGridOptionsArg;
    #[wasm_bindgen(typescript_type = "MeshLineOptions")]
    pub type MeshLineOptionsArg;
    #[wasm_bindgen(typescript_type = "DepthLineOptions")]
    pub type DepthLineOptionsArg;
    #[wasm_bindgen(typescript_type = "{ scale?: number }")]
    pub type DepthImageOptionsArg;
}

/// An optional argument as the readers take it: undefined when left out.
fn given<T: Into<JsValue>>(argument: Option<T>) -> JsValue {
    argument.map(Into::into).unwrap_or_default()
}

#[wasm_bindgen(js_class = InputMesh)]
impl JsInputMesh {
    /// Reads an OBJ, PLY (ASCII or binary), OFF or STL file: the format from `fileName`'s
    /// extension when given, else from the content. Errors name the file's position.
    pub fn read(
        #[wasm_bindgen(unchecked_param_type = "Uint8Array | ArrayBuffer")] bytes: JsValue,
        file_name: Option<FileNameArg>,
    ) -> Result<JsInputMesh, JsError> {
        let bytes = byte_array("bytes", &bytes)?;
        let file_name =
            match file_name.map(JsValue::from) {
                Some(name) => Some(name.as_string().ok_or_else(|| {
                    JsError::new("fileName: expected a string such as \"scan.ply\"")
                })?),
                None => None,
            };
        let (mesh, format) = read_mesh(&bytes, file_name.as_deref()).map_err(js_error)?;
        Ok(JsInputMesh::new(mesh, format.name()))
    }

    /// A regular height grid as a triangle mesh: `heights` holds `nx * ny` values, row-major
    /// with y outer; vertex (i, j) sits at (i dx, j dy, height), two triangles per cell.
    #[wasm_bindgen(js_name = fromHeights)]
    pub fn from_heights(
        #[wasm_bindgen(unchecked_param_type = "Coordinates")] heights: JsValue,
        nx: f64,
        ny: f64,
        options: Option<HeightGridOptionsArg>,
    ) -> Result<JsInputMesh, JsError> {
        let heights = numbers("heights", &heights)?;
        let (dx, dy, _) = grid_options(&given(options), false)?;
        let (nx, ny) = (count("nx", nx)?, count("ny", ny)?);
        let grid =
            HeightGrid::new(heights, nx, ny, dx, dy).map_err(|e| js_error_named(e, GRID_NAMES))?;
        Ok(JsInputMesh::new(grid.to_mesh(), "heights"))
    }

    /// An 8- or 16-bit grayscale PNG as a height grid: height = sample value * zScale, the
    /// image's top row at the largest y.
    #[wasm_bindgen(js_name = fromHeightImage)]
    pub fn from_height_image(
        #[wasm_bindgen(unchecked_param_type = "Uint8Array | ArrayBuffer")] png: JsValue,
        options: Option<HeightGridOptionsArg>,
    ) -> Result<JsInputMesh, JsError> {
        let (dx, dy, z_scale) = grid_options(&given(options), true)?;
        let image = GrayImage::from_png_at_most(&byte_array("png", &png)?, MAX_GRID_VERTICES)
            .map_err(js_error)?;
        let grid = HeightGrid::from_image(&image, dx, dy, z_scale)
            .map_err(|e| js_error_named(e, GRID_NAMES))?;
        Ok(JsInputMesh::new(grid.to_mesh(), "heights"))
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
        self.edges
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

    /// x, y, z per vertex (a copy), in float64 as the file or grid gave them (float32 would
    /// lose the metres of UTM-sized coordinates).
    #[wasm_bindgen(getter)]
    pub fn positions(&self) -> Float64Array {
        f64_array(&self.mesh.positions, |p| p.to_array())
    }

    /// What "auto" picks for this mesh, and so what `lines()` does: "texcoords" if the file
    /// has them and they are one chart that folds nothing; otherwise by the shape, vertices
    /// at equal positions welded (an atlas's seams): for one closed part of genus 0
    /// "spherical" if it is star-shaped about its centroid, else "sphere-map"; "toroidal" for
    /// a closed part of genus 1 (`lines()` refuses it with a message when that projection
    /// folds it); "planar" for a height field over xy, "best-fit" for one over a tilted
    /// plane, "disk" for another mesh with one boundary loop; for an annulus (two boundary
    /// loops, genus 0) "cylindrical" if that projection folds nothing, else "cylinder-map";
    /// else "cylindrical".
    #[wasm_bindgen(getter, js_name = autoParametrization)]
    pub fn auto_parametrization(&self) -> String {
        Parametrization::auto(&self.mesh).name().to_string()
    }

    /// Which samples of an nu x nv grid lie on the mesh, for `lines` made from it (its
    /// vertexUv and topology): 1 where a sample is in the parameter image of a face (or within
    /// a grid step of one), 0 where the grid extrapolates. `coveredTriangles` keeps a grid's
    /// triangles on the data.
    pub fn coverage(
        &self,
        #[wasm_bindgen(unchecked_param_type = "MeshLines")] lines: JsValue,
        nu: f64,
        nv: f64,
    ) -> Result<js_sys::Uint8Array, JsError> {
        let uv = numbers(
            "lines.vertexUv",
            &Reflect::get(&lines, &JsValue::from_str("vertexUv")).unwrap_or(JsValue::UNDEFINED),
        )?;
        let topology: Topology = Reflect::get(&lines, &JsValue::from_str("topology"))
            .ok()
            .and_then(|t| t.as_string())
            .unwrap_or_default()
            .parse()
            .map_err(js_error)?;
        let nu = resolution("nu", nu, topology.periodic_u()).map_err(js_error)?;
        let nv = resolution("nv", nv, topology.periodic_v()).map_err(js_error)?;
        if uv.len() != 2 * self.mesh.positions.len() {
            return Err(JsError::new(&format!(
                "lines.vertexUv: {} numbers for {} vertices; pass the lines of this mesh (of the whole mesh, not of one component)",
                uv.len(),
                self.mesh.positions.len()
            )));
        }
        if let Some(k) = uv.iter().position(|x| !x.is_finite()) {
            return Err(JsError::new(&format!(
                "lines.vertexUv[{k}]: {} is not a finite number",
                uv[k]
            )));
        }
        let uv: Vec<DVec2> = uv.chunks_exact(2).map(|p| DVec2::new(p[0], p[1])).collect();
        let covered = mesh_coverage(&self.mesh, &uv, topology, (nu, nv));
        let bytes: Vec<u8> = covered.into_iter().map(u8::from).collect();
        Ok(js_sys::Uint8Array::from(&bytes[..]))
    }

    /// The mesh's parts, boundary loops, Euler characteristics and genera.
    #[wasm_bindgen(getter, unchecked_return_type = "MeshTopologyReport")]
    pub fn topology(&self) -> JsValue {
        let found = self.mesh.topology();
        let components = js_sys::Array::new();
        for c in &found.components {
            let genus = c.genus().map_or(JsValue::NULL, JsValue::from);
            components.push(&object(&[
                ("faces", JsValue::from(c.faces.len() as u32)),
                ("vertices", JsValue::from(c.vertices as u32)),
                ("edges", JsValue::from(c.edges as u32)),
                ("boundaries", JsValue::from(c.boundaries as u32)),
                ("euler", JsValue::from(c.euler as f64)),
                ("genus", genus),
            ]));
        }
        object(&[
            ("components", components.into()),
            (
                "nonManifoldEdges",
                JsValue::from(found.non_manifold_edges as u32),
            ),
            (
                "misorientedEdges",
                JsValue::from(found.misoriented_edges as u32),
            ),
            ("description", JsValue::from(found.describe())),
        ])
    }

    /// Lines along the mesh's edges, each undirected edge once, with parameters for every
    /// endpoint and every vertex.
    #[wasm_bindgen(unchecked_return_type = "MeshLines")]
    pub fn lines(&self, options: Option<MeshLineOptionsArg>) -> Result<JsValue, JsError> {
        let options = line_options(&given(options))?;
        let part;
        let mesh = match options.component {
            Some(k) => {
                part = self.mesh.component(k).map_err(js_error)?;
                &part
            }
            None => &self.mesh,
        };
        let (axis, center) = options.hints;
        let parametrization = match options.parametrization {
            Some(p) => p,
            None => Parametrization::auto_hinted(mesh, axis, center).map_err(js_error)?,
        };
        let names = [
            ("degrees", "options.edges.minDihedral"),
            ("fraction", "options.edges.fraction"),
        ];
        let result = MeshLines::new(mesh, options.selection, Some(parametrization))
            .map_err(|e| js_error_named(e, &names))?;
        Ok(line_arrays(
            result.lines.lines(),
            &[
                ("topology", result.lines.topology().name().into()),
                ("parametrization", result.parametrization.name().into()),
                (
                    "vertexPositions",
                    f64_array(&mesh.positions, |p| p.to_array()).into(),
                ),
                (
                    "vertexUv",
                    f64_array(&result.vertex_uv, |q| q.to_array()).into(),
                ),
                (
                    "quality",
                    object(&[
                        (
                            "foldedFaces",
                            JsValue::from(result.quality.folded_faces as u32),
                        ),
                        ("faces", JsValue::from(result.quality.faces as u32)),
                        (
                            "areaRatio",
                            js_sys::Array::of2(
                                &result.quality.area_ratio[0].into(),
                                &result.quality.area_ratio[1].into(),
                            )
                            .into(),
                        ),
                    ]),
                ),
            ],
        ))
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AxisOption {
    origin: [f64; 3],
    direction: [f64; 3],
}

/// What MeshLineOptions ask for.
struct LineOptions {
    selection: EdgeSelection,
    /// `None` for "auto".
    parametrization: Option<Parametrization>,
    /// For "auto": the axis and centre to pass on to the projection it picks.
    hints: (Option<Axis>, Option<DVec3>),
    /// The part of the mesh to take, 0 the largest; `None` for the whole mesh.
    component: Option<usize>,
}

/// Reads MeshLineOptions: the edges, the parametrization (`None` for "auto"), and the axis and
/// centre for "auto" to pass on.
fn line_options(options: &JsValue) -> Result<LineOptions, JsError> {
    if options.is_undefined() || options.is_null() {
        return Ok(LineOptions {
            selection: EdgeSelection::All,
            parametrization: None,
            hints: (None, None),
            component: None,
        });
    }
    let example = "{ edges: \"all\", parametrization: \"auto\" }";
    check_keys(
        options,
        "options",
        &["edges", "parametrization", "axis", "center", "component"],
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
    let axis = axis.map(|a| Axis {
        origin: DVec3::from_array(a.origin),
        direction: DVec3::from_array(a.direction),
    });
    let center = center.map(DVec3::from_array);
    let parametrization = match name.as_deref().unwrap_or("auto") {
        "auto" => None,
        "planar" => Some(Parametrization::Planar(None)),
        "best-fit" => Some(Parametrization::BestFitPlane),
        "cylindrical" => Some(Parametrization::Cylindrical(axis)),
        "spherical" => Some(Parametrization::Spherical(center)),
        "toroidal" => Some(Parametrization::Toroidal),
        "texcoords" => Some(Parametrization::TexCoords),
        "disk" => Some(Parametrization::Disk),
        "sphere-map" => Some(Parametrization::SphereMap),
        "cylinder-map" => Some(Parametrization::CylinderMap),
        other => {
            return Err(JsError::new(&format!(
                "options.parametrization: unknown parametrization {other:?}; expected \"auto\", \"planar\", \"best-fit\", \"cylindrical\", \"spherical\", \"toroidal\", \"texcoords\", \"disk\", \"sphere-map\" or \"cylinder-map\""
            )))
        }
    };
    let component =
        Reflect::get(options, &JsValue::from_str("component")).unwrap_or(JsValue::UNDEFINED);
    let component = match (component.as_string().as_deref(), component.as_f64()) {
        _ if component.is_undefined() => None,
        (Some("largest"), _) => Some(0),
        (_, Some(k)) if k >= 0.0 && k.fract() == 0.0 && k <= u32::MAX as f64 => Some(k as usize),
        _ => {
            return Err(JsError::new(
                "options.component: expected \"largest\" or a part's index (0 is the largest)",
            ))
        }
    };
    Ok(LineOptions {
        selection,
        parametrization,
        hints: (axis, center),
        component,
    })
}

/// Reads a count (grid size) from a JS number: a whole number from 0 up.
fn count(argument: &'static str, value: f64) -> Result<usize, JsError> {
    if value.fract() == 0.0 && (0.0..=u32::MAX as f64).contains(&value) {
        Ok(value as usize)
    } else {
        Err(JsError::new(&format!(
            "{argument}: must be a whole number, got {value}"
        )))
    }
}

/// Reads HeightGridOptions: `(dx, dy, zScale)`, each 1 unless given.
fn grid_options(options: &JsValue, image: bool) -> Result<(f64, f64, f64), JsError> {
    if options.is_undefined() || options.is_null() {
        return Ok((1.0, 1.0, 1.0));
    }
    let known: &[&str] = if image {
        &["dx", "dy", "zScale"]
    } else {
        &["dx", "dy"]
    };
    check_keys(options, "options", known, "{ dx: 1, dy: 1 }")?;
    let get = |key| named_option::<f64>(options, "options", key).map(|v| v.unwrap_or(1.0));
    Ok((get("dx")?, get("dy")?, get("zScale")?))
}

/// Linear features of a depth map (the paper's Fig. 3) as 3-D lines: depth discontinuities
/// and creases fitted as straight segments, with interior and border lines (see
/// DepthLineOptions). `depth` holds `width * height` depths, row-major from the top row; NaN
/// or <= 0 means no data. Endpoints are (column, height - 1 - row, depth); uv the pixel
/// coordinates scaled to [0, 1].
#[wasm_bindgen(js_name = depthLines, unchecked_return_type = "DepthLines")]
pub fn depth_lines(
    #[wasm_bindgen(unchecked_param_type = "Coordinates")] depth: JsValue,
    width: f64,
    height: f64,
    options: Option<DepthLineOptionsArg>,
) -> Result<JsValue, JsError> {
    let depth = numbers("depth", &depth)?;
    let map =
        DepthMap::new(depth, count("width", width)?, count("height", height)?).map_err(js_error)?;
    let options = depth_options(&given(options))?;
    let lines = detect_depth_lines(&map, &options).map_err(js_error)?;
    if lines.is_empty() {
        return Err(JsError::new(
            "depth: no lines found (the map is flat or too small for segments of minLength \
             pixels); a surface needs at least one",
        ));
    }
    Ok(line_arrays(&lines, &[("topology", "plane".into())]))
}

/// An 8- or 16-bit grayscale PNG as a depth map: `{ depth, width, height }` with depth =
/// sample value * scale (default 1); NaN where the image has no data.
#[wasm_bindgen(
    js_name = readDepthImage,
    unchecked_return_type = "{ depth: Float32Array; width: number; height: number }"
)]
pub fn read_depth_image(
    #[wasm_bindgen(unchecked_param_type = "Uint8Array | ArrayBuffer")] png: JsValue,
    options: Option<DepthImageOptionsArg>,
) -> Result<JsValue, JsError> {
    let options = given(options);
    let scale = if options.is_undefined() || options.is_null() {
        1.0
    } else {
        check_keys(&options, "options", &["scale"], "{ scale: 1 }")?;
        named_option::<f64>(&options, "options", "scale")?.unwrap_or(1.0)
    };
    let image = GrayImage::from_png(&byte_array("png", &png)?).map_err(js_error)?;
    let map = DepthMap::from_image(&image, scale)
        .map_err(|e| js_error_named(e, &[("scale", "options.scale")]))?;
    let depth: Vec<f32> = map.depth().iter().map(|&d| d as f32).collect();
    Ok(object(&[
        ("depth", f32_array(&depth).into()),
        ("width", (map.width() as f64).into()),
        ("height", (map.height() as f64).into()),
    ]))
}

fn depth_options(options: &JsValue) -> Result<DepthLineOptions, JsError> {
    let mut o = DepthLineOptions::default();
    if options.is_undefined() || options.is_null() {
        return Ok(o);
    }
    let keys = [
        "jumpThreshold",
        "creaseAngle",
        "creaseRadius",
        "straightness",
        "depthTolerance",
        "minLength",
        "maxLength",
        "fillSpacing",
        "farSide",
        "border",
    ];
    check_keys(options, "options", &keys, "{ jumpThreshold: 0.02 }")?;
    let number = |key, into: &mut f64| -> Result<(), JsError> {
        if let Some(v) = named_option::<f64>(options, "options", key)? {
            *into = v;
        }
        Ok(())
    };
    number("jumpThreshold", &mut o.jump_threshold)?;
    number("creaseAngle", &mut o.crease_angle)?;
    number("straightness", &mut o.straightness)?;
    number("depthTolerance", &mut o.depth_tolerance)?;
    number("minLength", &mut o.min_length)?;
    number("maxLength", &mut o.max_length)?;
    if let Some(v) = named_option::<f64>(options, "options", "creaseRadius")? {
        o.crease_radius = count("options.creaseRadius", v)?;
    }
    if let Some(v) = named_option::<f64>(options, "options", "fillSpacing")? {
        o.fill_spacing = count("options.fillSpacing", v)?;
    }
    if let Some(v) = named_option::<bool>(options, "options", "farSide")? {
        o.far_side = v;
    }
    if let Some(v) = named_option::<bool>(options, "options", "border")? {
        o.border = v;
    }
    let names = [
        ("jump_threshold", "options.jumpThreshold"),
        ("crease_angle", "options.creaseAngle"),
        ("crease_radius", "options.creaseRadius"),
        ("straightness", "options.straightness"),
        ("depth_tolerance", "options.depthTolerance"),
        ("min_length", "options.minLength"),
        ("max_length", "options.maxLength"),
    ];
    o.validated().map_err(|e| js_error_named(e, &names))
}

/// `{ p0, p1, uv0, uv1, lineCount }` of lines, plus `extra` entries.
fn line_arrays(lines: &[Line], extra: &[(&str, JsValue)]) -> JsValue {
    let mut entries = vec![
        ("p0", f64_array(lines, |l| l.p0.to_array()).into()),
        ("p1", f64_array(lines, |l| l.p1.to_array()).into()),
        ("uv0", f64_array(lines, |l| l.uv0.to_array()).into()),
        ("uv1", f64_array(lines, |l| l.uv1.to_array()).into()),
        ("lineCount", (lines.len() as f64).into()),
    ];
    entries.extend(extra.iter().cloned());
    object(&entries)
}
