//! `sepao shaders` (#25): the emitted kernels are the kernels. Each `.comp` compiles on its own
//! with no include path into its `.spv`; each header states what its SPIR-V declares (checked
//! against a scan of the words and values written by hand); pipelines built from the emitted
//! `.spv` files give AO bit-identical to the built-in pipelines for every technique × variant;
//! the frame table written reads back as the plan uploads it; bad input is a clear error.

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
        // at half resolution: the downsample and the upsample around the passes, each rule and filter
        let rule = sepao::Downsample::ALL[all.len() % 3];
        all.push(AoParams { ao_scale: sepao::AoScale::Half, downsample: rule, ..compact });
        all.push(AoParams { variant: sepao::Variant::Full, ao_scale: sepao::AoScale::Half, upsample: sepao::Upsample::Bilinear, blur: false, ..compact });
    }
    all
}

/// The export written to `dir`, and each kernel's `.comp` text and `.spv` words read back from
/// the files (the bytes as little-endian words), as an engine would take them.
fn written(params: AoParams, dir: &std::path::Path) -> Vec<(Kernel, String, String, Vec<u32>)> {
    let exported = export(&ShaderExportOptions { params, ..Default::default() }).unwrap_or_else(|e| panic!("{params:?}: {e}"));
    exported.write(dir).unwrap_or_else(|e| panic!("{params:?}: {e}"));
    exported.kernels.iter().map(|k| (k.kernel, k.file_name.clone(), std::fs::read_to_string(dir.join(&k.file_name)).unwrap(), spv_words(&dir.join(&k.file_name).with_extension("spv")))).collect()
}

fn spv_words(path: &std::path::Path) -> Vec<u32> {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(bytes.len() % 4, 0, "{}: not whole words", path.display());
    bytes.chunks_exact(4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect()
}

/// The `.comp` on disk is self-contained and is the source of the `.spv` beside it: compiled with
/// no include path it gives exactly the `.spv`'s words. (The exporter compiles each kernel twice,
/// without its header to reflect it and with it; a `.spv` from any other text than the file
/// written fails here.)
#[test]
fn each_emitted_kernel_compiles_on_its_own_into_its_spv() {
    let scratch = Scratch::new("shaders-compile");
    for (i, params) in plans().into_iter().enumerate() {
        let dir = scratch.join(format!("plan{i}"));
        for (_, file_name, glsl, spv) in written(params, &dir) {
            let what = format!("{} {} {file_name}", params.technique, params.variant);
            assert!(!glsl.contains("#include"), "{what}: an #include is left");
            assert!(glsl.starts_with("#version 450\n"), "{what}: #version must stay first");
            // shaderc, with no include callback: anything not in the file fails here.
            let words = sepao::shaders::compile_compute(&file_name, &glsl).unwrap_or_else(|e| panic!("{what}: {e}"));
            assert!(words == spv, "{what}: the .spv is not the .comp beside it compiled");
        }
    }
}

/// What a header says, read back from its comment lines.
#[derive(Debug, Default)]
struct Header {
    /// (constant_id, name, value)
    spec: Vec<(u32, String, i32)>,
    /// (binding, name, descriptor, format, access, GLSL name)
    bindings: Vec<(u32, String, String, String, String, String)>,
    push_size: usize,
    /// (offset, type, name, value)
    push: Vec<(usize, String, String, String)>,
    /// The dispatches' workgroups, in order.
    dispatch: Vec<[u32; 2]>,
}

fn read_header(glsl: &str) -> Header {
    let mut h = Header::default();
    let groups = |text: &str| -> [u32; 2] {
        let n: Vec<u32> = text.split('×').map(|t| t.trim().parse().unwrap()).collect();
        [n[0], n[1]]
    };
    // the header: the comment lines after `#version`
    for line in glsl.lines().skip(1).take_while(|l| l.starts_with("//")) {
        let words: Vec<&str> = line.trim_start_matches('/').split_whitespace().collect();
        match words.as_slice() {
            ["binding", n, name, rest @ ..] if rest.len() >= 4 => {
                let k = rest.len();
                h.bindings.push((n.parse().unwrap(), name.to_string(), rest[..k - 3].join(" "), rest[k - 3].into(), rest[k - 2].into(), rest[k - 1].into()));
            }
            ["offset", o, ty, name, value @ ..] => h.push.push((o.parse().unwrap(), ty.to_string(), name.to_string(), value.join(" "))),
            [id, name, value] if id.parse::<u32>().is_ok() => h.spec.push((id.parse().unwrap(), name.to_string(), value.parse().unwrap())),
            ["level", _, ..] => h.dispatch.push(groups(line.split_once(": ").unwrap().1.trim_end_matches(" × 1 workgroups"))),
            ["Dispatch:", ..] if line.contains(": ⌈W") => {
                let tail = line.rsplit_once(": ").unwrap().1.trim_end_matches(" × 1.");
                h.dispatch.push(groups(tail));
            }
            ["Push", "constants", ..] => h.push_size = words[3].parse().unwrap(),
            _ => {}
        }
    }
    h
}

/// The SPIR-V's own declarations, by a scan of its words (no reflection library): the
/// (DescriptorSet, Binding) pairs, the SpecIds, and the member offsets of the struct inside the
/// push-constant block.
#[derive(Debug, Default)]
struct Declared {
    bindings: Vec<(u32, u32)>,
    spec_ids: Vec<u32>,
    push_offsets: Vec<u32>,
}

fn scan_spirv(words: &[u32]) -> Declared {
    const OP_TYPE_STRUCT: u32 = 30;
    const OP_TYPE_POINTER: u32 = 32;
    const OP_VARIABLE: u32 = 59;
    const OP_DECORATE: u32 = 71;
    const OP_MEMBER_DECORATE: u32 = 72;
    const SPEC_ID: u32 = 1;
    const BINDING: u32 = 33;
    const DESCRIPTOR_SET: u32 = 34;
    const OFFSET: u32 = 35;
    const PUSH_CONSTANT: u32 = 9;
    assert_eq!(words[0], 0x0723_0203, "not SPIR-V: the magic number");
    let (mut binding, mut set) = (std::collections::BTreeMap::new(), std::collections::BTreeMap::new());
    let (mut spec_ids, mut offsets, mut structs, mut pointers, mut push_pointer) = (Vec::new(), Vec::new(), std::collections::HashMap::new(), std::collections::HashMap::new(), None);
    let mut at = 5;
    while at < words.len() {
        let (count, opcode) = ((words[at] >> 16) as usize, words[at] & 0xffff);
        let op = &words[at + 1..at + count];
        match opcode {
            OP_DECORATE if op[1] == BINDING => {
                binding.insert(op[0], op[2]);
            }
            OP_DECORATE if op[1] == DESCRIPTOR_SET => {
                set.insert(op[0], op[2]);
            }
            OP_DECORATE if op[1] == SPEC_ID => spec_ids.push(op[2]),
            OP_MEMBER_DECORATE if op[2] == OFFSET => offsets.push((op[0], op[1], op[3])),
            OP_TYPE_STRUCT => {
                structs.insert(op[0], op[1..].to_vec());
            }
            OP_TYPE_POINTER => {
                pointers.insert(op[0], op[2]);
            }
            OP_VARIABLE if op[2] == PUSH_CONSTANT => push_pointer = Some(op[0]),
            _ => {}
        }
        at += count.max(1);
    }
    let mut bindings: Vec<(u32, u32)> = binding.iter().map(|(id, b)| (set[id], *b)).collect();
    bindings.sort_unstable();
    spec_ids.sort_unstable();
    // the block `AoPushBlock { AoPush params; }`: the offsets of its one member's struct
    let block = pointers[&push_pointer.expect("a push-constant block")];
    let inner = structs[&block][0];
    let mut push_offsets: Vec<u32> = offsets.iter().filter(|(s, _, _)| *s == inner).map(|&(_, _, o)| o).collect();
    push_offsets.sort_unstable();
    Declared { bindings, spec_ids, push_offsets }
}

/// The bindings each kernel's SPIR-V declares, written by hand from glsl/ with build.rs's
/// `AO_BINDINGS` numbers: what the kernel's code reads or writes in any of its modes (the
/// optimiser drops a declaration no code uses, e.g. ao_common.glsl's frame table in the blur, or
/// pass 1's sums, used only under `#if EST_WEIGHTED_SUMS`, for HBAO and GTAO):
/// (binding, name, descriptor, format, access, GLSL name), by binding.
/// A technique with a bent normal (GTAO, vb) declares its images too (glsl/include/bent.glsl):
/// written where the bent normal is made, pass 1's line vectors read by pass 2, whether the
/// plan computes it or not (the KERNEL_BENT constant decides at pipeline creation).
fn bindings_by_hand(kernel: Kernel, weighted_sums: bool, bent: bool, tap_format: &str) -> Vec<(u32, &'static str, &'static str, String, &'static str, String)> {
    let storage = |n, name, format: &str, access, glsl: &str| (n, name, "storage image", format.to_string(), access, glsl.to_string());
    let gbuffer = storage(0, "GBUFFER", "rgba32f", "readonly", "u_gbuffer");
    // what every tap-walking kernel reads: the G-buffer, the frame table, and the taps' depth
    // through the depth MIP or the compact chain (a specialisation constant picks which)
    let taps = || {
        vec![
            gbuffer.clone(),
            (1, "FRAMES", "uniform texel buffer", "-".to_string(), "read", "u_frames".to_string()),
            (6, "GBUFFER_MIP", "sampled image", "-".to_string(), "read", "u_gbuffer_mip".to_string()),
            (13, "TAP_DEPTH", "sampled image", "-".to_string(), "read", "u_tap_depth".to_string()),
        ]
    };
    let sums = |binding| if weighted_sums { vec![binding] } else { Vec::new() };
    let bent_images = |line: Option<&'static str>| {
        let mut images = Vec::new();
        if bent {
            if let Some(access) = line {
                images.push(storage(19, "BENT_LINE", "rgba32f", access, "u_bent_line"));
            }
            images.push(storage(20, "BENT_RAW", "rgba16f", "writeonly", "u_bent_raw"));
        }
        images
    };
    let mut all = match kernel {
        Kernel::Full | Kernel::Cross => [taps(), vec![storage(3, "AO_RAW", "r32f", "writeonly", "u_ao_raw")], bent_images(None)].concat(),
        Kernel::Line => [
            taps(),
            vec![
                storage(2, "OCC_LINE", "r32f", "writeonly", "u_occ_line"),
                storage(3, "AO_RAW", "r32f", "writeonly", "u_ao_raw"),
            ],
            sums(storage(5, "LINE_SUMS", "rg32f", "writeonly", "u_line_sums")),
            bent_images(Some("writeonly")),
        ]
        .concat(),
        Kernel::Transport => [
            taps(),
            vec![
                storage(2, "OCC_LINE", "r32f", "readonly", "u_occ_line"),
                storage(3, "AO_RAW", "r32f", "writeonly", "u_ao_raw"),
            ],
            sums(storage(5, "LINE_SUMS", "rg32f", "readonly", "u_line_sums")),
            bent_images(Some("readonly")),
        ]
        .concat(),
        // the normals and depths of the window; the x pass's image is written by one mode and read by another
        Kernel::Blur => vec![
            gbuffer,
            storage(3, "AO_RAW", "r32f", "readonly", "u_ao_raw"),
            storage(4, "AO", "r32f", "writeonly", "u_ao"),
            storage(15, "AO_BLUR_X", "r32f", "read-write", "u_ao_blur_x"),
            // and the bent normal's, filtered with the same weights where a plan has one
            storage(20, "BENT_RAW", "rgba16f", "readonly", "u_bent_raw"),
            storage(21, "BENT", "rgba16f", "writeonly", "u_bent"),
            storage(22, "BENT_BLUR_X", "rgba16f", "read-write", "u_bent_blur_x"),
        ],
        // DEPTH_MIP_LEVELS = 5 storage views; the chain has its level 0 besides
        Kernel::DepthMip => vec![gbuffer, storage(7, "GBUFFER_LEVELS", "rgba32f", "writeonly", "u_gbuffer_levels[5]")],
        Kernel::TapDepth => vec![gbuffer, storage(14, "TAP_DEPTH_LEVELS", tap_format, "writeonly", "u_tap_levels[6]")],
        Kernel::Accumulate => unreachable!("no plan here accumulates"),
        // --ao-scale 1/2: the frame's G-buffer in, one texel of each block out
        Kernel::Downsample => vec![storage(16, "GBUFFER_FULL", "rgba32f", "readonly", "u_gbuffer_full"), storage(18, "GBUFFER_HALF", "rgba32f", "writeonly", "u_gbuffer_half")],
        // both G-buffers, the half-size AO blurred or not (a mode bit picks which), the full-size AO out
        Kernel::Upsample => vec![
            gbuffer,
            storage(3, "AO_RAW", "r32f", "readonly", "u_ao_raw"),
            storage(4, "AO", "r32f", "readonly", "u_ao"),
            storage(16, "GBUFFER_FULL", "rgba32f", "readonly", "u_gbuffer_full"),
            storage(17, "AO_UPSAMPLED", "r32f", "writeonly", "u_ao_upsampled"),
        ],
    };
    all.sort_by_key(|b| b.0);
    all
}

/// The specialisation constants each kernel's SPIR-V declares, by hand from glsl/: the
/// tap-walking kernels read all of ao_common.glsl's but their mode where it selects nothing —
/// ao_full.comp has one mode, and ao_cross.comp's one switch (`POLAR`) is false without weighted
/// sums; the blur its mode and window (PATTERN); the prefilters their level (MODE), the compact
/// one also the pattern and its format's layers bit (TAP_DEPTH); every kernel its workgroup
/// (`local_size_x_id`).
fn spec_ids_by_hand(kernel: Kernel, weighted_sums: bool, bent: bool) -> Vec<u32> {
    // a technique with a bent normal reads BENT (8) in its AO kernels
    let with_bent = |mut ids: Vec<u32>| {
        if bent {
            ids.push(8);
        }
        ids
    };
    match kernel {
        Kernel::Full => with_bent(vec![1, 2, 3, 4, 5, 6, 7]),
        Kernel::Cross if !weighted_sums => with_bent(vec![1, 2, 3, 4, 5, 6, 7]),
        Kernel::Line | Kernel::Transport | Kernel::Cross => with_bent((0..8).collect()),
        Kernel::Blur => vec![0, 3, 4, 5, 8],
        // the compact prefilter also its pattern and format (the deinterleaved layers' bit, whether set or not)
        Kernel::TapDepth => vec![0, 3, 4, 5, 7],
        Kernel::DepthMip | Kernel::Downsample | Kernel::Upsample => vec![0, 4, 5],
        Kernel::Accumulate => unreachable!("no plan here accumulates"),
    }
}

/// Each header states what its SPIR-V declares, checked against the `.spv`'s own words and
/// against values written by hand: the bindings (number, build.rs name, descriptor type, format,
/// access, array size), the constants' ids under build.rs's `SPEC_IDS` names, the push block's 36
/// bytes at AoPush's offsets, and the dispatch for 1024 × 768 in 16 × 16 workgroups.
#[test]
fn each_header_states_what_its_spirv_declares() {
    let spec_names = ["MODE", "HALF_TAPS", "DIR_COUNT", "PATTERN", "WORKGROUP_X", "WORKGROUP_Y", "MIP_LEVELS", "TAP_DEPTH", "BENT"];
    let push_fields = [(0, "ivec2", "size"), (8, "vec2", "principal"), (16, "float", "inv_focal"), (20, "float", "radius"), (24, "float", "step_scale"), (28, "float", "weight_sigma"), (32, "int", "tap_layout"), (36, "float", "thickness")];
    // 1024 × 768 over 16 × 16: ⌈1024/16⌉ × ⌈768/16⌉; the depth MIP's level 1 is 512 × 384 (⌈1024/32⌉ · 16),
    // each level half the one before, rounded up in workgroups; the chain's level 0 is 1024 × 768.
    let image = [64, 48];
    let mip = [[32, 24], [16, 12], [8, 6], [4, 3], [2, 2]];
    let chain = [[64, 48], [32, 24], [16, 12], [8, 6], [4, 3], [2, 2]];
    // at --ao-scale 1/2 every pass but the upsample runs over 512 × 384: the MIP's level 1 is
    // 256 × 192 (⌈512/32⌉ · 16), the chain's level 0 512 × 384
    let half_image = [32, 24];
    let half_mip = [[16, 12], [8, 6], [4, 3], [2, 2], [1, 1]];
    let half_chain = [[32, 24], [16, 12], [8, 6], [4, 3], [2, 2], [1, 1]];
    let scratch = Scratch::new("shaders-header");
    for (i, params) in plans().into_iter().enumerate() {
        let dir = scratch.join(format!("plan{i}"));
        for (kernel, file_name, glsl, spv) in written(params, &dir) {
            let what = format!("{} {} {file_name}", params.technique, params.variant);
            let header = read_header(&glsl);
            let declared = scan_spirv(&spv);
            // the bindings: the SPIR-V's numbers, all in set 0, and what each is by hand
            let numbers: Vec<(u32, u32)> = header.bindings.iter().map(|b| (0, b.0)).collect();
            assert_eq!(numbers, declared.bindings, "{what}: the header's bindings are not the SPIR-V's");
            let tap_format = if params.tap_depth == sepao::TapDepth::R16f { "r16f" } else { "r32f" };
            // Crytek's and VO's estimators sum weights (build.rs's TECHNIQUES)
            let weighted_sums = matches!(params.technique, sepao::Technique::Crytek | sepao::Technique::Vo);
            let bent = params.technique.kind().bent_normal;
            let by_hand: Vec<_> = bindings_by_hand(kernel, weighted_sums, bent, tap_format).into_iter().map(|(n, name, d, f, a, g)| (n, name.to_string(), d.to_string(), f, a.to_string(), g)).collect();
            assert_eq!(header.bindings, by_hand, "{what}: the bindings");
            // the specialisation constants: the SPIR-V's ids, each under build.rs's name
            let ids: Vec<u32> = header.spec.iter().map(|c| c.0).collect();
            assert_eq!(ids, declared.spec_ids, "{what}: the header's constants are not the SPIR-V's");
            assert_eq!(ids, spec_ids_by_hand(kernel, weighted_sums, bent), "{what}: the constants");
            for (id, name, _) in &header.spec {
                assert_eq!(name, spec_names[*id as usize], "{what}: constant {id}");
            }
            let workgroup: Vec<i32> = header.spec.iter().filter(|c| c.1.starts_with("WORKGROUP")).map(|c| c.2).collect();
            assert_eq!(workgroup, [16, 16], "{what}: the workgroup constants");
            // the push block
            assert_eq!(header.push_size, 40, "{what}: AoPush is 10 four-byte fields");
            let fields: Vec<(usize, &str, &str)> = header.push.iter().map(|(o, t, n, _)| (*o, t.as_str(), n.as_str())).collect();
            assert_eq!(fields, push_fields, "{what}: the push fields");
            assert_eq!(declared.push_offsets, push_fields.map(|f| f.0 as u32), "{what}: the SPIR-V's push offsets");
            let half = params.ao_scale == sepao::AoScale::Half && kernel != Kernel::Upsample;
            assert_eq!(header.push[0].3, if half { "(512, 384)" } else { "(1024, 768)" }, "{what}: the pushed size");
            // the dispatch
            let expected: Vec<[u32; 2]> = match kernel {
                Kernel::DepthMip if half => half_mip.to_vec(),
                Kernel::DepthMip => mip.to_vec(),
                Kernel::TapDepth if params.depth_mip && half => half_chain.to_vec(),
                Kernel::TapDepth if params.depth_mip => chain.to_vec(),
                _ if half => vec![half_image],
                _ => vec![image],
            };
            assert_eq!(header.dispatch, expected, "{what}: the dispatch");
        }
    }
}

/// One plan's values by hand: Crytek's cross-polar at k = 11 (h = 5) with the compact r32f taps
/// at 1024 × 768 and a 45° field of view (f = 384 / tan 22.5° = 927.06 px).
#[test]
fn a_header_pushes_and_specialises_this_plans_values() {
    let params = AoParams { technique: sepao::Technique::Crytek, variant: sepao::Variant::SeparablePolar, size: 11, tap_depth: sepao::TapDepth::R32f, ..AoParams::default() };
    let scratch = Scratch::new("shaders-values");
    let kernels = written(params, &scratch);
    let (_, name, glsl, _) = kernels.iter().find(|k| k.0 == Kernel::Cross).expect("the cross");
    let header = read_header(glsl);
    let value = |constant: &str| header.spec.iter().find(|c| c.1 == constant).map(|c| c.2);
    // CROSS_POLAR = 2 and TAP_DEPTH_R32F = 1 in build.rs's MODES; the pattern is the default 4 × 4
    assert_eq!((value("MODE"), value("HALF_TAPS"), value("PATTERN"), value("MIP_LEVELS"), value("TAP_DEPTH")), (Some(2), Some(5), Some(4), Some(0), Some(1)), "{name}");
    let pushed = |field: &str| header.push.iter().find(|p| p.2 == field).map(|p| p.3.clone()).unwrap();
    assert_eq!((pushed("size"), pushed("principal"), pushed("tap_layout")), ("(1024, 768)".into(), "(512.0, 384.0)".into(), "0".into()), "{name}");
    let inv_focal: f64 = pushed("inv_focal").parse().unwrap();
    assert!((inv_focal * 927.0618 - 1.0).abs() < 1e-5, "{name}: inv_focal {inv_focal}");
    // the default in the source is the plan's value, so the file runs as the plan without specialisation
    assert!(glsl.lines().any(|l| l.starts_with("layout(constant_id = SPEC_HALF_TAPS) const int KERNEL_HALF_TAPS = 5;")), "{name}: HALF_TAPS' default");
}

/// The emitted `.spv` files, read back from disk and built into the pipelines instead of the
/// built-in SPIR-V (with the same specialisation constants, which a pipeline sets whatever the
/// defaults), render the same AO bit for bit, raw and blurred: the emitted files are the
/// kernels. At 96 × 72 on the default scene.
#[test]
fn pipelines_from_the_emitted_spirv_give_bit_identical_ao() {
    let device = Gpu::new();
    let scene = default_scene();
    let (w, h) = (96, 72);
    let mut built_in = Frame::ao_only(&device, &scene, w, h).unwrap();
    let mut emitted = Frame::ao_only(&device, &scene, w, h).unwrap();
    let scratch = Scratch::new("shaders-pipelines");
    for (i, params) in plans().into_iter().enumerate() {
        let params = AoParams { radius: if params.depth_mip { 4.0 * scene.suggested_radius } else { scene.suggested_radius }, ..params };
        built_in.record_ao(&params).unwrap();
        built_in.run().unwrap();
        let exported = export(&ShaderExportOptions { params, width: w, height: h, ..Default::default() }).unwrap();
        let dir = scratch.join(format!("plan{i}"));
        exported.write(&dir).unwrap();
        for k in &exported.kernels {
            emitted.replace_kernel_spirv(k.kernel, spv_words(&dir.join(&k.file_name).with_extension("spv"))).unwrap();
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
    // the compact taps' chain (holding the MIP's levels), the cross, the blur's x and y passes:
    // four kernels and their SPIR-V, the table twice, the README
    assert_eq!(written.len(), 4 * 2 + 3, "{written:?}");
    assert!(written.iter().all(|f| std::path::Path::new(f).exists()));
}
