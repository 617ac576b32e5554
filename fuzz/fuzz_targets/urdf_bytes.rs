//! Raw bytes into the URDF loader: it must return a model or an error, never panic or hang.
#![no_main]

use libfuzzer_sys::fuzz_target;
use lv5150_kin::{Arm, CollisionModel, urdf};

fuzz_target!(|data: &[u8]| {
    // The loader takes text; invalid UTF-8 is the caller's (load_urdf's) error.
    let text = String::from_utf8_lossy(data);
    let options = urdf::UrdfOptions {
        use_ros_package_path: false,
        ..urdf::UrdfOptions::default()
    };
    let arm = Arm::from_urdf_str(&text, &options);
    if let Ok(model) = urdf::load_urdf_str(&text, &options) {
        assert!(arm.is_ok());
        lv5150_fuzz::exercise_model(&model);
        let _ = CollisionModel::from_urdf(&model, true);
    } else {
        assert!(arm.is_err());
    }
});
