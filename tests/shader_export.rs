//! `sepao shaders` (#25): the emitted kernels are the kernels. Each compiles on its own with no
//! include path; pipelines built from the emitted SPIR-V give AO bit-identical to the built-in
//! pipelines for every technique × variant; the frame table written reads back as the plan
//! uploads it; bad input is a clear error.

mod common;

use common::*;
use sepao::ao::plan::Kernel;
use sepao::experiments::report::Report;
use sepao::experiments::shader_export::{export, read_frames_bin, ShaderExportOptions};
use sepao::gpu::Frame;
use sepao::{AoParams, TapLayout};

/// Every technique × variant, the depth MIP and the pixel layout for the paper's forms, and the
/// compact taps and the other blurs for the cross forms.
fn plans() -> Vec<AoParams> {
    let mut all: Vec<AoParams> = configs().map(|(technique, variant)| AoParams { technique, variant, size: 7, ..AoParams::default() }).collect();
    for technique in sepao::Technique::ALL {
        for variant in [sepao::Variant::Full, sepao::Variant::Separable] {
            all.push(AoParams { technique, variant, size: 7, radius: 2.0, depth_mip: true, ..AoParams::default() });
            all.push(AoParams { technique, variant, size: 7, layout: TapLayout::Pixel, ..AoParams::default() });
        }
        // the compact taps' prefilter in both formats (with the MIP's levels), and the other blurs
        let cross = if technique.weighted_sums() { sepao::Variant::SeparablePolar } else { sepao::Variant::SeparableNaive };
        let compact = AoParams { technique, variant: cross, size: 7, radius: 2.0, depth_mip: true, ..AoParams::default() };
        all.push(AoParams { tap_depth: sepao::TapDepth::R16f, blur_kind: sepao::BlurKind::Separable, ..compact });
        all.push(AoParams { tap_depth: sepao::TapDepth::R32f, blur_kind: sepao::BlurKind::Box, depth_mip: false, ..compact });
    }
    all
}

#[test]
fn each_emitted_kernel_compiles_on_its_own() {
    for params in plans() {
        let exported = export(&ShaderExportOptions { params, ..Default::default() }).unwrap_or_else(|e| panic!("{params:?}: {e}"));
        assert_eq!(exported.kernels.len(), exported.plan.passes.len());
        for k in &exported.kernels {
            let what = format!("{} {} {}", params.technique, params.variant, k.file_name);
            assert!(!k.glsl.contains("#include"), "{what}: an #include is left");
            assert!(k.glsl.starts_with("#version 450\n"), "{what}: #version must stay first");
            // shaderc, with no include callback: anything not in the file fails here.
            let words = sepao::shaders::compile_compute(&k.file_name, &k.glsl).unwrap_or_else(|e| panic!("{what}: {e}"));
            assert_eq!(words, k.spirv, "{what}: the .spv is not this source compiled");
            // The header lists every binding the source declares, and the constants' values.
            for b in &k.bindings {
                assert!(k.glsl.contains(&format!("//   binding {}  {}", b.binding, b.name)), "{what}: binding {} missing from the header", b.name);
            }
            for (id, name, value) in &k.spec_constants {
                assert!(k.glsl.contains(&format!("//   {id}  {name:<12} {value}")), "{what}: constant {name} missing from the header");
            }
        }
    }
}

/// The emitted shaders, built into the pipelines instead of the built-in SPIR-V (with the same
/// specialisation constants, which a pipeline sets whatever the defaults), render the same AO
/// bit for bit, raw and blurred: the emitted files are the kernels. At 96 × 72 on the default
/// scene.
#[test]
fn pipelines_from_the_emitted_spirv_give_bit_identical_ao() {
    let device = Gpu::new();
    let scene = default_scene();
    let (w, h) = (96, 72);
    let mut built_in = Frame::ao_only(&device, &scene, w, h).unwrap();
    let mut emitted = Frame::ao_only(&device, &scene, w, h).unwrap();
    for params in plans() {
        let params = AoParams { radius: if params.depth_mip { 4.0 * scene.suggested_radius } else { scene.suggested_radius }, ..params };
        built_in.record_ao(&params).unwrap();
        built_in.run().unwrap();
        let exported = export(&ShaderExportOptions { params, width: w, height: h, ..Default::default() }).unwrap();
        for k in &exported.kernels {
            emitted.replace_kernel_spirv(k.kernel, k.spirv.clone()).unwrap();
        }
        emitted.record_ao(&params).unwrap();
        emitted.run().unwrap();
        let what = format!("{} {} {}{}", params.technique, params.variant, params.layout, if params.depth_mip { " MIP" } else { "" });
        let bits = |v: Vec<f32>| v.into_iter().map(f32::to_bits).collect::<Vec<u32>>();
        assert_eq!(bits(emitted.read_ao_raw().unwrap()), bits(built_in.read_ao_raw().unwrap()), "{what}: raw AO differs");
        assert_eq!(bits(emitted.read_ao().unwrap()), bits(built_in.read_ao().unwrap()), "{what}: final AO differs");
    }
    // And the replacement is real: a kernel that writes nothing but 0.5 changes the image.
    let params = AoParams { variant: sepao::Variant::Full, size: 5, blur: false, radius: scene.suggested_radius, ..AoParams::default() };
    let source = "#version 450\nlayout(local_size_x_id = 4, local_size_y_id = 5) in;\nlayout(set = 0, binding = 3, r32f) uniform writeonly image2D u_ao_raw;\n\
                  void main() { imageStore(u_ao_raw, ivec2(gl_GlobalInvocationID.xy), vec4(0.5)); }\n";
    emitted.replace_kernel_spirv(Kernel::Full, sepao::shaders::compile_compute("half.comp", source).unwrap()).unwrap();
    emitted.record_ao(&params).unwrap();
    emitted.run().unwrap();
    assert!(emitted.read_ao_raw().unwrap().iter().all(|&v| v == 0.5), "the replaced kernel did not run");
}

#[test]
fn the_frame_table_written_reads_back_as_the_plan_uploads_it() {
    let scratch = Scratch::new("shaders-frames");
    for (i, params) in [
        AoParams { technique: sepao::Technique::Gtao, variant: sepao::Variant::Full, size: 9, ..AoParams::default() },
        AoParams { variant: sepao::Variant::Separable, pattern: 8, ..AoParams::default() },
    ]
    .into_iter()
    .enumerate()
    {
        // a folder of its own, so that nothing the other plan wrote can stand in for this one's
        let dir = scratch.join(format!("plan{i}"));
        let exported = export(&ShaderExportOptions { params, ..Default::default() }).unwrap();
        let files = exported.write(&dir).unwrap();
        assert!(files.iter().any(|f| f.ends_with("README.md")));
        let expected = sepao::ao::pattern::FrameTable::new(&params).dirs;
        assert_eq!(read_frames_bin(&dir.join("frames.bin")).unwrap(), expected);
        let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("frames.json")).unwrap()).unwrap();
        let from_json: Vec<[i32; 2]> = serde_json::from_value(json["dirs"].clone()).unwrap();
        assert_eq!(from_json, expected);
        // Each pass's shader and SPIR-V are there, the SPIR-V as little-endian words.
        for k in &exported.kernels {
            let spv = std::fs::read(dir.join(&k.file_name).with_extension("spv")).unwrap();
            assert_eq!(&spv[..4], &0x0723_0203u32.to_le_bytes(), "{}: not SPIR-V", k.file_name);
            let readme = std::fs::read_to_string(dir.join("README.md")).unwrap();
            assert!(readme.contains(&k.file_name), "README.md does not list {}", k.file_name);
        }
    }
}

#[test]
fn bad_input_is_a_clear_error() {
    let dir = Scratch::new("shaders-bad");
    let o = sepao(&["shaders", "--technique", "hbao", "--variant", "separable-polar", "--out", dir.join("x").to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && stderr.contains("does not apply") && !stderr.contains("panicked"), "{stderr}");
    // An output folder that cannot be made: a file stands where a folder must go.
    let file = dir.join("a-file");
    std::fs::write(&file, b"").unwrap();
    let target = file.join("shaders");
    let o = sepao(&["shaders", "--out", target.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && stderr.contains(target.to_str().unwrap()) && !stderr.contains("panicked"), "{stderr}");
    let o = sepao(&["shaders", "--size", "4", "--out", dir.join("y").to_str().unwrap()]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("size 4"));
    let o = sepao(&["shaders", "--fov", "400", "--out", dir.join("z").to_str().unwrap()]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("field of view 400"));
    // The happy path writes every file it names.
    let good = dir.join("good");
    let o = sepao(&["shaders", "--technique", "gtao", "--variant", "separable-naive", "--depth-mip", "--out", good.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let written: Vec<String> = String::from_utf8_lossy(&o.stdout).lines().filter_map(|l| l.strip_prefix("wrote ").map(str::to_string)).collect();
    // depth MIP, line x, naive y, blur: four kernels and their SPIR-V, the table twice, the README
    assert_eq!(written.len(), 4 * 2 + 3, "{written:?}");
    assert!(written.iter().all(|f| std::path::Path::new(f).exists()));
}
