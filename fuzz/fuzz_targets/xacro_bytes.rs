//! Raw bytes into the xacro expander (and what it makes into the URDF loader): an expansion
//! or an error, never a panic, a hang or an unbounded text. Includes resolve in the seeds'
//! folder (`fuzz/corpus/xacro_bytes`, files of our own), never elsewhere by a relative path;
//! the environment is never read.
#![no_main]

use libfuzzer_sys::fuzz_target;
use lv5150_kin::urdf;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let options = urdf::UrdfOptions {
        use_ros_package_path: false,
        base_dir: Some(concat!(env!("CARGO_MANIFEST_DIR"), "/corpus/xacro_bytes").into()),
        ..urdf::UrdfOptions::default()
    };
    if let Ok(expanded) = urdf::expand_xacro_str(&text, &options) {
        assert!(expanded.len() as u64 <= urdf::MAX_BYTES, "{} bytes", expanded.len());
        if let Ok(model) = urdf::load_urdf_str(&expanded, &options) {
            lv5150_fuzz::exercise_model(&model);
        }
    }
});
