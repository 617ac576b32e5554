//! Generated Collada (`collada_gen::Dae`: near-valid files with hostile counts, references,
//! quoting, nesting and numbers) into the mesh reader: triangles or an error, never a panic,
//! a hang or an allocation beyond the stated bounds; what is read satisfies `check_mesh`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use lv5150_fuzz::collada_gen::Dae;
use lv5150_kin::mesh_file::parse_mesh_bytes;

fuzz_target!(|dae: Dae| {
    let bytes = dae.to_bytes();
    if let Ok(mesh) = parse_mesh_bytes(&bytes, "mesh.dae") {
        lv5150_fuzz::check_mesh(&mesh);
    }
});
