//! Height grids: their meshes, their reading from grayscale PNG files, and surfaces fitted to
//! the edges of a terrain's mesh (the paper's Fig. 4).

use crate::common::*;
use glam::{DVec2, DVec3};
use raglines::{
    EdgeSelection, Error, GrayImage, HeightGrid, LineSet, MeshLines, Parametrization, PolygonMesh,
    Smoothness, Surface, Topology,
};

/// Asserts a PNG parse error and returns its position and message.
fn png_error(result: Result<GrayImage, Error>) -> (String, String) {
    match result {
        Err(Error::Parse {
            format,
            position,
            message,
        }) => {
            assert_eq!(format, "PNG");
            assert!(!message.is_empty());
            (position, message)
        }
        other => panic!("expected a PNG parse error, got {other:?}"),
    }
}

/// The CRC of a PNG chunk (type and data), to forge headers in tests.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xedb8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// A copy of a PNG whose IHDR declares another size, with a valid CRC.
fn with_declared_size(png: &[u8], width: u32, height: u32) -> Vec<u8> {
    let mut bytes = png.to_vec();
    bytes[16..20].copy_from_slice(&width.to_be_bytes());
    bytes[20..24].copy_from_slice(&height.to_be_bytes());
    let crc = crc32(&bytes[12..29]);
    bytes[29..33].copy_from_slice(&crc.to_be_bytes());
    bytes
}

/// The analytic terrain of the Fig. 4 test: a ridge along y with a sharp crest at x = 1/2
/// and sharp feet at 1/2 +- RIDGE_HALF_WIDTH, on a smooth slope.
const RIDGE_HEIGHT: f64 = 0.3;
const RIDGE_HALF_WIDTH: f64 = 0.2;
fn terrain(x: f64, y: f64) -> f64 {
    RIDGE_HEIGHT * (1.0 - (x - 0.5).abs() / RIDGE_HALF_WIDTH).max(0.0)
        + 0.1 * x
        + 0.15 * y
        + 0.05 * (3.0 * y).sin()
}

/// Samples per axis of the terrain grid (x = 1/2 is sample 20), and the noise added to it.
const TERRAIN_N: usize = 41;
const NOISE: f64 = 0.01;

/// The noisy terrain on the unit square, its mesh edges as lines with uv = (x, y), and the
/// noise-free heights.
fn noisy_terrain() -> (HeightGrid, LineSet, Vec<f64>) {
    let n = TERRAIN_N;
    let h = 1.0 / (n - 1) as f64;
    let mut rng = Rng::new(4);
    let clean: Vec<f64> = (0..n * n)
        .map(|k| terrain((k % n) as f64 * h, (k / n) as f64 * h))
        .collect();
    // Uniform noise of standard deviation NOISE.
    let noisy = clean
        .iter()
        .map(|z| z + NOISE * 3f64.sqrt() * rng.range(-1.0, 1.0))
        .collect();
    let grid = HeightGrid::new(noisy, n, n, h, h).unwrap();
    let mesh = grid.to_mesh();
    // An open height field over xy: auto picks the planar parametrization, which maps the
    // grid onto the unit square exactly.
    let mesh_lines = MeshLines::new(&mesh, EdgeSelection::All, None).unwrap();
    assert_eq!(mesh_lines.parametrization.name(), "planar");
    assert_eq!(mesh_lines.lines.topology(), Topology::Plane);
    (grid, mesh_lines.lines, clean)
}

fn rms(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, count) = values.fold((0.0, 0usize), |(s, c), v| (s + v * v, c + 1));
    (sum / count as f64).sqrt()
}

/// The surface at the grid's vertices (the grid `n x n` is at their uv exactly).
fn at_vertices(surface: &Surface) -> Vec<DVec3> {
    let mesh = surface.evaluate_grid(TERRAIN_N, TERRAIN_N).unwrap();
    mesh.positions
        .chunks_exact(3)
        .map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64))
        .collect()
}

/// The slope dz/dx across the ridge of the row-averaged surface, at fine steps of u: pairs of
/// (u at the step's middle, slope).
fn ridge_profile(surface: &Surface) -> Vec<(f64, f64)> {
    let steps = 160;
    let profile: Vec<DVec3> = (0..=steps)
        .map(|s| {
            let u = s as f64 / steps as f64;
            (0..TERRAIN_N)
                .map(|j| {
                    let v = j as f64 / (TERRAIN_N - 1) as f64;
                    surface.evaluate(DVec2::new(u, v)).position
                })
                .sum::<DVec3>()
                / TERRAIN_N as f64
        })
        .collect();
    profile
        .windows(2)
        .enumerate()
        .map(|(s, w)| {
            (
                (s as f64 + 0.5) / steps as f64,
                (w[1].z - w[0].z) / (w[1].x - w[0].x),
            )
        })
        .collect()
}

/// Where the row-averaged surface turns over the crest: from the last step left of it whose
/// slope still has 3/4 of the analytic left slope's share of the change (from the mean of the
/// two sides), to the first step right of it down by 3/4 towards the right slope. The analytic
/// terrain turns at a point, u = 1/2.
fn crest_turn(profile: &[(f64, f64)]) -> (f64, f64) {
    let (left, right) = (
        RIDGE_HEIGHT / RIDGE_HALF_WIDTH + 0.1,
        -RIDGE_HEIGHT / RIDGE_HALF_WIDTH + 0.1,
    );
    let middle = 0.5 * (left + right);
    let (high, low) = (
        middle + 0.75 * (left - middle),
        middle + 0.75 * (right - middle),
    );
    let crest = profile
        .iter()
        .filter(|(u, _)| (u - 0.5).abs() < 0.5 * RIDGE_HALF_WIDTH);
    let first_low = crest.clone().find(|(_, s)| *s <= low).unwrap().0;
    let mut crest = crest;
    let last_high = crest
        .rfind(|(u, s)| *s >= high && *u < first_low)
        .unwrap()
        .0;
    (last_high, first_low)
}

/// The mean slope of the profile over the u range, and the analytic one there.
fn mean_slope(profile: &[(f64, f64)], from: f64, to: f64) -> f64 {
    let inside: Vec<f64> = profile
        .iter()
        .filter(|(u, _)| (from..=to).contains(u))
        .map(|p| p.1)
        .collect();
    inside.iter().sum::<f64>() / inside.len() as f64
}

tests! {
    fn mesh_has_the_grid_layout_and_faces_up() {
        let (nx, ny) = (5, 4);
        let heights: Vec<f64> = (0..nx * ny).map(|k| ((k * 7) % 5) as f64 - 2.0).collect();
        let grid = HeightGrid::new(heights.clone(), nx, ny, 0.5, 2.0)
            .unwrap()
            .with_origin(DVec2::new(10.0, -3.0))
            .unwrap();
        let mesh = grid.to_mesh();
        assert_eq!(mesh.texcoords, None);
        let planar = Parametrization::Planar(None).apply(&mesh).unwrap();
        assert_eq!(mesh.positions.len(), nx * ny);
        assert_eq!(mesh.face_count(), 2 * (nx - 1) * (ny - 1));
        for j in 0..ny {
            for i in 0..nx {
                let expected = DVec3::new(10.0 + 0.5 * i as f64, -3.0 + 2.0 * j as f64, heights[j * nx + i]);
                assert_eq!(mesh.positions[j * nx + i], expected);
                let uv = planar.uv[j * nx + i];
                assert_eq!(uv, DVec2::new(i as f64 / 4.0, j as f64 / 3.0));
            }
        }
        for face in mesh.faces() {
            assert_eq!(face.len(), 3);
            let [a, b, c] = [0, 1, 2].map(|k| mesh.positions[face[k] as usize]);
            // Seen from +z counter-clockwise: the normal's z is twice the xy area of the
            // triangle (a cell's half: 0.5 * 2 / 2), whatever the heights.
            assert!(((b - a).cross(c - a).z - 1.0).abs() < 1e-12, "face {face:?}");
            // Every triangle has the cell's diagonal from (i, j) to (i + 1, j + 1).
            let first = face[0] as usize;
            assert!(face.contains(&((first + nx + 1) as u32)), "face {face:?}");
        }
        // Horizontal, vertical and diagonal edges.
        let edges = face_edges(&mesh);
        assert_eq!(edges.len(), (nx - 1) * ny + nx * (ny - 1) + (nx - 1) * (ny - 1));
        assert!(PolygonMesh::new(mesh.positions.clone(), mesh.face_offsets.clone(), mesh.face_vertices.clone(), mesh.texcoords.clone()).is_ok());
    }

    fn height_grid_refuses_bad_arguments() {
        let argument = |r: Result<HeightGrid, Error>| match r {
            Err(Error::InvalidArgument { argument, .. }) => argument,
            Err(Error::InvalidParameter { name, .. }) => name,
            Err(Error::NotFinite { argument, .. }) => argument,
            other => panic!("expected an error, got {other:?}"),
        };
        assert_eq!(argument(HeightGrid::new(vec![0.0; 3], 1, 3, 1.0, 1.0)), "nx");
        assert_eq!(argument(HeightGrid::new(vec![0.0; 3], 3, 1, 1.0, 1.0)), "ny");
        assert_eq!(argument(HeightGrid::new(vec![0.0; 5], 2, 3, 1.0, 1.0)), "heights");
        assert_eq!(argument(HeightGrid::new(vec![0.0, 1.0, f64::NAN, 0.0], 2, 2, 1.0, 1.0)), "heights");
        assert_eq!(argument(HeightGrid::new(vec![0.0; 4], 2, 2, 0.0, 1.0)), "dx");
        assert_eq!(argument(HeightGrid::new(vec![0.0; 4], 2, 2, 1.0, f64::INFINITY)), "dy");
        assert_eq!(argument(HeightGrid::new(vec![0.0; 4], usize::MAX, 2, 1.0, 1.0)), "nx");
        let image = GrayImage { width: 2, height: 2, values: vec![1.0, f64::NAN, 2.0, 3.0], bit_depth: 8 };
        let error = HeightGrid::from_image(&image, 1.0, 1.0, 1.0).unwrap_err();
        assert!(error.to_string().contains("column 1, row 0"), "{error}");
        let full = GrayImage { values: vec![1.0; 4], ..image };
        assert_eq!(argument(HeightGrid::from_image(&full, 1.0, 1.0, f64::NAN)), "z_scale");
    }

    fn sixteen_bit_png_becomes_a_grid_with_row_zero_on_top() {
        // 3 x 2 pixels; the top row is 0, 1000, 65535.
        let values = [0u16, 1000, 65535, 7, 8, 9];
        let image = GrayImage::from_png(&gray16(3, 2, &values)).unwrap();
        assert_eq!((image.width, image.height, image.bit_depth), (3, 2, 16));
        assert_eq!(image.values, values.map(f64::from).to_vec());
        let grid = HeightGrid::from_image(&image, 2.0, 5.0, 0.5).unwrap();
        assert_eq!((grid.nx(), grid.ny()), (3, 2));
        // The image's bottom row (7, 8, 9) is y = 0; its top row is y = dy.
        assert_eq!(grid.point(0, 0), DVec3::new(0.0, 0.0, 3.5));
        assert_eq!(grid.point(2, 0), DVec3::new(4.0, 0.0, 4.5));
        assert_eq!(grid.point(1, 1), DVec3::new(2.0, 5.0, 500.0));
        assert_eq!(grid.point(2, 1), DVec3::new(4.0, 5.0, 32767.5));
    }

    fn eight_bit_and_low_bit_pngs_keep_raw_samples() {
        let values = [0u8, 17, 128, 255, 3, 4];
        let png8 = encode_png(2, 3, png::ColorType::Grayscale, png::BitDepth::Eight, None, &values);
        let image = GrayImage::from_png(&png8).unwrap();
        assert_eq!((image.width, image.height, image.bit_depth), (2, 3, 8));
        assert_eq!(image.values, values.map(f64::from).to_vec());
        let grid = HeightGrid::from_image(&image, 1.0, 1.0, 2.0).unwrap();
        assert_eq!(grid.heights(), &[6.0, 8.0, 256.0, 510.0, 0.0, 34.0]);
        // 2-bit samples 0..3, five per row: packed 2 bytes per row, most significant first.
        let rows = [[0b00_01_10_11u8, 0b01_000000], [0b11_10_01_00, 0b10_000000]];
        let png2 = encode_png(5, 2, png::ColorType::Grayscale, png::BitDepth::Two, None, rows.as_flattened());
        let image = GrayImage::from_png(&png2).unwrap();
        assert_eq!(image.bit_depth, 2);
        assert_eq!(image.values, vec![0.0, 1.0, 2.0, 3.0, 1.0, 3.0, 2.0, 1.0, 0.0, 2.0]);
    }

    fn transparent_pixels_have_no_data() {
        // Gray + alpha, 16-bit: alpha 0 is no data, any other alpha keeps the sample.
        let pixels: [(u16, u16); 4] = [(10, 65535), (20, 0), (30, 1), (40, 65535)];
        let data: Vec<u8> = pixels.iter().flat_map(|(v, a)| [v.to_be_bytes(), a.to_be_bytes()]).flatten().collect();
        let png = encode_png(2, 2, png::ColorType::GrayscaleAlpha, png::BitDepth::Sixteen, None, &data);
        let image = GrayImage::from_png(&png).unwrap();
        assert_eq!(image.values[0], 10.0);
        assert!(image.values[1].is_nan());
        assert_eq!(&image.values[2..], &[30.0, 40.0]);
        // Gray with a tRNS gray value: that value is no data.
        let png = encode_png(3, 1, png::ColorType::Grayscale, png::BitDepth::Eight, Some(vec![0, 5]), &[5, 6, 7]);
        let image = GrayImage::from_png(&png).unwrap();
        assert!(image.values[0].is_nan());
        assert_eq!(&image.values[1..], &[6.0, 7.0]);
    }

    fn colour_png_is_refused_with_a_clear_message() {
        let rgb = encode_png(2, 1, png::ColorType::Rgb, png::BitDepth::Eight, None, &[1, 2, 3, 4, 5, 6]);
        let (position, message) = png_error(GrayImage::from_png(&rgb));
        assert_eq!(position, "byte 25 (IHDR colour type)");
        assert!(message.contains("Rgb is not grayscale"), "{message}");
        assert!(message.contains("convert the image to one channel"), "{message}");
        let palette = {
            let mut bytes = Vec::new();
            let mut encoder = png::Encoder::new(&mut bytes, 1, 1);
            encoder.set_color(png::ColorType::Indexed);
            encoder.set_palette(vec![0, 0, 0]);
            let mut writer = encoder.write_header().unwrap();
            writer.write_image_data(&[0]).unwrap();
            writer.finish().unwrap();
            bytes
        };
        let (_, message) = png_error(GrayImage::from_png(&palette));
        assert!(message.contains("Indexed is not grayscale"), "{message}");
    }

    fn malformed_and_truncated_pngs_are_parse_errors() {
        let good = gray16(4, 3, &[1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]);
        assert!(GrayImage::from_png(&good).is_ok());
        png_error(GrayImage::from_png(&[]));
        let (_, message) = png_error(GrayImage::from_png(b"GIF89a not a png at all"));
        assert!(message.to_lowercase().contains("signature"), "{message}");
        // Every truncation, and every single corrupted byte, fails cleanly (no panic).
        for len in 0..good.len() - 12 {
            let (position, _) = png_error(GrayImage::from_png(&good[..len]));
            assert!(position == "end of file" || position.starts_with("byte "), "{position}");
        }
        assert_eq!(png_error(GrayImage::from_png(&good[..good.len() - 20])).0, "end of file");
        for k in 0..good.len() {
            let mut bytes = good.clone();
            bytes[k] ^= 0x5a;
            // Some bytes carry no checked meaning (an ancillary flag); none may panic, and
            // the chunk CRCs catch every change inside a chunk the decoder reads.
            if let Ok(image) = GrayImage::from_png(&bytes) {
                assert_eq!(image.values.len(), image.width * image.height);
            }
        }
        let mut bad_crc = good.clone();
        bad_crc[30] ^= 1;
        let (position, _) = png_error(GrayImage::from_png(&bad_crc));
        assert!(position.starts_with("byte "), "{position}");
    }

    fn declared_sizes_the_file_cannot_hold_are_refused_before_allocating() {
        let small = encode_png(2, 2, png::ColorType::Grayscale, png::BitDepth::Eight, None, &[1, 2, 3, 4]);
        let (position, message) = png_error(GrayImage::from_png(&with_declared_size(&small, 60_000, 60_000)));
        assert_eq!(position, "byte 16 (IHDR width and height)");
        assert!(message.contains(&format!("more than the {}", raglines::MAX_PIXELS)), "{message}");
        let (_, message) = png_error(GrayImage::from_png(&with_declared_size(&small, 2_000, 2_000)));
        assert!(message.contains("cannot be stored in a file of"), "{message}");
    }

    fn terrain_surface_follows_the_data_at_small_sigma_and_keeps_the_ridge_sharp() {
        let (grid, lines, _) = noisy_terrain();
        let h = 1.0 / (TERRAIN_N - 1) as f64;
        let edges = (TERRAIN_N - 1) * TERRAIN_N * 2 + (TERRAIN_N - 1) * (TERRAIN_N - 1);
        assert_eq!(lines.len(), edges);
        let diagonal = lines.diagonal();
        // sigma a quarter of the spacing: a vertex's own six edges outweigh the rest.
        let surface = Surface::new(lines, Smoothness::new(0.25 * h).unwrap()).unwrap();
        let fitted = at_vertices(&surface);
        let error = rms((0..fitted.len()).map(|k| (fitted[k] - grid.point(k % TERRAIN_N, k / TERRAIN_N)).length()));
        // Following the data: well below the noise itself, and a small part of the scene.
        assert!(error < 0.3 * NOISE, "rms {error}");
        assert!(error < 2e-3 * diagonal, "rms {error}, diagonal {diagonal}");
        // The ridge keeps its kink: the turn over the crest takes less than 1.5 sample spacings
        // and sits within half a spacing of u = 1/2, and each flank keeps its analytic slope
        // (+-a/w plus the terrain's 0.1) to 10 % between one spacing from the crest and the feet.
        let profile = ridge_profile(&surface);
        let (start, end) = crest_turn(&profile);
        assert!(end - start < 1.5 * h, "turn from {start} to {end}, spacing {h}");
        assert!((0.5 * (start + end) - 0.5).abs() <= 0.5 * h, "turn from {start} to {end}");
        let kink = RIDGE_HEIGHT / RIDGE_HALF_WIDTH;
        let (left, right) = (0.5 - RIDGE_HALF_WIDTH + h, 0.5 - h);
        let flank = mean_slope(&profile, left, right);
        assert!((flank - (kink + 0.1)).abs() < 0.1 * kink, "left flank {flank}");
        let flank = mean_slope(&profile, 1.0 - right, 1.0 - left);
        assert!((flank - (0.1 - kink)).abs() < 0.1 * kink, "right flank {flank}");
    }

    fn terrain_surface_at_larger_sigma_is_closer_to_the_clean_shape_than_the_data() {
        let (grid, lines, clean) = noisy_terrain();
        let h = 1.0 / (TERRAIN_N - 1) as f64;
        let noisy_error = rms((0..clean.len()).map(|k| grid.heights()[k] - clean[k]));
        let surface = Surface::new(lines, Smoothness::new(1.5 * h).unwrap()).unwrap();
        // The vertical distance from each fitted point to the clean terrain at its own x, y
        // (a parametric surface's point need not sit above its vertex).
        let fitted = at_vertices(&surface);
        let smooth_error = rms(fitted.iter().map(|p| p.z - terrain(p.x, p.y)));
        assert!(smooth_error < 0.8 * noisy_error, "fitted {smooth_error}, data {noisy_error}");
        // And the larger sigma does round the crest (over more than two spacings): the
        // criterion above measures sharpness.
        let (start, end) = crest_turn(&ridge_profile(&surface));
        assert!(end - start > 2.0 * h, "turn from {start} to {end}, spacing {h}");
    }
}
