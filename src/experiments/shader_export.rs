//! `sepao shaders`: the kernels of one plan as an engine programmer takes them — one
//! self-contained GLSL compute shader per pass (includes expanded for this technique, the
//! generated constants inlined, the specialisation constants' defaults set to this plan's
//! values, a header that lists the bindings, the push constants with their offsets and values,
//! the workgroup and the dispatch), each beside its SPIR-V; the frame table as data; and a
//! README with the passes in order, what each reads and writes, the barriers between them and
//! the G-buffer contract.

use crate::ao::pattern::{FrameTable, DIR_ONE};
use crate::ao::plan::{Kernel, Pass, Plan};
use crate::ao::technique::AoParams;
use crate::ao::{Intrinsics, PassId};
use crate::error::{Error, Result};
use crate::shaders::{compile_compute, glsl_source, kernel_file};
use serde::Serialize;
use std::collections::HashSet;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

#[derive(Clone, Debug)]
pub struct ShaderExportOptions {
    pub params: AoParams,
    /// The image the dispatch sizes and push constants are written for.
    pub width: u32,
    pub height: u32,
    /// The vertical field of view the push constants' focal length comes from, degrees.
    pub fov_y_deg: f32,
    /// The workgroup the shaders declare by default (`SPEC_WORKGROUP_X/Y` override it).
    pub workgroup: [u32; 2],
}

impl Default for ShaderExportOptions {
    fn default() -> Self {
        // 16 × 16: what sepao builds its kernels with on a GPU (gpu::ao_passes::workgroup_size).
        ShaderExportOptions { params: AoParams::default(), width: 1024, height: 768, fov_y_deg: 45.0, workgroup: [16, 16] }
    }
}

/// One pass's kernel, emitted.
#[derive(Clone, Debug)]
pub struct EmittedKernel {
    pub pass: PassId,
    pub kernel: Kernel,
    /// `NN_<pass>.comp`: the plan's order in the name.
    pub file_name: String,
    pub glsl: String,
    pub spirv: Vec<u32>,
    /// The specialisation constants as (constant_id, name, value) this plan sets.
    pub spec_constants: Vec<(u32, &'static str, i32)>,
    /// The images the kernel declares: (binding, name, access).
    pub bindings: Vec<Binding>,
}

/// A resource a kernel declares, read from its source.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Binding {
    pub binding: u32,
    /// The binding's name in build.rs's table (`GBUFFER`, `AO_RAW`, …).
    pub name: String,
    pub descriptor: &'static str,
    /// The image format qualifier, where the declaration has one.
    pub format: Option<String>,
    /// readonly, writeonly, or read (sampled and texel buffers are read).
    pub access: &'static str,
    pub glsl_name: String,
}

#[derive(Clone, Debug)]
pub struct ShaderExport {
    pub options: ShaderExportOptions,
    pub plan: Plan,
    pub kernels: Vec<EmittedKernel>,
}

/// The plan's kernels, emitted and compiled.
pub fn export(options: &ShaderExportOptions) -> Result<ShaderExport> {
    options.params.validate()?;
    if options.width == 0 || options.height == 0 {
        return Err(Error::InvalidParameter(format!("{}×{}: the image must have at least one pixel", options.width, options.height)));
    }
    if options.workgroup.iter().any(|&n| n == 0) {
        return Err(Error::InvalidParameter(format!("workgroup {:?}: both sides must be at least 1", options.workgroup)));
    }
    if !(options.fov_y_deg > 0.0 && options.fov_y_deg < 180.0) {
        return Err(Error::InvalidParameter(format!("field of view {}°: must lie between 0 and 180", options.fov_y_deg)));
    }
    let focal = options.height as f32 * 0.5 / (options.fov_y_deg.to_radians() * 0.5).tan();
    let intrinsics = Intrinsics { focal, principal: [options.width as f32 * 0.5, options.height as f32 * 0.5] };
    let plan = Plan::new(&options.params, intrinsics, options.width, options.height);
    let kernels = plan.passes.iter().enumerate().map(|(i, pass)| emit_pass(options, &plan, i, pass)).collect::<Result<_>>()?;
    Ok(ShaderExport { options: options.clone(), plan, kernels })
}

/// The specialisation constants a pass's pipeline gets: (id, name, value), workgroup included
/// ([`KernelSpec::constants`]). A prefilter's are its first level's.
fn spec_constants(pass: &Pass, workgroup: [u32; 2]) -> Vec<(u32, &'static str, i32)> {
    pass.spec.constants(workgroup).into_iter().map(|c| (c.id, c.name, c.value)).collect()
}

fn emit_pass(options: &ShaderExportOptions, plan: &Plan, index: usize, pass: &Pass) -> Result<EmittedKernel> {
    let file = kernel_file(pass.kernel());
    let defines = crate::shaders::defines(&pass.spec);
    let names: Vec<String> = defines.iter().map(|(name, _)| name.to_string()).collect();
    let body = expand(file, &names)?;
    let spec = spec_constants(pass, options.workgroup);
    let body = set_spec_defaults(&body, &spec, options.workgroup)?;
    let bindings = read_bindings(&body);
    let file_name = format!("{:02}_{}.comp", index + 1, pass.id.name());
    let header = header(options, plan, index, pass, file, &spec, &bindings);
    // `#version` stays the first line; the header and the technique's define follow it.
    let (version, rest) = body.split_once('\n').ok_or_else(|| Error::Other(format!("{file}: empty source")))?;
    let mut glsl = format!("{version}\n{header}");
    for (name, value) in &defines {
        let _ = writeln!(glsl, "#define {name} {value}   // the build this kernel was emitted from (technique and its estimator's shape, format)");
    }
    glsl.push_str(rest);
    let spirv = compile_compute(&file_name, &glsl)?;
    Ok(EmittedKernel { pass: pass.id, kernel: pass.kernel(), file_name, glsl, spirv, spec_constants: spec, bindings })
}

/// `file` with every `#include` expanded, and the `#if defined(…)`/`#ifdef`/`#ifndef` branches
/// that `defines` (and the sources' own `#define`s) decide resolved, so that only this
/// technique's code remains. Other conditionals (`#if EST_WEIGHTED_SUMS`) pass through for the
/// compiler, and the expander reads every branch of them as taken: a `#define` or an
/// `#include` inside one would count for the rest of the file (none of the sources has one).
fn expand(file: &str, defines: &[String]) -> Result<String> {
    let mut defined: HashSet<String> = defines.iter().cloned().collect();
    let mut out = String::new();
    expand_into(file, &mut defined, &mut out, 0)?;
    Ok(out)
}

/// One level of conditional: whether its current branch is active, whether an earlier branch
/// was taken, and whether the expander decided it (else it passes through).
struct Cond {
    active: bool,
    taken: bool,
    decided: bool,
}

/// A preprocessor line's directive and argument, without a trailing `//` comment:
/// `#  ifdef X // why` → ("ifdef", "X").
fn directive(line: &str) -> Option<(&str, &str)> {
    let rest = line.trim_start().strip_prefix('#')?.trim_start();
    let end = rest.find(|c: char| !c.is_ascii_alphabetic()).unwrap_or(rest.len());
    let argument = &rest[end..];
    let argument = argument.split_once("//").map_or(argument, |(a, _)| a);
    Some((&rest[..end], argument.trim()))
}

/// `defined(NAME)` (or `defined NAME`) alone: whether NAME is defined; any other expression is
/// the compiler's to evaluate (`None`).
fn defined_test(expr: &str, defined: &HashSet<String>) -> Option<bool> {
    let name = expr.strip_prefix("defined").filter(|rest| rest.starts_with(['(', ' ', '\t']))?.trim();
    let name = name.strip_prefix('(').and_then(|n| n.strip_suffix(')')).unwrap_or(name).trim();
    (!name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')).then(|| defined.contains(name))
}

fn expand_into(file: &str, defined: &mut HashSet<String>, out: &mut String, depth: usize) -> Result<()> {
    if depth > 16 {
        return Err(Error::Other(format!("{file}: includes nest deeper than 16")));
    }
    let source = glsl_source(file).ok_or_else(|| Error::Other(format!("{file}: no such GLSL source in the build")))?;
    let mut stack: Vec<Cond> = Vec::new();
    for line in source.lines() {
        let active = stack.iter().all(|c| c.active);
        let decided_top = stack.last().is_some_and(|c| c.decided);
        match directive(line) {
            Some((d @ ("ifdef" | "ifndef"), name)) => {
                let yes = defined.contains(name) == (d == "ifdef");
                stack.push(Cond { active: yes, taken: yes, decided: true });
                continue;
            }
            Some(("if", expr)) => {
                match defined_test(expr, defined) {
                    Some(yes) => stack.push(Cond { active: yes, taken: yes, decided: true }),
                    None => stack.push(Cond { active: true, taken: true, decided: false }),
                }
                if stack.last().is_some_and(|c| c.decided) {
                    continue;
                }
            }
            Some(("elif", expr)) if decided_top => {
                let yes = defined_test(expr, defined)
                    .ok_or_else(|| Error::Other(format!("{file}: #elif {expr}: after an #if defined(…) only defined(NAME) is understood")))?;
                if let Some(top) = stack.last_mut() {
                    top.active = !top.taken && yes;
                    top.taken |= yes;
                }
                continue;
            }
            Some(("else", _)) if decided_top => {
                if let Some(top) = stack.last_mut() {
                    top.active = !top.taken;
                    top.taken = true;
                }
                continue;
            }
            Some(("endif", _)) => match stack.pop() {
                Some(c) if c.decided => continue,
                Some(_) => {}
                None => return Err(Error::Other(format!("{file}: #endif without #if"))),
            },
            _ => {}
        }
        if !active {
            continue;
        }
        match directive(line) {
            Some(("define", rest)) => {
                if let Some(name) = rest.split(|c: char| c.is_whitespace() || c == '(').next() {
                    defined.insert(name.to_string());
                }
            }
            Some(("undef", name)) => {
                defined.remove(name);
            }
            Some(("include", target)) => {
                let target = target.trim_start_matches('"').split('"').next().unwrap_or(target);
                let _ = writeln!(out, "// ---- {target} ----");
                expand_into(target, defined, out, depth + 1)?;
                let _ = writeln!(out, "// ---- end of {target} ----");
                continue;
            }
            Some(("extension", e)) if e.starts_with("GL_GOOGLE_include_directive") => continue,
            _ => {}
        }
        out.push_str(line);
        out.push('\n');
    }
    if !stack.is_empty() {
        return Err(Error::Other(format!("{file}: an #if without its #endif")));
    }
    Ok(())
}

/// The source with each `layout(constant_id = SPEC_X) const int NAME = default;` set to this
/// plan's value, and the workgroup's literal default to `workgroup`.
fn set_spec_defaults(source: &str, spec: &[(u32, &'static str, i32)], workgroup: [u32; 2]) -> Result<String> {
    let mut out = String::with_capacity(source.len());
    for line in source.lines() {
        let mut line = line.to_string();
        if let Some((_, name, value)) = spec.iter().find(|(_, name, _)| line.contains(&format!("constant_id = SPEC_{name})"))) {
            let (decl, comment) = line.split_once("//").map_or((line.as_str(), None), |(d, c)| (d, Some(c)));
            let (lhs, _) = decl.rsplit_once('=').ok_or_else(|| Error::Other(format!("SPEC_{name}: a specialisation constant without a default: {line}")))?;
            line = format!("{lhs}= {value};   // this plan's {name}{}", comment.map(|c| format!(";{c}")).unwrap_or_default());
        }
        if line.trim_start().starts_with("layout(local_size_x = ") {
            line = format!("layout(local_size_x = {}, local_size_y = {}, local_size_z = 1) in;   // the default workgroup; SPEC_WORKGROUP_X/Y override it", workgroup[0], workgroup[1]);
        }
        out.push_str(&line);
        out.push('\n');
    }
    Ok(out)
}

/// The `layout(set = 0, binding = BINDING_X, …) uniform …` declarations of a source.
fn read_bindings(source: &str) -> Vec<Binding> {
    let mut bindings = Vec::new();
    for line in source.lines() {
        let t = line.trim();
        let Some(inner) = t.strip_prefix("layout(").and_then(|r| r.split_once(')')) else { continue };
        let (qualifiers, rest) = inner;
        let Some(binding_name) = qualifiers.split(',').map(str::trim).find_map(|q| q.strip_prefix("binding = BINDING_")) else { continue };
        let Some(&(_, number)) = crate::ao::layout::AO_BINDINGS.iter().find(|(n, _)| *n == binding_name) else { continue };
        let format = qualifiers.split(',').map(str::trim).find(|q| !q.starts_with("set") && !q.starts_with("binding")).map(str::to_string);
        let words: Vec<&str> = rest.trim().trim_end_matches(';').split_whitespace().collect();
        let access = if words.contains(&"readonly") {
            "readonly"
        } else if words.contains(&"writeonly") {
            "writeonly"
        } else {
            "read"
        };
        let ty = words.iter().find(|w| w.contains("image") || w.contains("texture") || w.contains("Buffer")).copied().unwrap_or("");
        let descriptor = if ty.starts_with("image") {
            "storage image"
        } else if ty.contains("textureBuffer") {
            "uniform texel buffer"
        } else {
            "sampled image"
        };
        let glsl_name = words.last().map(|w| w.split('[').next().unwrap_or(w).to_string()).unwrap_or_default();
        bindings.push(Binding { binding: number, name: binding_name.to_string(), descriptor, format, access, glsl_name });
    }
    bindings
}

/// Workgroups of a dispatch over the image, or over depth MIP level `level`.
fn dispatch_groups(level: Option<u32>, (w, h): (u32, u32), workgroup: [u32; 2]) -> [u32; 2] {
    let side = |n: u32| match level {
        Some(l) => crate::gpu::depth_mip_base(n) >> (l - 1),
        None => n,
    };
    [side(w).div_ceil(workgroup[0]), side(h).div_ceil(workgroup[1])]
}

fn header(options: &ShaderExportOptions, plan: &Plan, index: usize, pass: &Pass, file: &str, spec: &[(u32, &str, i32)], bindings: &[Binding]) -> String {
    let p = &plan.params;
    let (w, h) = (options.width, options.height);
    let wg = options.workgroup;
    let mut s = String::new();
    let _ = writeln!(s, "// Emitted by `sepao shaders` from glsl/{file}: pass {} of {} ({}) of {} {} at k = {}, R = {}, {} layout{}.", index + 1, plan.passes.len(), pass.id.name(), p.technique, p.variant, p.size, p.radius, p.layout, if p.depth_mip { ", depth MIP" } else { "" });
    let _ = writeln!(s, "// Self-contained: no include path; compile with glslc or shaderc for Vulkan 1.1, compute stage.");
    let _ = writeln!(s, "//");
    let _ = writeln!(s, "// Specialisation constants (constant_id, name: this plan's value; the defaults below are these):");
    for (id, name, value) in spec {
        let _ = writeln!(s, "//   {id}  {name:<12} {value}");
    }
    let _ = writeln!(s, "// Workgroup {}×{}×1.", wg[0], wg[1]);
    if pass.kernel() == Kernel::DepthMip {
        let _ = writeln!(s, "// Dispatch: once a level l = 1 … {}, each a pipeline with MODE = l, over that level of side base >> (l - 1),", pass.mip_levels());
        let _ = writeln!(s, "//   base = ⌈n / 32⌉ · 16 for an image side n (depth_mip_base); for {w}×{h}:");
        for l in 1..=pass.mip_levels() {
            let g = dispatch_groups(Some(l), (w, h), wg);
            let _ = writeln!(s, "//   level {l}: {} × {} × 1 workgroups", g[0], g[1]);
        }
    } else if pass.kernel() == Kernel::TapDepth {
        let levels = pass.mip_levels();
        let _ = writeln!(s, "// Dispatch: once a level l = 0 … {levels}, each a pipeline with MODE = l, over that level of side base >> l,");
        let _ = writeln!(s, "//   base = n for an image side n without MIP levels, ⌈n / 32⌉ · 32 with them (tap_depth_base); for {w}×{h}:");
        for l in 0..=levels {
            let side = |n: u32| crate::gpu::tap_depth_base(n, levels > 0) >> l;
            let _ = writeln!(s, "//   level {l}: {} × {} × 1 workgroups", side(w).div_ceil(wg[0]), side(h).div_ceil(wg[1]));
        }
    } else {
        let g = dispatch_groups(None, (w, h), wg);
        let _ = writeln!(s, "// Dispatch: ⌈W / {}⌉ × ⌈H / {}⌉ × 1 workgroups; for {w}×{h}: {} × {} × 1.", wg[0], wg[1], g[0], g[1]);
    }
    let _ = writeln!(s, "//");
    let _ = writeln!(s, "// Bindings (descriptor set 0; every kernel of the plan shares one layout, so the set holds them all):");
    for b in bindings {
        let _ = writeln!(
            s,
            "//   binding {}  {:<15} {:<21} {:<8} {:<9} {}",
            b.binding,
            b.name,
            b.descriptor,
            b.format.as_deref().unwrap_or("-"),
            b.access,
            b.glsl_name
        );
    }
    let _ = writeln!(s, "//");
    let _ = writeln!(s, "// Push constants (AoPush, {} bytes, the compute stage), with this plan's values:", std::mem::size_of::<crate::ao::plan::AoPush>());
    for (name, offset, ty, value) in pass.push.fields() {
        let _ = writeln!(s, "//   offset {offset:>2}  {ty:<5} {name:<13} {value}");
    }
    if matches!(pass.kernel(), Kernel::DepthMip | Kernel::TapDepth) {
        let _ = writeln!(s, "//   (the prefilter's dispatch for level l is the pipeline with MODE = l; the push constants are the same)");
    }
    let _ = writeln!(s, "//");
    s
}

impl ShaderExport {
    /// The frame table as the plan uploads it: (x, y) pairs of i32, in 1/4096 units.
    pub fn frames(&self) -> &FrameTable {
        &self.plan.frames
    }

    fn readme(&self) -> String {
        let p = &self.plan.params;
        let o = &self.options;
        let mut s = String::new();
        let _ = writeln!(s, "# {} `{}` at k = {}: the kernels of one plan\n", p.technique, p.variant, p.size);
        let _ = writeln!(
            s,
            "Emitted by `sepao shaders --technique {} --variant {} --size {} --radius {} --pattern {} --layout {}{}{} --width {} --height {} --fov {}`: \
             {}×{} workgroups. Each `.comp` is self-contained (no include path), its header lists its specialisation constants, bindings, push \
             constants with their offsets and values, and its dispatch; each `.spv` is that file compiled (shaderc, Vulkan 1.1).\n",
            p.technique,
            p.variant,
            p.size,
            p.radius,
            p.pattern,
            p.layout,
            if p.depth_mip { " --depth-mip" } else { "" },
            if p.blur { "" } else { " --no-blur" },
            o.width,
            o.height,
            o.fov_y_deg,
            o.workgroup[0],
            o.workgroup[1]
        );
        let _ = writeln!(s, "## The passes, in order\n");
        let _ = writeln!(s, "Before the first: the G-buffer (below), written and made visible to compute reads. Every image is in GENERAL layout.\n");
        let _ = writeln!(s, "| # | file | pass | reads | writes | declares |\n|---|---|---|---|---|---|");
        for (i, (k, pass)) in self.kernels.iter().zip(&self.plan.passes).enumerate() {
            let names = |images: &[crate::ao::plan::PassImage]| images.iter().map(|m| format!("`{}`", m.binding_name(true))).collect::<Vec<_>>().join(", ");
            // Every pass reads the G-buffer; the AO kernels also their frames.
            let mut reads = vec!["`GBUFFER`".to_string()];
            if pass.kernel().walks_taps() {
                reads.push("`FRAMES`".to_string());
            }
            reads.extend(pass.reads().iter().map(|m| format!("`{}`", m.binding_name(false))));
            let declared = k.bindings.iter().map(|b| format!("{} {}", b.binding, b.name)).collect::<Vec<_>>().join(", ");
            let _ = writeln!(s, "| {} | `{}` | {} | {} | {} | {declared} |", i + 1, k.file_name, k.pass.name(), reads.join(", "), names(pass.writes()));
        }
        let _ = writeln!(
            s,
            "\n\"reads\" and \"writes\" are what this plan's mode of the kernel touches. A kernel's source declares more (\"declares\"): every \
             binding its SPIR-V names, also those its mode leaves untouched (the compiler removes the code, not the declaration), so each must \
             hold a valid descriptor — a 1×1 placeholder image of the format will do. Between two passes, one \
             execution and memory barrier: compute shader stage to compute shader stage, shader writes made available to shader reads \
             (`vkCmdPipelineBarrier` with a `VkMemoryBarrier` of `SHADER_WRITE` → `SHADER_READ | SHADER_WRITE`). The depth MIP's prefilter is one \
             dispatch a level, each sampling the G-buffer directly, so its levels need no barrier between them.\n"
        );
        let _ = writeln!(s, "## The G-buffer contract\n");
        let _ = writeln!(
            s,
            "`BINDING_GBUFFER`: one `rgba32f` texel a pixel, (n.x, n.y, n.z, z): the unit view-space normal turned to face the camera, and the \
             linear depth z = −P.z > 0 (view space right-handed, the camera looking down −z); **z = 0 is background**, which no tap counts \
             as an occluder and whose AO is 1. The view ray of pixel (x, y) is D = ((x + ½ − c_x) / f, −(y + ½ − c_y) / f, −1) and the \
             surface point P = z · D, with the push constants' `principal` (c) and `inv_focal` (1/f). docs/shaders.md in the repository \
             has the units and conventions of every kernel.\n"
        );
        let _ = writeln!(s, "## The frame table\n");
        let f = self.frames();
        let _ = writeln!(
            s,
            "`BINDING_FRAMES`, a uniform texel buffer of `R32G32_SINT`: {} texels, cell c = (x mod m) + m (y mod m) for m = {}, direction j of \
             the cell at index c · {} + j, each a unit screen vector (cos θ, sin θ) in units of 1/{} (rounded to nearest). `frames.bin` holds \
             them as little-endian i32 pairs, `frames.json` as a list.\n",
            f.dirs.len(),
            f.pattern,
            f.dir_count,
            DIR_ONE
        );
        let _ = writeln!(
            s,
            "To generate it instead: with rank_c the Bayer rank of cell c in the m × m Bayer matrix (row-major; rank(2s) = 4 rank_s(x mod s, y mod s) + q, \
             q = 0, 2, 3, 1 for the quadrants (0,0), (1,0), (0,1), (1,1)) and u = (rank_c + ½) / m², the cell's angle θ_c is (π/2) u for the \
             full grid and the naive and polar crosses, π u for one line, (π/2)(u + (rank_c mod 2)) for the transports, (π/k) u for a star of \
             k lines, 0 for one global frame; direction j of a star is θ_c + jπ/k. This plan's table came from θ_c as {} (src/ao/pattern.rs).\n",
            format!("{:?}", crate::ao::pattern::FrameLayout::of(&self.plan.params))
        );
        s
    }
}

impl crate::experiments::report::Report for ShaderExport {
    /// Each pass's `.comp` and `.spv`, `frames.bin`, `frames.json` and `README.md`.
    fn write(&self, dir: &Path) -> Result<Vec<PathBuf>> {
        crate::output::create_dir(dir)?;
        let io = |path: &Path, bytes: &[u8]| std::fs::write(path, bytes).map_err(|source| Error::Io { path: path.to_path_buf(), source });
        let mut files = Vec::new();
        for k in &self.kernels {
            let comp = dir.join(&k.file_name);
            io(&comp, k.glsl.as_bytes())?;
            let spv = comp.with_extension("spv");
            io(&spv, &k.spirv.iter().flat_map(|w| w.to_le_bytes()).collect::<Vec<u8>>())?;
            files.extend([comp, spv]);
        }
        let frames = self.frames();
        let bin = dir.join("frames.bin");
        io(&bin, &frames.dirs.iter().flat_map(|d| [d[0], d[1]]).flat_map(i32::to_le_bytes).collect::<Vec<u8>>())?;
        let json = dir.join("frames.json");
        #[derive(Serialize)]
        struct FramesJson<'a> {
            format: &'static str,
            units: f64,
            pattern: u32,
            dir_count: u32,
            dirs: &'a [[i32; 2]],
        }
        crate::output::write_json(&json, &FramesJson { format: "R32G32_SINT", units: DIR_ONE, pattern: frames.pattern, dir_count: frames.dir_count, dirs: &frames.dirs })?;
        let readme = crate::experiments::report::write_text(dir, "README.md", &self.readme())?;
        files.extend([bin, json, readme]);
        Ok(files)
    }
}

/// Reads a `frames.bin` back: the pairs it holds.
pub fn read_frames_bin(path: &Path) -> Result<Vec<[i32; 2]>> {
    let bytes = std::fs::read(path).map_err(|source| Error::Io { path: path.to_path_buf(), source })?;
    if bytes.len() % 8 != 0 {
        return Err(Error::InvalidParameter(format!("{}: {} bytes is not a whole number of (i32, i32) texels", path.display(), bytes.len())));
    }
    Ok(bytes.chunks_exact(8).map(|c| [i32::from_le_bytes([c[0], c[1], c[2], c[3]]), i32::from_le_bytes([c[4], c[5], c[6], c[7]])]).collect())
}
