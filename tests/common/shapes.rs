//! Test meshes for mesh parametrizations: closed genus-0 shapes that are not star-shaped (no
//! projection from a centre works), disks that no plane projection flattens, annuli, genus-1
//! surfaces, two components in one mesh, and a cube whose texture coordinates come from charts.
//!
//! Every generator is deterministic and returns triangles only, consistently oriented (each
//! interior edge used once in each direction; closed shapes counter-clockwise seen from outside,
//! so their signed volume is positive), without duplicate vertices (but for [`with_atlas`]),
//! zero-area faces or self-intersections. `n` is the vertex count aimed at: the result is within
//! some 20% of it for `n` from a few hundred to 30,000; [`DEFAULT_VERTICES`] gives a few
//! thousand.

use super::{grid_mesh, icosphere, Faces, Rng};
use glam::{DVec2, DVec3};
use raglines::PolygonMesh;
use std::collections::HashMap;
use std::f64::consts::{FRAC_PI_2, TAU};

/// The `n` of a few thousand vertices.
pub const DEFAULT_VERTICES: usize = 3000;

/// Vertices and triangles under construction.
#[derive(Default)]
struct Tris {
    positions: Vec<DVec3>,
    triangles: Vec<[u32; 3]>,
}

impl Tris {
    fn from_mesh(mesh: &PolygonMesh) -> Tris {
        Tris {
            positions: mesh.positions.clone(),
            triangles: mesh.faces().map(|f| [f[0], f[1], f[2]]).collect(),
        }
    }

    fn push(&mut self, p: DVec3) -> u32 {
        self.positions.push(p);
        self.positions.len() as u32 - 1
    }

    /// Adds `other`'s vertices and triangles, its indices offset past ours.
    fn append(&mut self, other: Tris) {
        let offset = self.positions.len() as u32;
        self.positions.extend(other.positions);
        self.triangles
            .extend(other.triangles.into_iter().map(|t| t.map(|v| v + offset)));
    }

    fn into_mesh(self, texcoords: Option<Vec<DVec2>>) -> PolygonMesh {
        let offsets = (0..=self.triangles.len() as u32).map(|f| 3 * f).collect();
        let vertices = self.triangles.into_iter().flatten().collect();
        PolygonMesh::new(self.positions, offsets, vertices, texcoords).unwrap()
    }
}

fn smoothstep(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// The side `h` of equilateral triangles that cover `area` with about `n` vertices.
fn edge_for(area: f64, n: usize) -> f64 {
    (2.0 * area / (3f64.sqrt() * n.max(12) as f64)).sqrt()
}

/// The unit sphere as a class-I geodesic polyhedron: each icosahedron face cut into `f * f`
/// triangles, the vertices pushed onto the sphere. `10 f^2 + 2` vertices, `20 f^2` triangles.
fn geodesic_sphere(f: usize) -> Tris {
    let ico = icosphere(0);
    let f = f.max(1) as u32;
    let mut tris = Tris::default();
    let mut index = HashMap::new();
    for face in ico.faces() {
        let (a, b, c) = (face[0], face[1], face[2]);
        // The vertex `r` rows from `a` towards `b`-`c`, `k` along the row towards `c`, keyed by
        // its weights so that faces sharing an edge share its vertices.
        let mut vertex = |r: u32, k: u32| -> u32 {
            let weights = [(a, f - r), (b, r - k), (c, k)];
            let mut key = weights.map(|(v, w)| if w == 0 { (u32::MAX, 0) } else { (v, w) });
            key.sort_unstable();
            *index.entry(key).or_insert_with(|| {
                let p: DVec3 = weights
                    .iter()
                    .map(|&(v, w)| ico.positions[v as usize] * w as f64)
                    .sum();
                tris.positions.push(p.normalize());
                tris.positions.len() as u32 - 1
            })
        };
        let mut triangles = Vec::new();
        for r in 0..f {
            for k in 0..=r {
                triangles.push([vertex(r, k), vertex(r + 1, k), vertex(r + 1, k + 1)]);
                if k < r {
                    triangles.push([vertex(r, k), vertex(r + 1, k + 1), vertex(r, k + 1)]);
                }
            }
        }
        tris.triangles.extend(triangles);
    }
    tris
}

/// The geodesic sphere with about `n` vertices.
fn sphere_near(n: usize) -> Tris {
    geodesic_sphere(((n.saturating_sub(2)) as f64 / 10.0).sqrt().round() as usize)
}

/// How a [`ring_surface`] ends.
#[derive(Clone, Copy, PartialEq)]
enum End {
    /// In one vertex: `point(t, u)` is the same for every `u` there.
    Pole,
    /// In a boundary: the end ring.
    Open,
}

/// A ring of vertices and their parameters around it, increasing in `[0, 1)`.
struct Ring {
    ids: Vec<u32>,
    u: Vec<f64>,
}

/// Triangles between ring `a` and the next ring `b` (one of them may be a pole), walking both
/// by their parameters: counter-clockwise in (u, t), t increasing from `a` to `b`.
fn stitch(triangles: &mut Vec<[u32; 3]>, a: &Ring, b: &Ring, closed: bool) {
    let extend = |r: &Ring| {
        let (mut ids, mut u) = (r.ids.clone(), r.u.clone());
        if closed && ids.len() > 1 {
            ids.push(ids[0]);
            u.push(u[0] + 1.0);
        }
        (ids, u)
    };
    let ((a, ua), (b, ub)) = (extend(a), extend(b));
    if a.len() == 1 {
        triangles.extend(b.windows(2).map(|w| [a[0], w[1], w[0]]));
    } else if b.len() == 1 {
        triangles.extend(a.windows(2).map(|w| [w[0], w[1], b[0]]));
    } else {
        let (mut i, mut j) = (0, 0);
        while i + 1 < a.len() || j + 1 < b.len() {
            if j + 1 == b.len() || (i + 1 < a.len() && ua[i + 1] <= ub[j + 1]) {
                triangles.push([a[i], a[i + 1], b[j]]);
                i += 1;
            } else {
                triangles.push([a[i], b[j + 1], b[j]]);
                j += 1;
            }
        }
    }
}

/// A surface of rings: `point(t, u)` for `t` in `[0, 1]` from ring to ring and `u` in `[0, 1]`
/// around each (`point(t, 1) == point(t, 0)` when `closed`). Rings are spaced evenly along the
/// surface and hold vertices about evenly spaced, so triangles are nearly equilateral whatever
/// the radii; about `n` vertices. Normals are `d/du x d/dt`.
fn ring_surface(
    n: usize,
    ends: [End; 2],
    closed: bool,
    point: impl Fn(f64, f64) -> DVec3,
) -> PolygonMesh {
    const DENSE: usize = 1024;
    const AROUND: usize = 32;
    // A dense table of the rings' perimeters and of the distance along the surface.
    let rings: Vec<Vec<DVec3>> = (0..=DENSE)
        .map(|i| {
            let t = i as f64 / DENSE as f64;
            (0..=AROUND)
                .map(|k| point(t, k as f64 / AROUND as f64))
                .collect()
        })
        .collect();
    let perimeter: Vec<f64> = rings
        .iter()
        .map(|r| r.windows(2).map(|w| (w[1] - w[0]).length()).sum())
        .collect();
    let mut along = vec![0.0];
    for w in rings.windows(2) {
        let step: f64 = (0..AROUND).map(|k| (w[1][k] - w[0][k]).length()).sum();
        along.push(along.last().unwrap() + step / AROUND as f64);
    }
    let area: f64 = (0..DENSE)
        .map(|i| (along[i + 1] - along[i]) * (perimeter[i] + perimeter[i + 1]) / 2.0)
        .sum();
    let h = edge_for(area, n);
    let length = along[DENSE];
    let rows = ((length / (h * 3f64.sqrt() / 2.0)).round() as usize).max(2);
    let mut tris = Tris::default();
    let mut previous: Option<Ring> = None;
    for k in 0..=rows {
        // t and the perimeter at the distance k / rows of the length.
        let target = length * k as f64 / rows as f64;
        let i = along.partition_point(|&a| a < target).clamp(1, DENSE);
        let f = ((target - along[i - 1]) / (along[i] - along[i - 1]).max(1e-300)).clamp(0.0, 1.0);
        let t = (i as f64 - 1.0 + f) / DENSE as f64;
        let p = perimeter[i - 1] + f * (perimeter[i] - perimeter[i - 1]);
        let pole = (k == 0 && ends[0] == End::Pole) || (k == rows && ends[1] == End::Pole);
        let ring = if pole {
            Ring {
                ids: vec![tris.push(point(t, 0.0))],
                u: vec![0.0],
            }
        } else {
            let m = (p / h).round().max(if closed { 3.0 } else { 1.0 }) as usize;
            let u: Vec<f64> = if closed {
                let offset = if k % 2 == 1 { 0.5 } else { 0.0 };
                (0..m).map(|i| (i as f64 + offset) / m as f64).collect()
            } else {
                (0..=m).map(|i| i as f64 / m as f64).collect()
            };
            let ids = u.iter().map(|&u| tris.push(point(t, u))).collect();
            Ring { ids, u }
        };
        if let Some(previous) = &previous {
            stitch(&mut tris.triangles, previous, &ring, closed);
        }
        previous = Some(ring);
    }
    tris.into_mesh(None)
}

/// A grid of `rows x cols` vertices at `point(i, j)` closed into a torus both ways (vertex
/// `j * cols + i`), two triangles a cell, counter-clockwise in (i, j).
fn torus_grid(rows: usize, cols: usize, point: impl Fn(usize, usize) -> DVec3) -> PolygonMesh {
    let mut tris = Tris::default();
    for j in 0..rows {
        for i in 0..cols {
            tris.push(point(i, j));
        }
    }
    let v = |i: usize, j: usize| ((j % rows) * cols + i % cols) as u32;
    for j in 0..rows {
        for i in 0..cols {
            let (a, b, c, d) = (v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
            tris.triangles.extend([[a, b, c], [a, c, d]]);
        }
    }
    tris.into_mesh(None)
}

/// Points along a curve from its unit tangent at arc length `s` in `[0, length]`: `steps + 1`
/// points from the origin, by the midpoint rule.
fn trace(length: f64, steps: usize, tangent: impl Fn(f64) -> DVec3) -> Vec<DVec3> {
    let ds = length / steps as f64;
    let mut points = vec![DVec3::ZERO];
    for i in 0..steps {
        let next = *points.last().unwrap() + tangent((i as f64 + 0.5) * ds) * ds;
        points.push(next);
    }
    points
}

/// Rotates `v`, perpendicular to the unit `axis`, by `angle` about it.
fn turn(v: DVec3, axis: DVec3, angle: f64) -> DVec3 {
    v * angle.cos() + axis.cross(v) * angle.sin()
}

/// The spine of a tube, densely sampled: centre, radius, the cross-section's aspect (its
/// extent along the binormal over that along the normal) and a rotation-minimizing frame.
struct Spine {
    center: Vec<DVec3>,
    radius: Vec<f64>,
    aspect: Vec<f64>,
    tangent: Vec<DVec3>,
    normal: Vec<DVec3>,
}

impl Spine {
    /// From `(centre, radius, aspect)` at `t = i / (len - 1)`; `looped`: the last sample repeats
    /// the first, and the frame is twisted evenly to close up.
    fn new(samples: Vec<(DVec3, f64, f64)>, looped: bool) -> Spine {
        let n = samples.len();
        let center: Vec<DVec3> = samples.iter().map(|s| s.0).collect();
        let tangent: Vec<DVec3> = (0..n)
            .map(|i| {
                let (a, b) = if looped {
                    (
                        if i == 0 { n - 2 } else { i - 1 },
                        if i == n - 1 { 1 } else { i + 1 },
                    )
                } else {
                    (i.saturating_sub(1), (i + 1).min(n - 1))
                };
                (center[b] - center[a]).normalize()
            })
            .collect();
        // Double reflection (Wang, Juttler, Zheng and Liu 2008).
        let t0 = tangent[0];
        let helper = if t0.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
        let mut normal = vec![(helper - t0 * helper.dot(t0)).normalize()];
        for i in 0..n - 1 {
            let reflect = |v: DVec3, across: DVec3| {
                let c = across.length_squared();
                if c > 1e-300 {
                    v - across * (2.0 * across.dot(v) / c)
                } else {
                    v
                }
            };
            let v1 = center[i + 1] - center[i];
            let (r, t) = (reflect(normal[i], v1), reflect(tangent[i], v1));
            let r = reflect(r, tangent[i + 1] - t);
            normal.push((r - tangent[i + 1] * r.dot(tangent[i + 1])).normalize());
        }
        if looped {
            let (first, last) = (normal[0], normal[n - 1]);
            let twist = t0.dot(first.cross(last)).atan2(first.dot(last));
            for (i, (v, t)) in normal.iter_mut().zip(&tangent).enumerate() {
                *v = turn(*v, *t, -twist * i as f64 / (n - 1) as f64);
            }
            normal[n - 1] = normal[0];
        }
        Spine {
            center,
            radius: samples.iter().map(|s| s.1).collect(),
            aspect: samples.iter().map(|s| s.2).collect(),
            tangent,
            normal,
        }
    }

    /// Spins the frame about the spine so that the normal at `t` points towards `direction`.
    fn turn_to(&mut self, t: f64, direction: DVec3) {
        let i = (t * (self.center.len() - 1) as f64).round() as usize;
        let (tangent, normal) = (self.tangent[i], self.normal[i]);
        let wanted = (direction - tangent * direction.dot(tangent)).normalize();
        let angle = tangent.dot(normal.cross(wanted)).atan2(normal.dot(wanted));
        for (v, t) in self.normal.iter_mut().zip(&self.tangent) {
            *v = turn(*v, *t, angle);
        }
    }

    fn length(&self) -> f64 {
        self.center.windows(2).map(|w| (w[1] - w[0]).length()).sum()
    }

    /// The surface point at `t` along the spine and the fraction `u` of a turn around it from
    /// the normal towards the binormal: `d/du x d/dt` points out of the tube.
    fn point(&self, t: f64, u: f64) -> DVec3 {
        let x = t.clamp(0.0, 1.0) * (self.center.len() - 1) as f64;
        let i = (x.floor() as usize).min(self.center.len() - 2);
        let f = x - i as f64;
        let lerp = |a: &[f64]| a[i] + f * (a[i + 1] - a[i]);
        let center = self.center[i].lerp(self.center[i + 1], f);
        let tangent = self.tangent[i].lerp(self.tangent[i + 1], f).normalize();
        let normal = self.normal[i].lerp(self.normal[i + 1], f);
        let normal = (normal - tangent * normal.dot(tangent)).normalize();
        let binormal = tangent.cross(normal);
        let angle = TAU * u;
        center
            + (normal * angle.cos() + binormal * (lerp(&self.aspect) * angle.sin()))
                * lerp(&self.radius)
    }
}

/// The samples along a spine traced from its tangent at arc length, with `(radius, aspect)` as
/// functions of arc length: `t` runs evenly along the spine.
fn traced_spine(
    length: f64,
    tangent: impl Fn(f64) -> DVec3,
    section: impl Fn(f64) -> (f64, f64),
) -> Spine {
    const STEPS: usize = 2048;
    let centers = trace(length, STEPS, tangent);
    let samples = centers
        .into_iter()
        .enumerate()
        .map(|(i, c)| {
            let (r, aspect) = section(length * i as f64 / STEPS as f64);
            (c, r, aspect)
        })
        .collect();
    Spine::new(samples, false)
}

/// The radius of a round end of radius `r` at distance `d` from its tip: `r` beyond.
fn round_end(r: f64, d: f64) -> f64 {
    if d >= r {
        r
    } else {
        (r * r - (r - d).powi(2)).max(0.0).sqrt()
    }
}

/// Closed genus 0: an ellipsoidal body (semi-axes about 1.45 x 1 x 0.7) with two thin ears
/// (radius 0.17, 3 long) that curl up and back over it, one also sideways: rays from the centre
/// cross the ears twice. One tube with a varying radius around a smooth spine, a pole at each
/// ear tip.
pub fn eared_body(n: usize) -> PolygonMesh {
    const BODY: f64 = 1.45;
    const EAR: f64 = 3.0;
    const EAR_RADIUS: f64 = 0.17;
    const HALF: f64 = BODY + EAR;
    let tangent = |s: f64| {
        let x = s - HALF;
        let right = smoothstep((x - 1.5) / 1.7);
        let left = smoothstep((-x - 1.5) / 1.7);
        let (pitch, yaw) = (2.4 * (right - left), 0.6 * left);
        DVec3::new(
            pitch.cos() * yaw.cos(),
            pitch.cos() * yaw.sin(),
            pitch.sin(),
        )
    };
    let section = |s: f64| {
        let x = s - HALF;
        let body = (1.0 - (x / BODY).powi(2)).max(0.0).sqrt().powi(4);
        let ear = round_end(EAR_RADIUS, HALF - x.abs()).powi(4);
        let weight = if body > 0.0 { body / (body + ear) } else { 0.0 };
        ((body + ear).powf(0.25), 1.0 - 0.3 * weight)
    };
    let mut spine = traced_spine(2.0 * HALF, tangent, section);
    spine.turn_to(0.5, DVec3::Z);
    ring_surface(n, [End::Pole, End::Pole], true, |t, u| spine.point(t, u))
}

/// Closed genus 0: two unit balls joined by a neck of radius 0.2 (1.6 long), the axis bent by
/// 90 degrees along the neck: the centroid lies outside, near the neck's centre of curvature.
pub fn dumbbell(n: usize) -> PolygonMesh {
    const LENGTH: f64 = 5.6;
    const BALLS: [f64; 2] = [1.0, 4.6];
    let tangent = |s: f64| {
        let pitch = FRAC_PI_2 * smoothstep((s - 2.0) / 1.6);
        DVec3::new(pitch.cos(), 0.0, pitch.sin())
    };
    let section = |s: f64| {
        let ball = |c: f64| (1.0 - (s - c).powi(2)).max(0.0).powi(3);
        let neck = 0.2 * smoothstep((s - BALLS[0]) / 0.6) * smoothstep((BALLS[1] - s) / 0.6);
        let r = (ball(BALLS[0]) + ball(BALLS[1]) + neck.powi(6)).powf(1.0 / 6.0);
        (r, 1.0)
    };
    let spine = traced_spine(LENGTH, tangent, section);
    ring_surface(n, [End::Pole, End::Pole], true, |t, u| spine.point(t, u))
}

/// Closed genus 0: a ball pushed in deeply from above, a thick bowl 0.2 thick at the bottom
/// of its dent, stretched to 2.5 x 1.8 x 1.14: the dent's side faces the centre. A geodesic
/// sphere whose upper half `z = s` (with `s = sqrt(1 - x^2 - y^2)`) is lowered to `s - 1.8 s^2`,
/// still above the lower half `-s`: vertices of valence 5 and 6, no poles.
pub fn concave_blob(n: usize) -> PolygonMesh {
    let mut tris = sphere_near(n);
    for p in &mut tris.positions {
        let z = if p.z > 0.0 {
            p.z - 1.8 * p.z * p.z
        } else {
            p.z
        };
        *p = DVec3::new(1.25 * p.x, 0.9 * p.y, z);
    }
    tris.into_mesh(None)
}

/// Closed genus 0, star-shaped: a geodesic sphere whose radius varies smoothly by up to 20%,
/// a sum of eight seeded plane waves.
pub fn noisy_sphere(n: usize, seed: u64) -> PolygonMesh {
    let mut rng = Rng::new(seed);
    let waves: Vec<(DVec3, f64, f64)> = (0..8)
        .map(|_| {
            let direction = loop {
                let v = rng.vec3(-1.0, 1.0);
                if (0.01..1.0).contains(&v.length_squared()) {
                    break v.normalize();
                }
            };
            (direction * rng.range(1.5, 4.0), rng.range(0.0, TAU), 0.025)
        })
        .collect();
    let mut tris = sphere_near(n);
    for p in &mut tris.positions {
        let bump: f64 = waves
            .iter()
            .map(|&(k, phase, a)| a * (k.dot(*p) + phase).sin())
            .sum();
        *p *= 1.0 + bump;
    }
    tris.into_mesh(None)
}

/// A disk: the unit sphere's cap within 120 degrees of the north pole, rings around the pole.
/// Its normals (outward) span more than a hemisphere: every plane projection folds it.
pub fn hemisphere_cap(n: usize) -> PolygonMesh {
    ring_surface(n, [End::Pole, End::Open], true, |t, u| {
        let (polar, azimuth) = (t * TAU / 3.0, -TAU * u);
        DVec3::new(
            polar.sin() * azimuth.cos(),
            polar.sin() * azimuth.sin(),
            polar.cos(),
        )
    })
}

/// A disk: the saddle z = x^2 - y^2 over the unit disk, rings around the origin; normals up.
pub fn saddle(n: usize) -> PolygonMesh {
    ring_surface(n, [End::Pole, End::Open], true, |t, u| {
        let azimuth = -TAU * u;
        let (x, y) = (t * azimuth.cos(), t * azimuth.sin());
        DVec3::new(x, y, x * x - y * y)
    })
}

/// The normal of [`tilted_relief`]'s plane: z turned 50 degrees about x.
pub const TILTED_RELIEF_NORMAL: DVec3 =
    DVec3::new(0.0, -0.766_044_443_118_978, 0.642_787_609_686_539_3);

/// A disk: a height field with four steep bumps (slopes up to 57 degrees) over the square
/// [-1, 1]^2, turned 50 degrees about x: a graph over its plane (normal
/// [`TILTED_RELIEF_NORMAL`]) but folded seen down z. A grid, normals away from the plane.
pub fn tilted_relief(n: usize) -> PolygonMesh {
    let k = (n as f64).sqrt().round().max(3.0) as usize;
    const BUMPS: [(f64, f64, f64, f64); 4] = [
        (0.4, 0.3, 0.4, 0.16),
        (-0.5, -0.2, -0.35, 0.18),
        (0.0, -0.6, 0.25, 0.15),
        (-0.3, 0.6, 0.3, 0.18),
    ];
    let (sin, cos) = 50f64.to_radians().sin_cos();
    grid_mesh(k, k, false, Faces::Triangles, |i, j| {
        let (x, y) = (
            -1.0 + 2.0 * i as f64 / (k - 1) as f64,
            -1.0 + 2.0 * j as f64 / (k - 1) as f64,
        );
        let z: f64 = BUMPS
            .iter()
            .map(|&(bx, by, a, sigma)| {
                a * (-((x - bx).powi(2) + (y - by).powi(2)) / (2.0 * sigma * sigma)).exp()
            })
            .sum();
        DVec3::new(x, y * cos - z * sin, y * sin + z * cos)
    })
}

/// A disk: a strip 0.8 wide and about 8 long whose centre line is an S in the xz plane (two
/// opposite arcs of 220 degrees, radius 0.8), its width along y twisted by up to 17 degrees:
/// its normals span more than a half-turn, so every plane projection folds it. A grid.
pub fn s_strip(n: usize) -> PolygonMesh {
    const RADIUS: f64 = 0.8;
    const LEAD: f64 = 0.4;
    const GAP: f64 = 1.0;
    const WIDTH: f64 = 0.8;
    let arc = RADIUS * 220f64.to_radians();
    let length = 2.0 * (LEAD + arc) + GAP;
    let heading =
        |s: f64| ((s - LEAD).clamp(0.0, arc) - (s - LEAD - arc - GAP).clamp(0.0, arc)) / RADIUS;
    let across = ((n as f64 * WIDTH / length).sqrt().round() as usize).max(2);
    let along = (n / across).max(2);
    const FINE: usize = 8;
    let centers = trace(length, (along - 1) * FINE, |s| {
        DVec3::new(heading(s).cos(), 0.0, heading(s).sin())
    });
    grid_mesh(along, across, false, Faces::Triangles, |i, j| {
        let s = length * j as f64 / (along - 1) as f64;
        let normal = DVec3::new(-heading(s).sin(), 0.0, heading(s).cos());
        let twist = 0.3 * (TAU * s / length).sin();
        let ruling = DVec3::Y * twist.cos() + normal * twist.sin();
        centers[j * FINE] + ruling * (WIDTH * (i as f64 / (across - 1) as f64 - 0.5))
    })
}

/// A disk, though named a tube: 200 degrees of a tube of radius 0.5 around an arc of 150
/// degrees (radius 1.6), centred on the tube's outer side. One boundary loop.
pub fn partial_tube(n: usize) -> PolygonMesh {
    const STEPS: usize = 512;
    let arc = |t: f64| {
        let angle = t * 150f64.to_radians();
        DVec3::new(1.6 * angle.sin(), 0.0, 1.6 * (1.0 - angle.cos()))
    };
    let samples = (0..=STEPS)
        .map(|i| (arc(i as f64 / STEPS as f64), 0.5, 1.0))
        .collect();
    let mut spine = Spine::new(samples, false);
    spine.turn_to(0.5, arc(0.5) - DVec3::new(0.0, 0.0, 1.6));
    ring_surface(n, [End::Open, End::Open], false, |t, u| {
        spine.point(t, (u - 0.5) * 200.0 / 360.0)
    })
}

/// An annulus: an open tube around an arc of 60 degrees (radius 3), radius 0.35 in the middle
/// flaring to 1.1 at both open ends (at 55 degrees to the axis there). Two boundary loops.
pub fn flared_tube(n: usize) -> PolygonMesh {
    const STEPS: usize = 512;
    let samples = (0..=STEPS)
        .map(|i| {
            let t = i as f64 / STEPS as f64;
            let angle = t * 60f64.to_radians();
            let center = DVec3::new(3.0 * angle.sin(), 0.0, 3.0 * (1.0 - angle.cos()));
            (center, 0.35 + 0.75 * (2.0 * t - 1.0).abs().powi(3), 1.0)
        })
        .collect();
    let spine = Spine::new(samples, false);
    ring_surface(n, [End::Open, End::Open], true, |t, u| spine.point(t, u))
}

/// An annulus: a round tube of radius 0.3 around 200 degrees of a circle of radius 1, open at
/// both ends. The ends face each other across the gap, so the projection around any axis
/// folds it (rays from the axis through the bend meet the tube twice). Two boundary loops.
pub fn bent_tube(n: usize) -> PolygonMesh {
    const STEPS: usize = 512;
    let samples = (0..=STEPS)
        .map(|i| {
            let angle = i as f64 / STEPS as f64 * 200f64.to_radians();
            (DVec3::new(angle.sin(), 0.0, 1.0 - angle.cos()), 0.3, 1.0)
        })
        .collect();
    let spine = Spine::new(samples, false);
    ring_surface(n, [End::Open, End::Open], true, |t, u| spine.point(t, u))
}

/// Closed genus 1: a tube of radius 0.3 around the (2, 3) torus knot (a trefoil:
/// `((2 + cos 3s) cos 2s, (2 + cos 3s) sin 2s, sin 3s)`). A grid of rings.
pub fn torus_knot_tube(n: usize) -> PolygonMesh {
    const STEPS: usize = 2048;
    const RADIUS: f64 = 0.3;
    let samples = (0..=STEPS)
        .map(|i| {
            let s = TAU * (i % STEPS) as f64 / STEPS as f64;
            let r = 2.0 + (3.0 * s).cos();
            let center = DVec3::new(r * (2.0 * s).cos(), r * (2.0 * s).sin(), (3.0 * s).sin());
            (center, RADIUS, 1.0)
        })
        .collect();
    let spine = Spine::new(samples, true);
    let length = spine.length();
    let h = edge_for(length * TAU * RADIUS, n);
    let rows = ((length / (h * 3f64.sqrt() / 2.0)).round() as usize).max(3);
    let cols = ((TAU * RADIUS / h).round() as usize).max(3);
    torus_grid(rows, cols, |i, j| {
        spine.point(j as f64 / rows as f64, i as f64 / cols as f64)
    })
}

/// Closed genus 1: a square plate 2 x 2, 0.3 thick, with a round hole of radius 0.45 through
/// its middle; sharp edges. A grid: around the hole, and around the plate's cross-section.
pub fn plate_with_hole(n: usize) -> PolygonMesh {
    const HOLE: f64 = 0.45;
    const THICK: f64 = 0.3;
    let area = 2.0 * (4.0 - std::f64::consts::PI * HOLE * HOLE) + (8.0 + TAU * HOLE) * THICK;
    let h = edge_for(area, n);
    // A multiple of 8 around, so that the square's corners are vertices.
    let around = (((8.0 + TAU * HOLE) / 2.0 / h / 8.0).round() as usize).max(1) * 8;
    let across = ((1.15 - HOLE) / h).round().max(2.0) as usize;
    let wall = (THICK / h).round().max(1.0) as usize;
    // The cross-section, inner top edge first: out along the top, down the outer wall, in along
    // the bottom and up the hole: (fraction of the way from the hole to the square, z).
    let mut section = Vec::new();
    let step = |k: usize, count: usize| k as f64 / count as f64;
    section.extend((0..across).map(|k| (step(k, across), THICK / 2.0)));
    section.extend((0..wall).map(|k| (1.0, THICK / 2.0 - THICK * step(k, wall))));
    section.extend((0..across).map(|k| (1.0 - step(k, across), -THICK / 2.0)));
    section.extend((0..wall).map(|k| (0.0, -THICK / 2.0 + THICK * step(k, wall))));
    torus_grid(around, section.len(), |i, j| {
        let angle = TAU * j as f64 / around as f64;
        let (sin, cos) = angle.sin_cos();
        let square = 1.0 / cos.abs().max(sin.abs());
        let (fraction, z) = section[i];
        let rho = HOLE + (square - HOLE) * fraction;
        DVec3::new(rho * cos, rho * sin, z)
    })
}

/// Two components, both closed genus 0: a unit sphere (1002 vertices) at the origin and a
/// sphere of radius 0.45 (492 vertices) centred at (2.5, 0.3, 0), the second's indices after
/// the first's. 1494 vertices, 2980 triangles.
pub fn two_parts() -> PolygonMesh {
    let mut tris = geodesic_sphere(10);
    let mut small = geodesic_sphere(7);
    for p in &mut small.positions {
        *p = *p * 0.45 + DVec3::new(2.5, 0.3, 0.0);
    }
    tris.append(small);
    tris.into_mesh(None)
}

/// Faces of [`with_atlas`]'s cube along each chart side.
pub const ATLAS_CELLS: usize = 12;

/// The cube [-1, 1]^3 (12 x 12 cells a face) with texture coordinates from three charts of two
/// adjacent faces each (+z with +x, +y with -z, -x with -y), each unfolded flat without
/// distortion into a 0.6 x 0.3 rectangle of the unit square, the three apart.
///
/// Texture coordinates are per vertex, so each chart has its own vertices: the copies along
/// the seams make the mesh three components, each an open disk (one boundary loop, 325
/// vertices, 576 triangles), that weld into the closed cube. Triangles are counter-clockwise
/// seen from outside and in texture space alike.
pub fn with_atlas() -> PolygonMesh {
    const K: usize = ATLAS_CELLS;
    // (corner, first face's a and b directions): the first face is corner + 2 [0, 1] a +
    // 2 [0, 1] b, normal a x b; the second folds down over the edge at a = 1.
    let charts = [
        (DVec3::new(-1.0, -1.0, 1.0), DVec3::X, DVec3::Y),
        (DVec3::new(1.0, 1.0, 1.0), DVec3::NEG_Z, DVec3::NEG_X),
        (DVec3::new(-1.0, 1.0, -1.0), DVec3::NEG_Y, DVec3::Z),
    ];
    let mut tris = Tris::default();
    let mut texcoords = Vec::new();
    for (c, &(corner, a, b)) in charts.iter().enumerate() {
        let normal = a.cross(b);
        let chart = grid_mesh(K + 1, 2 * K + 1, false, Faces::Triangles, |i, j| {
            let (s, t) = (i as f64 / K as f64, j as f64 / K as f64);
            corner + (a * s.min(1.0) + b * t - normal * (s - 1.0).max(0.0)) * 2.0
        });
        for j in 0..=K {
            for i in 0..=2 * K {
                let (s, t) = (i as f64 / K as f64, j as f64 / K as f64);
                texcoords.push(DVec2::new(
                    0.2 + 0.3 * s,
                    0.025 + 0.325 * c as f64 + 0.3 * t,
                ));
            }
        }
        tris.append(Tris::from_mesh(&chart));
    }
    tris.into_mesh(Some(texcoords))
}

/// Closed genus 2: a slab of 5 x 3 x 1 unit cubes with two square holes through it (the
/// cubes at (1, 1) and (3, 1) left out), its boundary faces each cut into `k x k` squares,
/// outward. No centre sees every face once, and no ring runs through both holes.
pub fn two_hole_slab(k: usize) -> PolygonMesh {
    let filled = |x: i32, y: i32, z: i32| {
        (0..5).contains(&x) && (0..3).contains(&y) && z == 0 && !(y == 1 && (x == 1 || x == 3))
    };
    let mut index: HashMap<[i64; 3], u32> = HashMap::new();
    let (mut positions, mut offsets, mut vertices) = (Vec::new(), vec![0u32], Vec::new());
    let mut vertex = |p: DVec3| {
        let key = (p * k as f64).round().as_i64vec3().to_array();
        *index.entry(key).or_insert_with(|| {
            positions.push(p);
            positions.len() as u32 - 1
        })
    };
    let axes = [DVec3::X, DVec3::Y, DVec3::Z];
    for x in -1..6 {
        for y in -1..4 {
            for z in -1..2 {
                if !filled(x, y, z) {
                    continue;
                }
                let cell = DVec3::new(x as f64, y as f64, z as f64);
                for (a, &normal) in axes.iter().enumerate() {
                    for sign in [-1i32, 1] {
                        let step = normal.as_ivec3() * sign;
                        if filled(x + step.x, y + step.y, z + step.z) {
                            continue;
                        }
                        // The face square to `normal` on the `sign` side, spanned by two
                        // axes in the order that makes it counter-clockwise seen from outside.
                        let (mut s, mut t) = (axes[(a + 1) % 3], axes[(a + 2) % 3]);
                        if sign < 0 {
                            std::mem::swap(&mut s, &mut t);
                        }
                        let base = cell + normal * f64::from(sign.max(0));
                        for i in 0..k {
                            for j in 0..k {
                                let at = |di: usize, dj: usize| {
                                    base + s * ((i + di) as f64 / k as f64)
                                        + t * ((j + dj) as f64 / k as f64)
                                };
                                for p in [at(0, 0), at(1, 0), at(1, 1), at(0, 1)] {
                                    let v = vertex(p);
                                    vertices.push(v);
                                }
                                offsets.push(vertices.len() as u32);
                            }
                        }
                    }
                }
            }
        }
    }
    PolygonMesh::new(positions, offsets, vertices, None).unwrap()
}
