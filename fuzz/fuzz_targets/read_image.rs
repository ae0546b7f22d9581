//! The grayscale PNG reader on arbitrary bytes, and what is made of the images it accepts:
//! height grids, depth maps and their lines.
#![no_main]

use libfuzzer_sys::fuzz_target;
use raglines::{detect_depth_lines, DepthLineOptions, DepthMap, GrayImage, HeightGrid};

fuzz_target!(|data: &[u8]| {
    let Ok(image) = GrayImage::from_png(data) else {
        return;
    };
    assert_eq!(image.values.len(), image.width * image.height);
    if let Ok(grid) = HeightGrid::from_image(&image, 1.0, 1.0, 0.01) {
        grid.to_mesh()
            .validate()
            .expect("a height grid's mesh is valid");
    }
    // Keep the detector to small images, so the fuzzer stays fast.
    if image.width * image.height <= 4096 {
        if let Ok(map) = DepthMap::from_image(&image, 1.0) {
            let _ = detect_depth_lines(&map, &DepthLineOptions::default());
        }
    }
});
