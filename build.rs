//! Compiles every GLSL shader under `glsl/` to SPIR-V with shaderc and hands the words to Rust
//! as `&'static [u32]` constants (aligned by construction) in `$OUT_DIR/shaders.rs`.
//!
//! The AO kernels are compiled once per technique, with `ESTIMATOR_<TECHNIQUE>` and the
//! estimator's shape (`EST_CENTER_TAP`, `EST_STAR_LAYOUT`, `EST_WEIGHTED_SUMS`) defined: the
//! machinery (tap layout, frames, passes, blur) is one source, the estimator is the parameter.
//! A few other shaders are compiled once per set of defines (the G-buffer with or without
//! albedo, the shading with or without AO and shadows).
//! Warnings are errors; every error names the file and line (shaderc's own `file:line:` form,
//! with paths relative to the crate). Each source and include gets a `rerun-if-changed`.

use anyhow::{anyhow, bail, Context, Result};
use std::cell::RefCell;
use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The AO set's bindings (and the shading's, `SHADING_BINDINGS`), the compute kernels'
/// specialisation-constant ids, the constants both sides of the depth MIP share and the kernels'
/// modes (`MODES`), with the tap constants (`TAPS`): written here only, and handed to GLSL as
/// `ao_layout.glsl` (`BINDING_*`, `SHADING_BINDING_*`, `SPEC_*`, `DEPTH_MIP_*` defines, the modes
/// and tap constants as `const`) and to Rust as constants of the same names (`sepao::ao::layout`,
/// included from `ao_layout.rs`), with the estimators' shapes (`TECHNIQUES`).
const AO_BINDINGS: &[(&str, u32)] = &[
    ("GBUFFER", 0),
    ("FRAMES", 1),
    ("OCC_LINE", 2),
    ("AO_RAW", 3),
    ("AO", 4),
    ("LINE_SUMS", 5),
    ("GBUFFER_MIP", 6),
    ("GBUFFER_LEVELS", 7),
    ("AO_TEMPORAL", 8),
    ("HISTORY", 9),
    ("HISTORY_OUT", 10),
    ("PREV_GBUFFER", 11),
    ("REPROJECTION", 12),
    ("TAP_DEPTH", 13),
    ("TAP_DEPTH_LEVELS", 14),
    ("AO_BLUR_X", 15),
    ("GBUFFER_FULL", 16),
    ("AO_UPSAMPLED", 17),
    ("GBUFFER_HALF", 18),
    ("BENT_LINE", 19),
    ("BENT_RAW", 20),
    ("BENT", 21),
    ("BENT_BLUR_X", 22),
];
/// The shading's set (shading.comp), and the sizes of its arrays.
const SHADING_BINDINGS: &[(&str, u32)] = &[("GBUFFER", 0), ("ALBEDO", 1), ("FINAL", 2), ("LIGHTS", 3), ("AO", 4), ("SHADOW_MAPS", 5), ("BENT", 6)];
const SHADING_LIMITS: &[(&str, u32)] = &[("LIGHTS", 8), ("SHADOW_MAPS", 4)];
/// The viewer's picture (view_compose.comp): the two frames' images it reads (final, AO, bent
/// normal), the Yee map, and what it writes.
const VIEW_BINDINGS: &[(&str, u32)] = &[("FINAL_VARIANT", 0), ("AO_VARIANT", 1), ("FINAL_FULL", 2), ("AO_FULL", 3), ("YEE", 4), ("OUT", 5), ("BENT_VARIANT", 6), ("BENT_FULL", 7)];
const SPEC_IDS: &[(&str, u32)] = &[("MODE", 0), ("HALF_TAPS", 1), ("DIR_COUNT", 2), ("PATTERN", 3), ("WORKGROUP_X", 4), ("WORKGROUP_Y", 5), ("MIP_LEVELS", 6), ("TAP_DEPTH", 7), ("BENT", 8)];
/// The depth MIP: its levels beyond the G-buffer, and the offset of the level rule — a tap d px
/// out reads level ⌊log2 d⌋ − LOG_OFFSET, so taps within 2^(LOG_OFFSET + 1) px read the G-buffer.
const DEPTH_MIP: &[(&str, u32)] = &[("LEVELS", 5), ("LOG_OFFSET", 3)];

/// The kernels' mode values, passed as push constants or the MODE specialisation constant:
/// (name, value, meaning). Written to GLSL as `const int` and to Rust as `pub const …: i32`.
const MODES: &[(&str, i32, &str)] = &[
    ("TAP_LAYOUT_WORLD", 0, "`AoPush::tap_layout`: the tap step is `step_scale / z` pixels, the window scaled to R's projection"),
    ("TAP_LAYOUT_PIXEL", 1, "`AoPush::tap_layout`: one tap a pixel (the paper's Eq. (1))"),
    ("LINE_OCC", 0, "ao_line.comp mode: the line writes its OCC (pass 1 of the transports and of the two-pass naive cross)"),
    ("LINE_AO", 1, "ao_line.comp mode: the line writes AO (the single-axis variants: the line is the result)"),
    ("LINE_SUMS", 2, "ao_line.comp mode: the line writes its polar-weighted sums (pass 1 of the two-pass polar cross)"),
    ("LINE_SUMS_AND_NEAR", 3, "ao_line.comp mode: the line writes its polar-weighted sums and the occupancy of its three middle taps (pass 1 of the cell transport)"),
    ("TRANSPORT_SEPARABLE", 0, "ao_transport.comp mode: the paper's method as rebuilt (the cell transport, or two adjacent lines)"),
    ("TRANSPORT_NAIVE", 1, "ao_transport.comp mode: the mean of the pixel's own two lines"),
    ("TRANSPORT_POLAR", 2, "ao_transport.comp mode: the pixel's own two lines, polar-weighted, one ratio of sums"),
    ("TRANSPORT_WHOLE_LINES", 3, "ao_transport.comp mode: each neighbour's whole line stands for a row of the window"),
    ("ACCUMULATE_READS_BLURRED", 1, "ao_accumulate.comp mode bit: accumulate the blurred AO (the blur runs before); without it the unblurred AO"),
    ("ACCUMULATE_CLAMP", 2, "ao_accumulate.comp mode bit: clamp the reprojected history to the min-max of the input's 3 x 3 neighbourhood"),
    ("ACCUMULATE_VARIANCE_CLIP", 4, "ao_accumulate.comp mode bit: where the pixel moved, clip the reprojected history to the mean +- gamma sigma of the input's 3 x 3 neighbourhood"),
    ("ACCUMULATE_CATMULL_ROM", 8, "ao_accumulate.comp mode bit: read the history with 4 x 4 Catmull-Rom weights (bilinear where a texel of the 4 x 4 is rejected)"),
    ("ACCUMULATE_FOOTPRINT", 16, "ao_accumulate.comp mode bit: reject a history texel beyond a number of pixel footprints from the tangent plane (else beyond a fraction of R)"),
    ("ACCUMULATE_ADAPTIVE", 32, "ao_accumulate.comp mode bit: the moving history where the pixel moved, the count cut by the clip distance"),
    ("CROSS_NAIVE", 1, "ao_cross.comp mode: the mean of the pixel's own two lines' OCC"),
    ("CROSS_POLAR", 2, "ao_cross.comp mode: the pixel's own two lines, polar-weighted, one ratio of sums"),
    ("TAP_DEPTH_GBUFFER", 0, "`KernelSpec::tap_depth` (SPEC_TAP_DEPTH): the taps read the G-buffer"),
    ("TAP_DEPTH_R32F", 1, "`KernelSpec::tap_depth` (SPEC_TAP_DEPTH): the taps read the r32f depth image"),
    ("TAP_DEPTH_R16F", 2, "`KernelSpec::tap_depth` (SPEC_TAP_DEPTH): the taps read the r16f depth image"),
    ("TAP_DEPTH_LAYERS", 4, "bit of SPEC_TAP_DEPTH (`KernelSpec::deinterleave`): the taps are deinterleaved, each on its pixel's layer of the m x m pattern, read from the depth image's layers"),
    ("BLUR_BILATERAL", 0, "ao_blur.comp mode: the geometry-aware blur over the whole window"),
    ("BLUR_X", 1, "ao_blur.comp mode: the geometry-aware blur along x, into AO_BLUR_X"),
    ("BLUR_Y", 2, "ao_blur.comp mode: the geometry-aware blur along y, from AO_BLUR_X"),
    ("BLUR_BOX", 3, "ao_blur.comp mode: the window's box weights alone, background excluded"),
    ("DOWNSAMPLE_NEAREST", 0, "ao_downsample.comp mode: each 2 x 2 block's nearest texel (least depth)"),
    ("DOWNSAMPLE_FARTHEST", 1, "ao_downsample.comp mode: each 2 x 2 block's farthest texel (greatest depth)"),
    ("DOWNSAMPLE_CHECKER", 2, "ao_downsample.comp mode: nearest and farthest alternating in a checkerboard over the half-size pixels"),
    ("UPSAMPLE_JOINT", 1, "ao_upsample.comp mode bit: bilinear weights times the geometric weight against the full-size pixel; without it bilinear alone"),
    ("UPSAMPLE_READS_BLURRED", 2, "ao_upsample.comp mode bit: upsample the blurred half-size AO (AO); without it the unblurred (AO_RAW)"),
    ("SHADING_SKY_GRADIENT", 1, "shading.comp push bit: the ambient light is the sky's gradient looked up along a direction (else the constant ambient)"),
    ("SHADING_ALONG_BENT", 2, "shading.comp push bit (with HAS_BENT): the gradient is looked up along the bent normal (else along the shading normal)"),
    ("SHADING_MULTIBOUNCE", 4, "shading.comp push bit: the AO through the multi-bounce fit of [JWPJ16] with the albedo (else the AO alone)"),
    ("VIEW_MODE_ONE", 0, "view_compose.comp mode: the variant's picture"),
    ("VIEW_MODE_SPLIT", 1, "view_compose.comp mode: the full form left of the divider, the variant right of it"),
    ("VIEW_MODE_DIFFERENCE", 2, "view_compose.comp mode: |variant − full| × gain"),
    ("VIEW_MODE_YEE", 3, "view_compose.comp mode: the Yee map (visible differences red) over the variant's picture"),
];

/// The shape of a technique's estimator (`EstimatorKind` in src/ao/technique.rs): written here
/// only, handed to its GLSL as the `EST_CENTER_TAP`, `EST_STAR_LAYOUT` and `EST_WEIGHTED_SUMS`
/// defines (0 or 1) and to Rust as `Technique::kind()`, which the CPU twin reads.
struct EstimatorKind {
    /// The centre pixel is a tap of a line (a k-tap line); otherwise P is the line's origin.
    center_tap: bool,
    /// The full form is a star of k lines through P (horizons need rays from P), else the k×k
    /// grid of Eq. (1).
    star_layout: bool,
    /// OCC is a ratio of sums over the taps, Σ w num / Σ w den, so taps can carry weights and
    /// lines' sums can be added; otherwise (a horizon's running maximum) each line has its OCC.
    weighted_sums: bool,
    /// The estimator integrates over directions and gives each line's occluded directions for the
    /// bent normal (`est_line_occluded`, glsl/include/bent.glsl).
    bent_normal: bool,
}

/// Techniques, each an `estimator_<name>.glsl` selected by `ESTIMATOR_<NAME>`, and its shape.
/// A star is summed as lines (`est_line_sums`, ao_full.comp), which only the estimators without
/// weighted sums define: `main` refuses a weighted star.
const TECHNIQUES: &[(&str, EstimatorKind)] = &[
    // a weighted sum keeps no directions: no bent normal
    ("crytek", EstimatorKind { center_tap: true, star_layout: false, weighted_sums: true, bent_normal: false }),
    ("vo", EstimatorKind { center_tap: true, star_layout: false, weighted_sums: true, bent_normal: false }),
    // HBAO's horizons are GTAO's taps' maxima with another falloff, its visibility not
    // cosine-weighted: GTAO's bent normal is the one those horizons give (docs/shaders.md)
    ("hbao", EstimatorKind { center_tap: false, star_layout: true, weighted_sums: false, bent_normal: false }),
    ("gtao", EstimatorKind { center_tap: false, star_layout: true, weighted_sums: false, bent_normal: true }),
    // the bitmask is an OR over the taps, not a sum: a horizon estimator's shape, GTAO's
    ("vb", EstimatorKind { center_tap: false, star_layout: true, weighted_sums: false, bent_normal: true }),
];

/// The tap layout's fixed-point constants (ao_common.glsl's header), as (name, GLSL type, value):
/// written to GLSL as `const` and to Rust as `pub const` of the same names. TAP_SHIFT and the
/// cell limit are derived from the first three in `main`.
const TAPS: &[(&str, &str, &str)] = &[
    // the tap step's cap, in pixels
    ("MAX_STEP_PX", "float", "1024.0"),
    // tap steps are in units of 1/STEP_SUBPIXEL px (a power of two)
    ("STEP_SUBPIXEL", "int", "4"),
    // frame directions are in units of 2^-DIR_ONE_SHIFT
    ("DIR_ONE_SHIFT", "int", "12"),
];
/// Kernels compiled once per technique.
const PER_TECHNIQUE: &[&str] = &["ao_full.comp", "ao_line.comp", "ao_transport.comp", "ao_cross.comp"];
/// Shaders compiled once, or once per set of defines: (file, constant suffix, defines).
const SHARED: &[(&str, &str, &[&str])] = &[
    ("ao_blur.comp", "", &[]),
    ("ao_accumulate.comp", "", &[]),
    ("depth_mip.comp", "", &[]),
    ("tap_depth.comp", "", &[]),
    ("tap_depth.comp", "R16F", &["TAP_CHAIN_R16F"]),
    ("ao_downsample.comp", "", &[]),
    ("ao_upsample.comp", "", &[]),
    ("gbuffer.vert", "", &[]),
    ("gbuffer.vert", "ALBEDO", &["GBUFFER_ALBEDO"]),
    ("gbuffer.frag", "", &[]),
    ("gbuffer.frag", "ALBEDO", &["GBUFFER_ALBEDO"]),
    ("shadow.vert", "", &[]),
    ("shading.comp", "", &[]),
    ("shading.comp", "AO", &["HAS_AO"]),
    ("shading.comp", "SHADOWS", &["HAS_SHADOWS"]),
    ("shading.comp", "AO_SHADOWS", &["HAS_AO", "HAS_SHADOWS"]),
    ("shading.comp", "AO_BENT", &["HAS_AO", "HAS_BENT"]),
    ("shading.comp", "AO_BENT_SHADOWS", &["HAS_AO", "HAS_BENT", "HAS_SHADOWS"]),
    ("view_compose.comp", "", &[]),
    ("view_compose.comp", "LINEAR", &["PICTURE_LINEAR"]),
];

fn main() -> Result<()> {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR")?);
    let glsl = root.join("glsl");
    let out = PathBuf::from(std::env::var("OUT_DIR")?);
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=glsl");

    let mut layout_glsl = String::from("// @generated by build.rs: the AO set's bindings, the specialisation-constant ids, the depth MIP's constants, the kernels' modes, the tap constants.\n");
    let mut layout_rs = String::from("// @generated by build.rs (`AO_BINDINGS`, `SHADING_BINDINGS`, `VIEW_BINDINGS`, `SHADING_LIMITS`, `SPEC_IDS`, `DEPTH_MIP`, `MODES`, `TAPS`, `TECHNIQUES`).\n");
    for (prefix, table) in [("BINDING", AO_BINDINGS), ("SHADING_BINDING", SHADING_BINDINGS), ("VIEW_BINDING", VIEW_BINDINGS), ("MAX", SHADING_LIMITS), ("SPEC", SPEC_IDS), ("DEPTH_MIP", DEPTH_MIP)] {
        for (name, value) in table {
            writeln!(layout_glsl, "#define {prefix}_{name} {value}")?;
            writeln!(layout_rs, "pub const {prefix}_{name}: u32 = {value};")?;
        }
    }
    // The AO set's table itself, for code that lists a kernel's bindings by name (`sepao shaders`).
    writeln!(layout_rs, "/// The AO set's bindings by name (build.rs's `AO_BINDINGS`).\npub const AO_BINDINGS: &[(&str, u32)] = &{AO_BINDINGS:?};")?;
    for (name, value, meaning) in MODES {
        writeln!(layout_glsl, "const int {name} = {value};  // {meaning}")?;
        writeln!(layout_rs, "/// {meaning}\npub const {name}: i32 = {value};")?;
    }
    // The depth MIP's level rule: a tap d px out reads level ⌊log2 d⌋ − LOG_OFFSET, so taps
    // nearer than 2^(LOG_OFFSET + 1) px read the G-buffer itself.
    let near_px = 1u32 << (table_value(DEPTH_MIP, "LOG_OFFSET")? + 1);
    writeln!(layout_glsl, "#define DEPTH_MIP_NEAR_PX {near_px}")?;
    writeln!(layout_rs, "/// Taps nearer than this (2^(LOG_OFFSET + 1) px) read the G-buffer, not a MIP level.\npub const DEPTH_MIP_NEAR_PX: u32 = {near_px};")?;
    // The tap constants, and those derived from them: the fixed-point shift of a tap's offset
    // (the direction's and the step's fractional bits) and the cell transport's limit
    // |ey(p) · ex(q)| ≤ 1/2 in the product's units of 2^(-2 · DIR_ONE_SHIFT).
    for (name, ty, value) in TAPS {
        let rust_ty = match *ty {
            "float" => "f32",
            "int" => "i32",
            other => bail!("build.rs TAPS: {name}: type {other} is neither float nor int"),
        };
        writeln!(layout_glsl, "const {ty} {name} = {value};")?;
        writeln!(layout_rs, "pub const {name}: {rust_ty} = {value};")?;
    }
    let int_of = |name: &str| -> Result<u32> {
        let (_, _, value) = TAPS.iter().find(|(n, _, _)| *n == name).ok_or_else(|| anyhow!("build.rs TAPS: no {name}"))?;
        value.parse().with_context(|| format!("build.rs TAPS: {name}"))
    };
    let (subpixel, dir_shift) = (int_of("STEP_SUBPIXEL")?, int_of("DIR_ONE_SHIFT")?);
    if !subpixel.is_power_of_two() {
        bail!("build.rs TAPS: STEP_SUBPIXEL {subpixel} must be a power of two (the taps' offsets are shifted, not divided)");
    }
    let tap_shift = dir_shift + subpixel.trailing_zeros();
    writeln!(layout_glsl, "const int TAP_SHIFT = {tap_shift};  // DIR_ONE_SHIFT + log2(STEP_SUBPIXEL)")?;
    writeln!(layout_rs, "/// DIR_ONE_SHIFT + log2(STEP_SUBPIXEL): a tap's offset t · s4 · e has this many fractional bits.\npub const TAP_SHIFT: i32 = {tap_shift};")?;
    let cell_limit = 1u64 << (2 * dir_shift - 1);
    writeln!(layout_glsl, "const int CELL_COS_LIMIT = {cell_limit};  // 1/2 in units of 2^-(2 DIR_ONE_SHIFT)")?;
    writeln!(layout_rs, "/// The cell transport's |ey(p) · ex(q)| ≤ 1/2, in the frame directions' product's units, 2^-(2 DIR_ONE_SHIFT).\npub const CELL_COS_LIMIT: i32 = {cell_limit};")?;
    // The estimators' shapes, as Technique::kind().
    writeln!(layout_rs, "/// Each technique's estimator shape (build.rs's `TECHNIQUES`): what `Technique::kind` returns.")?;
    writeln!(layout_rs, "pub const fn estimator_kind(technique: crate::ao::technique::Technique) -> crate::ao::technique::EstimatorKind {{\n    use crate::ao::technique::{{EstimatorKind, Technique}};\n    match technique {{")?;
    for (name, kind) in TECHNIQUES {
        if kind.star_layout && kind.weighted_sums {
            bail!("build.rs TECHNIQUES: {name}: a star layout sums its lines with est_line_sums, which a weighted-sum estimator does not define (ao_full.comp)");
        }
        let EstimatorKind { center_tap, star_layout, weighted_sums, bent_normal } = kind;
        writeln!(layout_rs, "        Technique::{} => EstimatorKind {{ center_tap: {center_tap}, star_layout: {star_layout}, weighted_sums: {weighted_sums}, bent_normal: {bent_normal} }},", capitalised(name))?;
    }
    writeln!(layout_rs, "    }}\n}}")?;
    // and as the defines each technique's kernels are compiled with
    writeln!(layout_rs, "/// The defines each technique's kernels are compiled with (build.rs's `TECHNIQUES`), as (name, value).")?;
    writeln!(layout_rs, "pub fn estimator_defines(technique: &str) -> Option<&'static [(&'static str, &'static str)]> {{\n    match technique {{")?;
    for (name, kind) in TECHNIQUES {
        let defines = estimator_defines(name, kind);
        writeln!(layout_rs, "        {name:?} => Some(&{defines:?}),")?;
    }
    writeln!(layout_rs, "        _ => None,\n    }}\n}}")?;
    std::fs::write(out.join("ao_layout.glsl"), &layout_glsl)?;
    std::fs::write(out.join("ao_layout.rs"), &layout_rs)?;

    let compiler = shaderc::Compiler::new().context("shaderc: no compiler")?;
    let included: RefCell<BTreeSet<PathBuf>> = RefCell::new(BTreeSet::new());
    let mut generated = String::from("// @generated by build.rs from glsl/: SPIR-V words.\n");
    let mut errors = Vec::new();

    // (file, constant name, defines)
    let mut jobs: Vec<(&str, String, Vec<String>)> = SHARED
        .iter()
        .map(|(file, suffix, defines)| (*file, const_name(file, suffix), defines.iter().map(|d| d.to_string()).collect()))
        .collect();
    // Each also as its floor twin (estimator_floor.glsl, with the technique's shape defines): the
    // same taps, no estimator maths.
    for kernel in PER_TECHNIQUE {
        for (technique, kind) in TECHNIQUES {
            let t = technique.to_uppercase();
            let defines: Vec<String> = estimator_defines(technique, kind).iter().map(|(name, value)| format!("{name}={value}")).collect();
            jobs.push((kernel, const_name(kernel, &t), defines.clone()));
            // the floor estimator in place of the technique's, with the technique's shape
            let floor = std::iter::once("ESTIMATOR_FLOOR=1".to_string()).chain(defines.into_iter().filter(|d| !d.starts_with("ESTIMATOR_"))).collect();
            jobs.push((kernel, const_name(kernel, &format!("{t}_FLOOR")), floor));
        }
    }
    for (file, name, defines) in jobs {
        match compile(&compiler, &glsl, &root, &out, file, &defines, &included) {
            Ok(words) => {
                writeln!(generated, "pub static {name}: &[u32] = &{words:?};")?;
            }
            Err(e) => errors.push(format!("{e:#}")),
        }
    }
    // The per-technique kernels by (file, technique, floor twin), so that the Rust side names a
    // technique once (src/ao/technique.rs) and finds its SPIR-V here.
    generated.push_str("pub fn per_technique(file: &str, technique: &str, floor: bool) -> Option<&'static [u32]> {\n    match (file, technique, floor) {\n");
    for kernel in PER_TECHNIQUE {
        for (technique, _) in TECHNIQUES {
            let t = technique.to_uppercase();
            writeln!(generated, "        ({kernel:?}, {technique:?}, false) => Some({}),", const_name(kernel, &t))?;
            writeln!(generated, "        ({kernel:?}, {technique:?}, true) => Some({}),", const_name(kernel, &format!("{t}_FLOOR")))?;
        }
    }
    generated.push_str("        _ => None,\n    }\n}\n");
    for path in included.borrow().iter() {
        println!("cargo:rerun-if-changed={}", path.display());
    }
    if !errors.is_empty() {
        bail!("shader compilation failed:\n{}", errors.join("\n"));
    }
    std::fs::write(out.join("shaders.rs"), generated)?;
    std::fs::write(out.join("glsl_sources.rs"), glsl_sources(&glsl, &out)?)?;
    Ok(())
}

/// Every GLSL file by its bare name (`ao_full.comp`, `ao_common.glsl`, the generated
/// `ao_layout.glsl`), embedded, so that `sepao shaders` can expand a kernel's includes at run
/// time exactly as the build resolved them. Names are unique across `glsl/` and `glsl/include/`.
fn glsl_sources(glsl: &Path, out: &Path) -> Result<String> {
    let mut files = Vec::new();
    for dir in [glsl.to_path_buf(), glsl.join("include")] {
        for entry in std::fs::read_dir(&dir).with_context(|| format!("reading {}", dir.display()))? {
            let path = entry?.path();
            if path.is_file() {
                files.push(path);
            }
        }
    }
    files.push(out.join("ao_layout.glsl"));
    files.sort();
    let mut text = String::from("// @generated by build.rs: the GLSL sources by name.\npub static GLSL_SOURCES: &[(&str, &str)] = &[\n");
    let mut names = BTreeSet::new();
    for path in &files {
        let name = path.file_name().and_then(|n| n.to_str()).ok_or_else(|| anyhow!("{}: not a UTF-8 name", path.display()))?;
        if !names.insert(name.to_string()) {
            bail!("{}: two GLSL files are named {name}; `sepao shaders` finds includes by name", path.display());
        }
        writeln!(text, "    ({name:?}, include_str!({:?})),", path.display().to_string())?;
    }
    text.push_str("];\n");
    Ok(text)
}

/// The defines that select a technique's estimator and state its shape, as (name, value).
fn estimator_defines(technique: &str, kind: &EstimatorKind) -> Vec<(String, &'static str)> {
    let flag = |on: bool| if on { "1" } else { "0" };
    vec![
        (format!("ESTIMATOR_{}", technique.to_uppercase()), "1"),
        ("EST_CENTER_TAP".to_string(), flag(kind.center_tap)),
        ("EST_STAR_LAYOUT".to_string(), flag(kind.star_layout)),
        ("EST_WEIGHTED_SUMS".to_string(), flag(kind.weighted_sums)),
        ("EST_BENT_NORMAL".to_string(), flag(kind.bent_normal)),
    ]
}

/// A value of one of the (name, u32) tables.
fn table_value(table: &[(&str, u32)], name: &str) -> Result<u32> {
    table.iter().find(|(n, _)| *n == name).map(|(_, v)| *v).ok_or_else(|| anyhow!("build.rs: no {name} in its table"))
}

/// `crytek` → `Crytek`: a technique's name as its `Technique` variant.
fn capitalised(name: &str) -> String {
    let mut chars = name.chars();
    chars.next().map(|c| c.to_uppercase().chain(chars).collect()).unwrap_or_default()
}

fn const_name(file: &str, suffix: &str) -> String {
    let stem = file.replace('.', "_").to_uppercase();
    if suffix.is_empty() { stem } else { format!("{stem}_{suffix}") }
}

fn compile(
    compiler: &shaderc::Compiler,
    glsl: &Path,
    root: &Path,
    generated_dir: &Path,
    file: &str,
    defines: &[String],
    included: &RefCell<BTreeSet<PathBuf>>,
) -> Result<Vec<u32>> {
    let path = glsl.join(file);
    println!("cargo:rerun-if-changed={}", path.display());
    let source = std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    let kind = match path.extension().and_then(|e| e.to_str()) {
        Some("comp") => shaderc::ShaderKind::Compute,
        Some("vert") => shaderc::ShaderKind::Vertex,
        Some("frag") => shaderc::ShaderKind::Fragment,
        other => bail!("{}: unknown shader stage {other:?}", path.display()),
    };
    let mut options = shaderc::CompileOptions::new().context("shaderc: no options")?;
    options.set_target_env(shaderc::TargetEnv::Vulkan, shaderc::EnvVersion::Vulkan1_1 as u32);
    options.set_optimization_level(shaderc::OptimizationLevel::Performance);
    options.set_warnings_as_errors();
    options.set_generate_debug_info();
    // NAME or NAME=VALUE (VALUE 1 when not given)
    for define in defines {
        let (name, value) = define.split_once('=').unwrap_or((define, "1"));
        options.add_macro_definition(name, Some(value));
    }
    let include_dir = glsl.join("include");
    let generated_dir = generated_dir.to_path_buf();
    let root_owned = root.to_path_buf();
    options.set_include_callback(move |requested, _ty, requester, _depth| {
        let requester_dir = root_owned.join(requester).parent().map(Path::to_path_buf);
        let candidates = requester_dir.into_iter().chain([include_dir.clone(), generated_dir.clone()]);
        for dir in candidates {
            let candidate = dir.join(requested);
            if let Ok(content) = std::fs::read_to_string(&candidate) {
                // (build.rs writes the generated headers on every run: watching them would
                // rerun it forever)
                if !candidate.starts_with(&generated_dir) {
                    included.borrow_mut().insert(candidate.clone());
                }
                let name = candidate.strip_prefix(&root_owned).unwrap_or(&candidate);
                return Ok(shaderc::ResolvedInclude {
                    resolved_name: name.display().to_string(),
                    content,
                });
            }
        }
        Err(format!("{requester}: cannot find #include \"{requested}\" (looked beside it, in glsl/include and among build.rs's generated headers)"))
    });
    let display = path.strip_prefix(root).unwrap_or(&path).display().to_string();
    let artifact = compiler
        .compile_into_spirv(&source, kind, &display, "main", Some(&options))
        .map_err(|e| anyhow!("{e}"))
        .with_context(|| if defines.is_empty() { display.clone() } else { format!("{display} ({})", defines.join(", ")) })?;
    if artifact.get_num_warnings() > 0 {
        bail!("{display}: {}", artifact.get_warning_messages());
    }
    Ok(artifact.as_binary().to_vec())
}
