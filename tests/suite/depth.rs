//! Lines from depth maps: on a rendered scene with known edges, the detected segments lie on
//! the true edges and cover them, and the surface fitted to them recovers the scene.

use crate::common::*;
use glam::{DVec2, DVec3};
use raglines::{
    detect_depth_lines, DepthLineOptions, DepthMap, Error, GrayImage, Line, LineSet, Smoothness,
    Surface, Topology,
};

const WIDTH: usize = 160;
const HEIGHT: usize = 120;

/// An axis-aligned box seen from the front: pixel columns `c0..=c1`, rows `r0..=r1`.
#[derive(Clone, Copy)]
struct Block {
    c0: f64,
    c1: f64,
    r0: f64,
    r1: f64,
}

impl Block {
    /// Whether image point (c, r) is inside: the box's pixels and half a pixel around their
    /// centres.
    fn contains(&self, c: f64, r: f64) -> bool {
        (self.c0 - 0.5..self.c1 + 0.5).contains(&c) && (self.r0 - 0.5..self.r1 + 0.5).contains(&r)
    }
}

/// Three boxes (the third shows a front and a side face, with a crease between them) in front
/// of a back wall tilted in x that meets a floor along row 80 (a crease), and a hole with no
/// data on the floor. Depths run from 120 to about 216, in pixel-like units.
const BOX_A: Block = Block {
    c0: 20.0,
    c1: 59.0,
    r0: 15.0,
    r1: 54.0,
};
const BOX_B: Block = Block {
    c0: 70.0,
    c1: 99.0,
    r0: 40.0,
    r1: 99.0,
};
const BOX_C: Block = Block {
    c0: 110.0,
    c1: 141.0,
    r0: 25.0,
    r1: 64.0,
};
const HOLE: Block = Block {
    c0: 30.0,
    c1: 39.0,
    r0: 95.0,
    r1: 104.0,
};
/// Box C's front face ends at this column; its side face recedes from there.
const C_CREASE: f64 = 129.0;
const FLOOR_ROW: f64 = 80.0;

fn background(c: f64, r: f64) -> f64 {
    200.0 + 0.1 * c - 0.8 * (r - FLOOR_ROW).max(0.0)
}

fn box_depth(index: usize, c: f64, _r: f64) -> f64 {
    match index {
        0 => 120.0,
        1 => 150.0,
        _ => 135.0 + 1.5 * (c - C_CREASE).max(0.0),
    }
}

const BOXES: [Block; 3] = [BOX_A, BOX_B, BOX_C];

/// Which surface a pixel shows: 0 the background, 1 + i box i, `None` the hole.
fn layer(c: f64, r: f64) -> Option<usize> {
    if HOLE.contains(c, r) {
        return None;
    }
    Some(
        BOXES
            .iter()
            .position(|b| b.contains(c, r))
            .map_or(0, |i| i + 1),
    )
}

/// The scene's depth at pixel centre (c, r) (integers inside the image), `None` in the hole.
fn true_depth(c: f64, r: f64) -> Option<f64> {
    layer(c, r).map(|l| match l {
        0 => background(c, r),
        i => box_depth(i - 1, c, r),
    })
}

/// The scene's depth image at `scale` times the resolution (1 = 160 x 120), with uniform noise of
/// +-0.2 depth units; the hole is NaN.
fn render(scale: usize, seed: u64) -> DepthMap {
    let (w, h) = (WIDTH * scale, HEIGHT * scale);
    let mut rng = Rng::new(seed);
    let depth = (0..w * h)
        .map(|k| {
            // The pixel centre in the 160 x 120 image's coordinates.
            let to_scene = |i: usize| (i as f64 + 0.5) / scale as f64 - 0.5;
            true_depth(to_scene(k % w), to_scene(k / w))
                .map_or(f64::NAN, |z| z + rng.range(-0.2, 0.2))
        })
        .collect();
    DepthMap::new(depth, w, h).unwrap()
}

/// A true 3-D edge, densely sampled: `(x, y, z)` with x = column, y = HEIGHT - 1 - row.
struct TrueEdge {
    name: String,
    samples: Vec<DVec3>,
    length: f64,
}

/// An edge from image point `a` to `b` (column, row), its depth given along it.
fn true_edge(name: String, a: DVec2, b: DVec2, depth: impl Fn(f64, f64) -> f64) -> TrueEdge {
    let length = (b - a).length();
    let n = (4.0 * length).ceil() as usize;
    let samples = (0..=n)
        .map(|s| {
            let p = a + (b - a) * (s as f64 / n as f64);
            DVec3::new(p.x, (HEIGHT - 1) as f64 - p.y, depth(p.x, p.y))
        })
        .collect();
    TrueEdge {
        name,
        samples,
        length,
    }
}

/// Every edge of the scene: each box's outline twice (its own depth at the occluding edge,
/// the background's where it disappears behind the box), at the pixel boundary; the two
/// creases; the outline of the hole; the image border through the pixel centres.
fn true_edges() -> Vec<TrueEdge> {
    let mut edges = Vec::new();
    let outline = |b: &Block| {
        let (l, r, t, bo) = (b.c0 - 0.5, b.c1 + 0.5, b.r0 - 0.5, b.r1 + 0.5);
        [
            (DVec2::new(l, t), DVec2::new(r, t)),
            (DVec2::new(r, t), DVec2::new(r, bo)),
            (DVec2::new(r, bo), DVec2::new(l, bo)),
            (DVec2::new(l, bo), DVec2::new(l, t)),
        ]
    };
    for (i, b) in BOXES.iter().enumerate() {
        for (side, (p, q)) in outline(b).into_iter().enumerate() {
            let inside =
                move |c: f64, r: f64| box_depth(i, c.clamp(b.c0, b.c1), r.clamp(b.r0, b.r1));
            edges.push(true_edge(format!("box {i} side {side} near"), p, q, inside));
            edges.push(true_edge(
                format!("box {i} side {side} far"),
                p,
                q,
                background,
            ));
        }
    }
    for (side, (p, q)) in outline(&HOLE).into_iter().enumerate() {
        edges.push(true_edge(format!("hole side {side}"), p, q, background));
    }
    let crease = |a: f64, b: f64| (DVec2::new(a, FLOOR_ROW), DVec2::new(b, FLOOR_ROW));
    for (p, q) in [
        crease(0.0, BOX_B.c0 - 0.5),
        crease(BOX_B.c1 + 0.5, (WIDTH - 1) as f64),
    ] {
        edges.push(true_edge("floor crease".into(), p, q, background));
    }
    let (top, bottom) = (
        DVec2::new(C_CREASE, BOX_C.r0 - 0.5),
        DVec2::new(C_CREASE, BOX_C.r1 + 0.5),
    );
    edges.push(true_edge("box 2 crease".into(), top, bottom, |c, r| {
        box_depth(2, c, r)
    }));
    let (right, low) = ((WIDTH - 1) as f64, (HEIGHT - 1) as f64);
    let corners = [
        DVec2::ZERO,
        DVec2::new(right, 0.0),
        DVec2::new(right, low),
        DVec2::new(0.0, low),
    ];
    for side in 0..4 {
        let on_border = |c: f64, r: f64| true_depth(c.round(), r.round()).unwrap();
        edges.push(true_edge(
            format!("border {side}"),
            corners[side],
            corners[(side + 1) % 4],
            on_border,
        ));
    }
    edges
}

/// Image-space tolerance for a detected line to lie on a true edge, in pixels.
const IMAGE_TOLERANCE: f64 = 1.5;
/// Depth tolerance: 1 % of the scene's depth range (about 96), which is 2.5 times the noise
/// and covers the half-pixel offset of a far-side line on the floor (0.4).
const DEPTH_TOLERANCE: f64 = 0.96;

/// Whether a point lies on some true edge: within the image tolerance of one of its samples
/// and within the depth tolerance of that sample's depth.
fn on_true_edge(p: DVec3, edges: &[TrueEdge]) -> bool {
    edges.iter().any(|e| {
        e.samples.iter().any(|s| {
            (s.truncate() - p.truncate()).length() <= IMAGE_TOLERANCE
                && (s.z - p.z).abs() <= DEPTH_TOLERANCE
        })
    })
}

/// Whether a true-edge sample is covered: some line passes within the image tolerance, with
/// its depth at the nearest point within the depth tolerance.
fn covered(sample: DVec3, lines: &[Line]) -> bool {
    lines.iter().any(|l| {
        let (a, b) = (l.p0.truncate(), l.p1.truncate());
        let t = ((sample.truncate() - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
        let nearest = l.p0 + (l.p1 - l.p0) * t;
        (nearest.truncate() - sample.truncate()).length() <= IMAGE_TOLERANCE
            && (nearest.z - sample.z).abs() <= DEPTH_TOLERANCE
    })
}

/// The depth range of the scene.
fn depth_range() -> f64 {
    let depths: Vec<f64> = (0..WIDTH * HEIGHT)
        .filter_map(|k| true_depth((k % WIDTH) as f64, (k / WIDTH) as f64))
        .collect();
    depths.iter().cloned().fold(f64::MIN, f64::max)
        - depths.iter().cloned().fold(f64::MAX, f64::min)
}

/// How far (in pixels, in each direction, up to 7) a pixel is from another surface or the
/// hole; pixels outside the image do not count.
fn distance_to_discontinuity(column: usize, row: usize) -> i32 {
    let (c, r) = (column as f64, row as f64);
    let here = layer(c, r);
    let same_within = |d: i32| {
        (-d..=d).all(|dr| {
            (-d..=d).all(|dc| {
                let (cc, rr) = (c + dc as f64, r + dr as f64);
                cc < 0.0
                    || rr < 0.0
                    || cc >= WIDTH as f64
                    || rr >= HEIGHT as f64
                    || layer(cc, rr) == here
            })
        })
    };
    (1..=7).find(|&d| !same_within(d)).unwrap_or(8) - 1
}

/// The sorted depth errors of the surface fitted to `lines` (half a pixel sigma, stretch 0.1)
/// at the pixels with data that `keep(column, row, distance to a discontinuity, distance to
/// the image border)` selects.
fn surface_errors(lines: &[Line], keep: impl Fn(usize, usize, i32, usize) -> bool) -> Vec<f64> {
    let set = LineSet::new(lines.to_vec(), Topology::Plane).unwrap();
    // sigma: half a pixel (1 / 159 in u), so that the near and far lines of a jump, one pixel
    // apart, do not blend 3 pixels from it. stretch 0.1 rather than 0.5: a line's Gaussian
    // then reaches past its ends by about its own length / 10, not across a neighbour.
    let smoothness = Smoothness::new(0.003).unwrap().with_stretch(0.1).unwrap();
    let surface = Surface::new(set, smoothness).unwrap();
    let mesh = surface.evaluate_grid(WIDTH, HEIGHT).unwrap();
    let mut errors = Vec::new();
    for row in 0..HEIGHT {
        for column in 0..WIDTH {
            let from_border = column
                .min(row)
                .min(WIDTH - 1 - column)
                .min(HEIGHT - 1 - row);
            let Some(truth) = true_depth(column as f64, row as f64) else {
                continue;
            };
            if !keep(
                column,
                row,
                distance_to_discontinuity(column, row),
                from_border,
            ) {
                continue;
            }
            // Grid vertex (i, j) is at u = i / (WIDTH - 1), v = j / (HEIGHT - 1): the pixel's uv.
            let vertex = (HEIGHT - 1 - row) * WIDTH + column;
            errors.push((mesh.positions[3 * vertex + 2] as f64 - truth).abs());
        }
    }
    errors.sort_by(f64::total_cmp);
    errors
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

fn argument_of(result: Result<DepthMap, Error>) -> (&'static str, String) {
    match result {
        Err(e @ Error::InvalidArgument { argument, .. }) => (argument, e.to_string()),
        Err(e @ Error::InvalidParameter { name, .. }) => (name, e.to_string()),
        other => panic!("expected an argument error, got {other:?}"),
    }
}

tests! {
    fn detected_segments_lie_on_the_true_edges_and_cover_them() {
        // The features alone: no interior lines.
        let features = DepthLineOptions { fill_spacing: 0, ..Default::default() };
        let lines = detect_depth_lines(&render(1, 7), &features).unwrap();
        let edges = true_edges();
        for line in &lines {
            let steps = (line.p1 - line.p0).truncate().length().ceil() as usize * 2;
            for s in 0..=steps {
                let p = line.p0 + (line.p1 - line.p0) * (s as f64 / steps as f64);
                assert!(on_true_edge(p, &edges), "line {:?} -> {:?} strays at {p:?}", line.p0, line.p1);
            }
            // uv proportional to the image coordinates.
            let scale = DVec2::new(1.0 / (WIDTH - 1) as f64, 1.0 / (HEIGHT - 1) as f64);
            assert_eq!(line.uv0, line.p0.truncate() * scale);
            assert_eq!(line.uv1, line.p1.truncate() * scale);
        }
        // Recall over the edges longer than 8 pixels: each at least 3/4 covered (creases stop
        // crease_radius + 1 pixels short of discontinuities and the border), and 90 % of the
        // total length.
        let (mut total, mut found) = (0.0, 0.0);
        for edge in edges.iter().filter(|e| e.length > 8.0) {
            let hit = edge.samples.iter().filter(|&&s| covered(s, &lines)).count();
            let fraction = hit as f64 / edge.samples.len() as f64;
            assert!(fraction >= 0.75, "{}: {:.0} % covered", edge.name, 100.0 * fraction);
            total += edge.length;
            found += fraction * edge.length;
        }
        assert!(found >= 0.9 * total, "{found} of {total} pixels of edges covered");
    }

    fn fitted_surface_recovers_the_scene() {
        let range = depth_range();
        assert!((range - 96.0).abs() < 1.0, "range {range}");
        let lines = detect_depth_lines(&render(1, 7), &DepthLineOptions::default()).unwrap();
        let errors = surface_errors(&lines, |_, _, jump, _| jump >= 3);
        assert!(errors.len() > WIDTH * HEIGHT / 2, "{} pixels", errors.len());
        let (median, p90) = (percentile(&errors, 0.5), percentile(&errors, 0.9));
        // Between lines the surface takes the nearest lines' linear values: exact on the
        // boxes, off by the floor's slope (0.8 per pixel) times the distance across to the
        // nearest line there, at most half the fill spacing.
        assert!(median < 0.005 * range, "median {median}");
        assert!(p90 < 0.02 * range, "90th percentile {p90}");
    }

    fn far_side_lines_keep_the_background_next_to_a_box() {
        // With interior lines every 16 pixels, the far-side lines are what the background
        // between them has near an object: without them it takes the object's depth.
        let range = depth_range();
        let depth = render(1, 7);
        let sparse = DepthLineOptions { fill_spacing: 16, ..Default::default() };
        let near_only = DepthLineOptions { far_side: false, ..sparse };
        let band = |lines: &[Line]| {
            let errors = surface_errors(lines, |_, _, jump, _| (3..6).contains(&jump));
            percentile(&errors, 0.9)
        };
        let with = band(&detect_depth_lines(&depth, &sparse).unwrap());
        let without = band(&detect_depth_lines(&depth, &near_only).unwrap());
        assert!(with < 0.02 * range, "p90 3 to 5 pixels from a jump: {with}");
        assert!(without > 0.25 * range, "p90 3 to 5 pixels from a jump without far sides: {without}");
    }

    fn border_lines_keep_the_surface_from_extrapolating_at_the_edges() {
        // With interior lines every 32 pixels, the border lines are what the pixels near the
        // image's edge have: without them the surface there extends lines from elsewhere.
        let range = depth_range();
        let depth = render(1, 7);
        let sparse = DepthLineOptions { fill_spacing: 32, ..Default::default() };
        let no_border = DepthLineOptions { border: false, ..sparse };
        let band = |lines: &[Line]| {
            let errors = surface_errors(lines, |_, _, jump, border| jump >= 3 && border < 6);
            percentile(&errors, 0.99)
        };
        let with = band(&detect_depth_lines(&depth, &sparse).unwrap());
        let without = band(&detect_depth_lines(&depth, &no_border).unwrap());
        assert!(with < 0.05 * range, "p99 within 6 pixels of the border: {with}");
        assert!(without > 0.25 * range, "p99 within 6 pixels of the border without border lines: {without}");
    }

    fn constant_depth_gives_the_four_border_lines() {
        let depth = DepthMap::new(vec![50.0; 20 * 10], 20, 10).unwrap();
        let whole = DepthLineOptions { fill_spacing: 0, max_length: f64::INFINITY, ..Default::default() };
        let mut lines = detect_depth_lines(&depth, &whole).unwrap();
        assert_eq!(lines.len(), 4);
        lines.sort_by(|a, b| a.p0.to_array().partial_cmp(&b.p0.to_array()).unwrap());
        let expected = [
            ([0.0, 0.0], [0.0, 9.0]),
            ([0.0, 9.0], [19.0, 9.0]),
            ([19.0, 0.0], [0.0, 0.0]),
            ([19.0, 9.0], [19.0, 0.0]),
        ];
        for (line, (a, b)) in lines.iter().zip(expected) {
            assert!((line.p0 - DVec2::from(a).extend(50.0)).length() < 1e-9, "{line:?}");
            assert!((line.p1 - DVec2::from(b).extend(50.0)).length() < 1e-9, "{line:?}");
        }
        let none = DepthLineOptions { border: false, ..whole };
        assert!(detect_depth_lines(&depth, &none).unwrap().is_empty());
    }

    fn depth_from_a_sixteen_bit_png_gives_the_same_lines() {
        let depth = render(1, 7);
        // Depth in hundredths in the file; the hole is 0, which has no data.
        let samples: Vec<u8> = depth
            .depth()
            .iter()
            .flat_map(|&z| (if z.is_nan() { 0 } else { (z * 100.0).round() as u16 }).to_be_bytes())
            .collect();
        let mut bytes = Vec::new();
        let mut encoder = png::Encoder::new(&mut bytes, WIDTH as u32, HEIGHT as u32);
        encoder.set_color(png::ColorType::Grayscale);
        encoder.set_depth(png::BitDepth::Sixteen);
        let mut writer = encoder.write_header().unwrap();
        writer.write_image_data(&samples).unwrap();
        writer.finish().unwrap();
        let image = GrayImage::from_png(&bytes).unwrap();
        let from_png = DepthMap::from_image(&image, 0.01).unwrap();
        assert!(from_png.at(35, 100).is_none() && from_png.at(0, 0).is_some());
        let direct = detect_depth_lines(&depth, &DepthLineOptions::default()).unwrap();
        let read = detect_depth_lines(&from_png, &DepthLineOptions::default()).unwrap();
        // Rounding to 0.005 moves no pixel across a threshold here; the fits move a little.
        assert_eq!(direct.len(), read.len());
        for (a, b) in direct.iter().zip(&read) {
            assert!((a.p0 - b.p0).length() < 0.01 && (a.p1 - b.p1).length() < 0.01, "{a:?} {b:?}");
        }
    }

    fn bad_depth_maps_and_options_are_refused() {
        let (argument, _) = argument_of(DepthMap::new(vec![], 0, 0));
        assert_eq!(argument, "width");
        let (argument, _) = argument_of(DepthMap::new(vec![1.0; 5], 5, 1));
        assert_eq!(argument, "height");
        let (argument, message) = argument_of(DepthMap::new(vec![1.0; 11], 4, 3));
        assert_eq!(argument, "depth");
        assert!(message.contains("11 values for 4 x 3 pixels"), "{message}");
        let (argument, message) = argument_of(DepthMap::new(vec![f64::NAN, 0.0, -1.0, f64::NAN], 2, 2));
        assert_eq!(argument, "depth");
        assert!(message.contains("no pixel has data"), "{message}");
        let (argument, message) = argument_of(DepthMap::new(vec![1.0, 2.0, f64::INFINITY, 1.0], 2, 2));
        assert_eq!(argument, "depth");
        assert!(message.contains("column 0, row 1"), "{message}");
        let image = GrayImage { width: 2, height: 2, values: vec![0.0; 4], bit_depth: 8 };
        assert_eq!(argument_of(DepthMap::from_image(&image, 1.0)).0, "depth");
        assert_eq!(argument_of(DepthMap::from_image(&image, 0.0)).0, "scale");
        let depth = DepthMap::new(vec![1.0; 4], 2, 2).unwrap();
        let refused = |options: DepthLineOptions| match detect_depth_lines(&depth, &options) {
            Err(Error::InvalidParameter { name, .. }) => name,
            other => panic!("expected a parameter error, got {other:?}"),
        };
        let defaults = DepthLineOptions::default();
        assert_eq!(refused(DepthLineOptions { jump_threshold: 0.0, ..defaults }), "jump_threshold");
        assert_eq!(refused(DepthLineOptions { crease_angle: f64::NAN, ..defaults }), "crease_angle");
        assert_eq!(refused(DepthLineOptions { crease_radius: 0, ..defaults }), "crease_radius");
        assert_eq!(refused(DepthLineOptions { straightness: -1.0, ..defaults }), "straightness");
        assert_eq!(refused(DepthLineOptions { depth_tolerance: 0.0, ..defaults }), "depth_tolerance");
        assert_eq!(refused(DepthLineOptions { min_length: f64::INFINITY, ..defaults }), "min_length");
        assert_eq!(refused(DepthLineOptions { max_length: 0.5, ..defaults }), "max_length");
    }
}

/// The detector's time on a 640 x 480 rendering of the scene (printed; run with
/// `--nocapture`), and its lines still on the true edges, scaled.
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn detector_time_at_640_by_480() {
    let depth = render(4, 7);
    let start = std::time::Instant::now();
    let all = detect_depth_lines(&depth, &DepthLineOptions::default()).unwrap();
    let elapsed = start.elapsed();
    println!(
        "detect_depth_lines on 640 x 480, defaults: {elapsed:?}, {} lines",
        all.len()
    );
    let features = DepthLineOptions {
        fill_spacing: 0,
        ..Default::default()
    };
    let start = std::time::Instant::now();
    let lines = detect_depth_lines(&depth, &features).unwrap();
    let elapsed = start.elapsed();
    println!(
        "detect_depth_lines on 640 x 480, no fill: {elapsed:?}, {} lines",
        lines.len()
    );
    let edges = true_edges();
    for line in &lines {
        // Back to the 160 x 120 scene: pixel centres of the big image are at (k + 1/2) / 4 - 1/2.
        let to_scene = |p: DVec3| {
            let c = (p.x + 0.5) / 4.0 - 0.5;
            let r = ((4 * HEIGHT - 1) as f64 - p.y + 0.5) / 4.0 - 0.5;
            DVec3::new(c, (HEIGHT - 1) as f64 - r, p.z)
        };
        for p in [line.p0, line.p1] {
            assert!(on_true_edge(to_scene(p), &edges), "{:?}", to_scene(p));
        }
    }
}
