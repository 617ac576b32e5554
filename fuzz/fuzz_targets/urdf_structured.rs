//! A structure-aware generator of near-valid URDF: a Lab-Volt-like chain whose joints get
//! random origins, axes, limits and types, with links and joints added, dropped or rewired.
#![no_main]

use libfuzzer_sys::fuzz_target;
use lv5150_fuzz::urdf_gen::Robot;
use lv5150_kin::{CollisionModel, urdf};

fuzz_target!(|robot: Robot| {
    let xml = robot.to_xml();
    let options = urdf::UrdfOptions {
        use_ros_package_path: false,
        tool_link: robot.tool_link(),
        ..urdf::UrdfOptions::default()
    };
    if let Ok(model) = urdf::load_urdf_str(&xml, &options) {
        lv5150_fuzz::exercise_model(&model);
        let _ = CollisionModel::from_urdf(&model, true);
    }
});
