//! Every mesh reader on arbitrary bytes: the first byte picks the reader, so one corpus (seeded
//! with each format's fixtures, prefixed by their selector) drives all of them.
#![no_main]

use libfuzzer_sys::fuzz_target;
use raglines::{mesh_edges, read_mesh, read_obj, read_off, read_ply, read_stl, EdgeSelection};

fuzz_target!(|data: &[u8]| {
    let Some((&selector, bytes)) = data.split_first() else {
        return;
    };
    let result = match selector % 5 {
        0 => read_obj(bytes),
        1 => read_ply(bytes),
        2 => read_off(bytes),
        3 => read_stl(bytes),
        _ => read_mesh(bytes, None).map(|(mesh, _)| mesh),
    };
    if let Ok(mesh) = result {
        // What a reader returns must be a valid mesh whose edges can be taken.
        mesh.validate().expect("a reader returned an invalid mesh");
        let all = mesh_edges(&mesh, EdgeSelection::All).expect("edges of a read mesh");
        let creases = mesh_edges(&mesh, EdgeSelection::MinDihedral { degrees: 30.0 }).unwrap();
        assert!(creases.len() <= all.len());
        let _ = mesh.is_closed();
    }
});
