//! Raw bytes into the MuJoCo MJCF reader and the URDF loader behind it: a model or an error,
//! never a panic or a hang; a loaded model passes the checks of the URDF targets. Includes
//! resolve in the seeds' folder (`fuzz/corpus/mjcf_bytes`, files of our own).
#![no_main]

use libfuzzer_sys::fuzz_target;
use lv5150_kin::{CollisionModel, mjcf, urdf};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let options = urdf::UrdfOptions {
        use_ros_package_path: false,
        base_dir: Some(concat!(env!("CARGO_MANIFEST_DIR"), "/corpus/mjcf_bytes").into()),
        ..urdf::UrdfOptions::default()
    };
    if let Ok(model) = mjcf::load_mjcf_str(&text, &options) {
        lv5150_fuzz::exercise_model(&model);
        let _ = CollisionModel::from_urdf(&model, true);
    }
});
