//! Every WGSL file parses and validates with naga, and agrees with the Rust side's layout.

use std::collections::BTreeSet;
use std::path::Path;

use lv5150_viz::shaders;

fn validate(file_name: &str, wgsl: &str) -> Result<naga::Module, String> {
    let module = naga::front::wgsl::parse_str(wgsl)
        .map_err(|e| format!("{file_name} does not parse:\n{}", e.emit_to_string(wgsl)))?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .map_err(|e| format!("{file_name} does not validate:\n{}", e.emit_to_string(wgsl)))?;
    Ok(module)
}

#[test]
fn every_shader_file_is_embedded() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let on_disk: BTreeSet<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|entry| entry.unwrap().path())
        .filter(|path| {
            path.extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("wgsl"))
        })
        .map(|path| path.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    let embedded: BTreeSet<String> = shaders::ALL
        .iter()
        .map(|s| s.file_name.to_owned())
        .collect();
    assert_eq!(on_disk, embedded, "shaders/ and shaders::ALL disagree");
    for shader in shaders::ALL {
        let prelude = std::fs::read_to_string(dir.join("common/frame.wgsl")).unwrap();
        assert_eq!(prelude, shaders::PRELUDE, "common/frame.wgsl is stale");
        let text = std::fs::read_to_string(dir.join(shader.file_name)).unwrap();
        assert_eq!(
            prelude + &text,
            shader.wgsl,
            "{} is stale",
            shader.file_name
        );
    }
}

#[test]
fn every_shader_validates_with_naga() {
    for shader in shaders::ALL {
        let module = validate(shader.file_name, shader.wgsl).unwrap_or_else(|e| panic!("{e}"));
        let entry_points: BTreeSet<(&str, naga::ShaderStage)> = module
            .entry_points
            .iter()
            .map(|e| (e.name.as_str(), e.stage))
            .collect();
        assert!(
            entry_points.contains(&("vs_main", naga::ShaderStage::Vertex))
                && entry_points.contains(&("fs_main", naga::ShaderStage::Fragment)),
            "{}: entry points are {entry_points:?}",
            shader.file_name
        );
    }
}

#[test]
fn frame_uniform_has_the_size_the_renderer_writes() {
    for shader in shaders::ALL {
        let module = validate(shader.file_name, shader.wgsl).unwrap_or_else(|e| panic!("{e}"));
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).unwrap();
        let frame = module
            .global_variables
            .iter()
            .find(|(_, var)| var.space == naga::AddressSpace::Uniform)
            .map_or_else(
                || panic!("{}: no uniform", shader.file_name),
                |(_, var)| var.ty,
            );
        assert_eq!(
            u64::from(layouter[frame].size),
            shaders::FRAME_UNIFORM_BYTES,
            "{}: struct Frame size",
            shader.file_name
        );
    }
}

#[test]
fn validation_catches_a_broken_shader() {
    // The check above is only worth something if it can fail.
    let broken = shaders::MESH
        .wgsl
        .replace("return target_color(rgb, in.color.a);", "return rgb;");
    assert_ne!(broken, shaders::MESH.wgsl);
    assert!(validate("broken mesh.wgsl", &broken).is_err());
    assert!(validate("garbage.wgsl", "fn main( {").is_err());
}

/// Each entry point translates to GLSL ES 3.00, what the page's WebGL2 fallback runs (a
/// construct WebGL2 lacks would fail here rather than on the page).
#[test]
fn every_shader_translates_for_webgl2() {
    for shader in shaders::ALL {
        let module = validate(shader.file_name, shader.wgsl).unwrap_or_else(|e| panic!("{e}"));
        let info = naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&module)
        .unwrap();
        for (stage, entry) in [
            (naga::ShaderStage::Vertex, "vs_main"),
            (naga::ShaderStage::Fragment, "fs_main"),
        ] {
            let options = naga::back::glsl::Options {
                version: naga::back::glsl::Version::Embedded {
                    version: 300,
                    is_webgl: true,
                },
                ..naga::back::glsl::Options::default()
            };
            let pipeline = naga::back::glsl::PipelineOptions {
                shader_stage: stage,
                entry_point: entry.into(),
                multiview: None,
            };
            let mut glsl = String::new();
            naga::back::glsl::Writer::new(
                &mut glsl,
                &module,
                &info,
                &options,
                &pipeline,
                naga::proc::BoundsCheckPolicies::default(),
            )
            .and_then(|mut w| w.write())
            .unwrap_or_else(|e| panic!("{} {entry}: {e}", shader.file_name));
            assert!(glsl.starts_with("#version 300 es"), "{}", shader.file_name);
        }
    }
}
