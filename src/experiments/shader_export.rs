//! `sepao shaders`: the kernels of one plan as an engine programmer takes them — one
//! self-contained GLSL compute shader per pass (includes expanded for this technique, the
//! generated constants inlined, the specialisation constants' defaults set to this plan's
//! values, a header that lists the bindings, the push constants with their offsets and values,
//! the workgroup and the dispatch), each beside its SPIR-V; the frame table as data; and a
//! README with the passes in order, what each reads and writes, the barriers between them and
//! the G-buffer contract. The header's bindings, push block and specialisation constants are
//! reflected from the kernel's SPIR-V (rspirv-reflect), not read from its source.

use crate::ao::pattern::{FrameTable, DIR_ONE};
use crate::ao::plan::{Kernel, Mode, Pass, Plan};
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
    /// The specialisation constants as (constant_id, name, value) this plan's pipeline sets.
    pub spec_constants: Vec<(u32, &'static str, i32)>,
    /// What the SPIR-V declares: its bindings, push block and specialisation constants.
    pub interface: Interface,
}

/// What a kernel's SPIR-V declares, reflected from its words: what an engine must bind, push
/// and may specialise to run it.
#[derive(Clone, Debug, PartialEq)]
pub struct Interface {
    /// Every descriptor binding the module declares, in (set, binding) order.
    pub bindings: Vec<Binding>,
    /// The push-constant block's size in bytes.
    pub push_size: usize,
    /// The push block's fields as (name, byte offset), nested structs flattened, in offset order.
    pub push_fields: Vec<(String, usize)>,
    /// The specialisation constants' ids, in id order (the workgroup's included).
    pub spec_ids: Vec<u32>,
}

/// A resource a kernel's SPIR-V declares.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Binding {
    pub set: u32,
    pub binding: u32,
    /// The binding's name in build.rs's table (`GBUFFER`, `AO_RAW`, …).
    pub name: String,
    /// The Vulkan descriptor type, in words: `storage image`, `sampled image`, `uniform texel
    /// buffer`, `uniform buffer`.
    pub descriptor: &'static str,
    /// Descriptors at the binding: an array of images has one an element.
    pub count: u32,
    /// A storage image's format (the GLSL qualifier's spelling), where it has one.
    pub format: Option<String>,
    /// A storage image's readonly, writeonly or read-write; read for every other descriptor.
    pub access: &'static str,
    /// The variable's name in the source (the SPIR-V's debug name).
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
    let file_name = format!("{:02}_{}.comp", index + 1, pass.id.name());
    // `#version` stays the first line; the header and the technique's define follow it.
    let (version, rest) = body.split_once('\n').ok_or_else(|| Error::Other(format!("{file}: empty source")))?;
    let mut code = String::new();
    for (name, value) in &defines {
        let _ = writeln!(code, "#define {name} {value}   // the build this kernel was emitted from (technique and its estimator's shape, format)");
    }
    code.push_str(rest);
    // The header describes the SPIR-V, and is part of the source compiled: the source without it
    // compiles to the same interface (the header is comments), so it is reflected from that.
    let interface = reflect(&file_name, &compile_compute(&file_name, &format!("{version}\n{code}"))?)?;
    check_push_block(&file_name, &interface, &pass.push)?;
    let header = header(options, plan, index, pass, file, &spec, &interface)?;
    let glsl = format!("{version}\n{header}{code}");
    let spirv = compile_compute(&file_name, &glsl)?;
    Ok(EmittedKernel { pass: pass.id, kernel: pass.kernel(), file_name, glsl, spirv, spec_constants: spec, interface })
}

/// The interface of a compute kernel's SPIR-V: every resource the module declares (rspirv-reflect
/// lists the descriptors, their types, counts and names, and the push block's size; the image
/// formats, access decorations, push fields and constants' ids are read from the module it
/// parsed); each binding named by build.rs's table.
pub fn reflect(file: &str, words: &[u32]) -> Result<Interface> {
    use rspirv_reflect::rspirv::dr::{Instruction, Operand};
    use rspirv_reflect::spirv::{Decoration, Op, StorageClass};
    use rspirv_reflect::{BindingCount, DescriptorType, Reflection};
    let fail = |what: String| Error::Other(format!("{file}: its SPIR-V: {what}"));
    let module = rspirv_reflect::rspirv::dr::load_words(words).map_err(|e| fail(format!("cannot be parsed: {e}")))?;
    let reflection = Reflection::new(module);
    let module = &reflection.0;
    let defining = |id: u32| module.types_global_values.iter().find(|i| i.result_id == Some(id));
    // the decorations of an id (OpDecorate), or of a struct's members (OpMemberDecorate)
    let decorated = |id: u32, decoration: Decoration| {
        module.annotations.iter().any(|a| a.class.opcode == Op::Decorate && a.operands[..2] == [Operand::IdRef(id), Operand::Decoration(decoration)])
    };
    let literal = |i: &Instruction, at: usize| match i.operands.get(at) {
        Some(Operand::LiteralBit32(n)) => Some(*n),
        _ => None,
    };
    let decoration_value = |id: u32, decoration: Decoration| {
        module.annotations.iter().find(|a| a.class.opcode == Op::Decorate && a.operands[..2] == [Operand::IdRef(id), Operand::Decoration(decoration)]).and_then(|a| literal(a, 2))
    };

    let sets = reflection.get_descriptor_sets().map_err(|e| fail(format!("its descriptors cannot be reflected: {e}")))?;
    let variables: Vec<&Instruction> = module.types_global_values.iter().filter(|i| i.class.opcode == Op::Variable).collect();
    let mut bindings = Vec::new();
    for (&set, descriptors) in &sets {
        for (&binding, info) in descriptors {
            let name = crate::ao::layout::AO_BINDINGS
                .iter()
                .find(|(_, number)| *number == binding)
                .map(|(n, _)| n.to_string())
                .ok_or_else(|| fail(format!("binding {binding} is not in build.rs's AO_BINDINGS")))?;
            let count = match info.binding_count {
                BindingCount::One => 1,
                BindingCount::StaticSized(n) => n as u32,
                BindingCount::Unbounded => return Err(fail(format!("binding {binding} ({name}) is an unbounded array, which no AO kernel declares"))),
            };
            // the variable at (set, binding), and the image type behind its pointer (and array)
            let variable = variables
                .iter()
                .filter_map(|v| v.result_id)
                .find(|&id| decoration_value(id, Decoration::DescriptorSet) == Some(set) && decoration_value(id, Decoration::Binding) == Some(binding))
                .ok_or_else(|| fail(format!("no variable at set {set}, binding {binding}")))?;
            let mut ty = variables.iter().find(|v| v.result_id == Some(variable)).and_then(|v| v.result_type).and_then(defining);
            while let Some(t) = ty.filter(|t| matches!(t.class.opcode, Op::TypePointer | Op::TypeArray)) {
                let element = t.operands.iter().find_map(|o| if let Operand::IdRef(id) = o { Some(*id) } else { None });
                ty = element.and_then(defining);
            }
            let format = ty.filter(|t| t.class.opcode == Op::TypeImage).and_then(|t| t.operands.iter().find_map(|o| if let Operand::ImageFormat(f) = o { Some(*f) } else { None }));
            let (descriptor, access) = match info.ty {
                DescriptorType::STORAGE_IMAGE => (
                    "storage image",
                    match (decorated(variable, Decoration::NonWritable), decorated(variable, Decoration::NonReadable)) {
                        (true, _) => "readonly",
                        (false, true) => "writeonly",
                        (false, false) => "read-write",
                    },
                ),
                DescriptorType::SAMPLED_IMAGE => ("sampled image", "read"),
                DescriptorType::UNIFORM_TEXEL_BUFFER => ("uniform texel buffer", "read"),
                DescriptorType::UNIFORM_BUFFER => ("uniform buffer", "read"),
                other => return Err(fail(format!("binding {binding} ({name}) is a {other:?} descriptor, which no AO kernel declares"))),
            };
            let format = format.filter(|_| descriptor == "storage image").map(|f| format!("{f:?}").to_lowercase());
            bindings.push(Binding { set, binding, name, descriptor, count, format, access, glsl_name: info.name.clone() });
        }
    }

    let push = reflection.get_push_constant_range().map_err(|e| fail(format!("its push block cannot be reflected: {e}")))?;
    let push_size = push.ok_or_else(|| fail("no push-constant block".to_string()))?.size as usize;
    // the block's fields: the push variable's pointer, its struct, nested structs flattened
    let push_variable = variables.iter().find(|v| v.operands.first() == Some(&Operand::StorageClass(StorageClass::PushConstant)));
    let block = push_variable.and_then(|v| v.result_type).and_then(defining).and_then(|p| match p.operands.get(1) {
        Some(Operand::IdRef(id)) => Some(*id),
        _ => None,
    });
    let mut push_fields = Vec::new();
    let mut stack: Vec<(u32, usize)> = block.into_iter().map(|id| (id, 0)).collect();
    while let Some((id, base)) = stack.pop() {
        let Some(members) = defining(id).filter(|t| t.class.opcode == Op::TypeStruct) else { continue };
        for (index, member) in members.operands.iter().enumerate() {
            let Operand::IdRef(member_ty) = member else { continue };
            let member_decoration = |i: &&Instruction| i.operands.first() == Some(&Operand::IdRef(id)) && literal(i, 1) == Some(index as u32);
            let offset = module.annotations.iter().filter(member_decoration).find(|a| a.operands.get(2) == Some(&Operand::Decoration(Decoration::Offset))).and_then(|a| literal(a, 3));
            let offset = base + offset.ok_or_else(|| fail(format!("push block member {index} of %{id} has no offset")))? as usize;
            if defining(*member_ty).is_some_and(|t| t.class.opcode == Op::TypeStruct) {
                stack.push((*member_ty, offset));
            } else {
                let name = module.debug_names.iter().filter(|n| n.class.opcode == Op::MemberName).find(member_decoration).and_then(|n| match n.operands.get(2) {
                    Some(Operand::LiteralString(s)) => Some(s.clone()),
                    _ => None,
                });
                push_fields.push((name.unwrap_or_default(), offset));
            }
        }
    }
    push_fields.sort_by_key(|(_, offset)| *offset);

    let mut spec_ids: Vec<u32> = module.annotations.iter().filter(|a| a.operands.get(1) == Some(&Operand::Decoration(Decoration::SpecId))).filter_map(|a| literal(a, 2)).collect();
    spec_ids.sort_unstable();
    spec_ids.dedup();
    bindings.sort_by_key(|b| (b.set, b.binding));
    Ok(Interface { bindings, push_size, push_fields, spec_ids })
}

/// The SPIR-V's push block must be `AoPush` field for field: the pipeline pushes `AoPush`'s
/// bytes, and the header writes its values at the SPIR-V's offsets.
fn check_push_block(file: &str, interface: &Interface, push: &crate::ao::plan::AoPush) -> Result<()> {
    let ours: Vec<(String, usize)> = push.fields().into_iter().map(|(name, offset, _, _)| (name.to_string(), offset)).collect();
    let size = std::mem::size_of::<crate::ao::plan::AoPush>();
    if interface.push_fields != ours || interface.push_size != size {
        return Err(Error::Other(format!(
            "{file}: the SPIR-V's push block ({} bytes: {:?}) is not AoPush ({size} bytes: {ours:?}): ao_common.glsl and src/ao/plan.rs disagree",
            interface.push_size, interface.push_fields
        )));
    }
    Ok(())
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

fn header(options: &ShaderExportOptions, plan: &Plan, index: usize, pass: &Pass, file: &str, spec: &[(u32, &str, i32)], interface: &Interface) -> Result<String> {
    let p = &plan.params;
    // the image the pass writes: the AO's size, but the upsample's (--ao-scale 1/2)
    let (w, h) = (pass.push.size[0] as u32, pass.push.size[1] as u32);
    let wg = options.workgroup;
    let mut s = String::new();
    let _ = writeln!(s, "// Emitted by `sepao shaders` from glsl/{file}: pass {} of {} ({}) of {} {} at k = {}, R = {}, {} layout{}.", index + 1, plan.passes.len(), pass.id.name(), p.technique, p.variant, p.size, p.radius, p.layout, if p.depth_mip { ", depth MIP" } else { "" });
    let _ = writeln!(s, "// Self-contained: no include path; compile with glslc or shaderc for Vulkan 1.1, compute stage.");
    let _ = writeln!(s, "//");
    let _ = writeln!(s, "// Specialisation constants the SPIR-V declares (constant_id, name: this plan's value; the defaults below are these):");
    for &id in &interface.spec_ids {
        let (_, name, value) = spec.iter().find(|(i, _, _)| *i == id).ok_or_else(|| Error::Other(format!("{file}: its SPIR-V declares specialisation constant {id}, which build.rs's SPEC_IDS lacks")))?;
        let _ = writeln!(s, "//   {id}  {name:<12} {value}");
    }
    let _ = writeln!(s, "// Workgroup {}×{}×1.", wg[0], wg[1]);
    let grid = pass.dispatch_grid(wg);
    let level = |spec: &crate::ao::plan::KernelSpec| match spec.mode {
        Mode::DepthMip { level } | Mode::TapDepth { level } => level,
        _ => 0,
    };
    if pass.kernel() == Kernel::DepthMip {
        let _ = writeln!(s, "// Dispatch: once a level l = 1 … {}, each a pipeline with MODE = l, over that level of side base >> (l - 1),", pass.mip_levels());
        let _ = writeln!(s, "//   base = ⌈n / 32⌉ · 16 for an image side n (depth_mip_base); for {w}×{h}:");
        for (spec, g) in &grid {
            let _ = writeln!(s, "//   level {}: {} × {} × 1 workgroups", level(spec), g[0], g[1]);
        }
    } else if pass.kernel() == Kernel::TapDepth && pass.spec.deinterleave {
        let m = pass.spec.pattern;
        let [(_, g)] = grid.as_slice() else {
            return Err(Error::Other(format!("{file}: {} dispatches, where the layers' prefilter has one", grid.len())));
        };
        let _ = writeln!(s, "// Dispatch: over the layers' image, m · ⌈n / m⌉ a side for an image side n (m = {m}, layers_side): ⌈m ⌈W/m⌉ / {}⌉ × ⌈m ⌈H/m⌉ / {}⌉ × 1 workgroups; for {w}×{h}: {} × {} × 1.", wg[0], wg[1], g[0], g[1]);
    } else if pass.kernel() == Kernel::TapDepth {
        let _ = writeln!(s, "// Dispatch: once a level l = 0 … {}, each a pipeline with MODE = l, over that level of side base >> l,", pass.mip_levels());
        let _ = writeln!(s, "//   base = n for an image side n without MIP levels, ⌈n / 32⌉ · 32 with them (tap_depth_base); for {w}×{h}:");
        for (spec, g) in &grid {
            let _ = writeln!(s, "//   level {}: {} × {} × 1 workgroups", level(spec), g[0], g[1]);
        }
    } else {
        let [(_, g)] = grid.as_slice() else {
            return Err(Error::Other(format!("{file}: {} dispatches, where a pass over the image has one", grid.len())));
        };
        if pass.spec.deinterleave {
            let m = pass.spec.pattern;
            let _ = writeln!(s, "// Dispatch (deinterleaved, the layers one after another, m = {m}): ⌈m ⌈W/m⌉ / {}⌉ × ⌈m ⌈H/m⌉ / {}⌉ × 1 workgroups; for {w}×{h}: {} × {} × 1.", wg[0], wg[1], g[0], g[1]);
        } else {
            let _ = writeln!(s, "// Dispatch: ⌈W / {}⌉ × ⌈H / {}⌉ × 1 workgroups; for {w}×{h}: {} × {} × 1.", wg[0], wg[1], g[0], g[1]);
        }
    }
    let _ = writeln!(s, "//");
    if let Some(b) = interface.bindings.iter().find(|b| b.set != 0) {
        return Err(Error::Other(format!("{file}: binding {} ({}) is in descriptor set {}, where every AO kernel's are in set 0", b.binding, b.name, b.set)));
    }
    let _ = writeln!(s, "// Bindings the SPIR-V declares (descriptor set 0; every kernel of the plan shares one layout, so the set holds them all):");
    for b in &interface.bindings {
        let array = if b.count > 1 { format!("[{}]", b.count) } else { String::new() };
        let _ = writeln!(
            s,
            "//   binding {}  {:<15} {:<21} {:<8} {:<9} {}{array}",
            b.binding,
            b.name,
            b.descriptor,
            b.format.as_deref().unwrap_or("-"),
            b.access,
            b.glsl_name
        );
    }
    let _ = writeln!(s, "//");
    let _ = writeln!(s, "// Push constants (AoPush, {} bytes, the compute stage), with this plan's values:", interface.push_size);
    // `check_push_block` made the SPIR-V's fields AoPush's, in order.
    for ((name, offset), (_, _, ty, value)) in interface.push_fields.iter().zip(pass.push.fields()) {
        let _ = writeln!(s, "//   offset {offset:>2}  {ty:<5} {name:<13} {value}");
    }
    if matches!(pass.kernel(), Kernel::DepthMip | Kernel::TapDepth) {
        let _ = writeln!(s, "//   (the prefilter's dispatch for level l is the pipeline with MODE = l; the push constants are the same)");
    }
    let _ = writeln!(s, "//");
    Ok(s)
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
            "Emitted by `sepao shaders --technique {} --variant {} --size {} --radius {} --pattern {} --layout {}{}{}{} --width {} --height {} --fov {}`: \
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
            match p.ao_scale {
                crate::ao::technique::AoScale::Full => String::new(),
                scale => format!(" --ao-scale {scale} --downsample {} --upsample {}", p.downsample, p.upsample),
            } + if p.deinterleave { " --deinterleave" } else { "" },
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
            // Every pass reads the G-buffer at binding 0 (at half resolution the half-size one), but
            // the downsample, which reads the frame's; the AO kernels also their frames; the
            // upsample both G-buffers.
            use crate::ao::plan::{Kernel, PassImage};
            let mut reads = vec![if pass.kernel() == Kernel::Downsample { "`GBUFFER_FULL`" } else { "`GBUFFER`" }.to_string()];
            if pass.kernel().walks_taps() {
                reads.push("`FRAMES`".to_string());
            }
            reads.extend(pass.reads().iter().filter(|&&m| m != PassImage::HalfGbuffer).map(|m| format!("`{}`", m.binding_name(false))));
            if pass.kernel() == Kernel::Upsample {
                reads.push("`GBUFFER_FULL`".to_string());
            }
            let declared = k.interface.bindings.iter().map(|b| format!("{} {}", b.binding, b.name)).collect::<Vec<_>>().join(", ");
            let _ = writeln!(s, "| {} | `{}` | {} | {} | {} | {declared} |", i + 1, k.file_name, k.pass.name(), reads.join(", "), names(pass.writes()));
        }
        let _ = writeln!(
            s,
            "\n\"reads\" and \"writes\" are what this plan's mode of the kernel touches. A kernel's SPIR-V declares more (\"declares\", reflected \
             from the `.spv`): the bindings of every mode, also those this plan's mode leaves untouched (the mode is a specialisation constant, \
             fixed only when the pipeline is built; what no mode reads the compiler has removed), so each must \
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
        if p.ao_scale != crate::ao::technique::AoScale::Full {
            let (hw, hh) = self.plan.ao_size();
            let _ = writeln!(
                s,
                "At half resolution (`--ao-scale {}`): bind the frame's G-buffer ({}×{}) at `BINDING_GBUFFER_FULL`, and a {hw}×{hh} `rgba32f` image \
                 at both `BINDING_GBUFFER_HALF`, which the downsample writes, and `BINDING_GBUFFER`, which every later pass reads as its G-buffer \
                 (the same image at two bindings). Every pass but the upsample pushes the half-size image's size, principal point (halved) and \
                 1/f (doubled); the upsample pushes the frame's and writes the full-size AO at `BINDING_AO_UPSAMPLED`.\n",
                p.ao_scale,
                o.width,
                o.height
            );
        }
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
