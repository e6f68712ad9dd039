//! The SPIR-V that build.rs compiled from `glsl/`, as aligned `u32` words.

use crate::error::{Error, Result};
use crate::ao::plan::{Kernel, KernelSpec};
use crate::ao::technique::TapDepth;

#[allow(dead_code)]
mod generated {
    include!(concat!(env!("OUT_DIR"), "/shaders.rs"));
}
pub use generated::*;

mod sources {
    include!(concat!(env!("OUT_DIR"), "/glsl_sources.rs"));
}

/// The GLSL source of one file under `glsl/` (or the generated `ao_layout.glsl`), by bare name,
/// as the build compiled it.
pub fn glsl_source(name: &str) -> Option<&'static str> {
    sources::GLSL_SOURCES.iter().find(|(n, _)| *n == name).map(|(_, text)| *text)
}

/// The GLSL file a kernel is compiled from.
pub fn kernel_file(kernel: Kernel) -> &'static str {
    match kernel {
        Kernel::Blur => "ao_blur.comp",
        Kernel::DepthMip => "depth_mip.comp",
        Kernel::Accumulate => "ao_accumulate.comp",
        Kernel::Full => "ao_full.comp",
        Kernel::Line => "ao_line.comp",
        Kernel::Transport => "ao_transport.comp",
        Kernel::Cross => "ao_cross.comp",
        Kernel::TapDepth => "tap_depth.comp",
        Kernel::Downsample => "ao_downsample.comp",
        Kernel::Upsample => "ao_upsample.comp",
    }
}

/// The defines a kernel is built with, as (name, value): a per-technique kernel its
/// technique's (build.rs's `TECHNIQUES`: `ESTIMATOR_<NAME>` and the estimator's shape), the
/// compact chain's prefilter its format's; none for the others.
pub fn defines(spec: &KernelSpec) -> Vec<(&'static str, &'static str)> {
    match (spec.kernel(), spec.technique) {
        (Kernel::TapDepth, _) if spec.tap_depth == TapDepth::R16f => vec![("TAP_CHAIN_R16F", "1")],
        (k, Some(technique)) if !k.is_shared() => layout::estimator_defines(technique.name()).unwrap_or_default().to_vec(),
        _ => Vec::new(),
    }
}
/// Also here, beside the SPIR-V that uses it.
pub use crate::ao::layout;

/// The SPIR-V of a spec's kernel, with a name: a per-technique kernel for its technique, or its
/// floor twin (the same taps without the estimator's maths, glsl/include/estimator_floor.glsl);
/// the blur, the prefilters and the accumulation, shared by all (the compact prefilter in the
/// spec's format).
pub fn kernel(spec: &KernelSpec) -> Result<(String, &'static [u32])> {
    let kernel = spec.kernel();
    let file = match kernel {
        Kernel::Blur => return Ok(("ao_blur".to_string(), AO_BLUR_COMP)),
        Kernel::DepthMip => return Ok(("depth_mip".to_string(), DEPTH_MIP_COMP)),
        Kernel::Accumulate => return Ok(("ao_accumulate".to_string(), AO_ACCUMULATE_COMP)),
        Kernel::TapDepth if spec.tap_depth == TapDepth::R16f => return Ok(("tap_depth r16f".to_string(), TAP_DEPTH_COMP_R16F)),
        Kernel::TapDepth => return Ok(("tap_depth r32f".to_string(), TAP_DEPTH_COMP)),
        Kernel::Downsample => return Ok(("ao_downsample".to_string(), AO_DOWNSAMPLE_COMP)),
        Kernel::Upsample => return Ok(("ao_upsample".to_string(), AO_UPSAMPLE_COMP)),
        Kernel::Full | Kernel::Line | Kernel::Transport | Kernel::Cross => kernel_file(kernel),
    };
    let (technique, floor) = (spec.technique.ok_or_else(|| Error::Other(format!("{file}: a per-technique kernel with no technique")))?, spec.floor);
    let words = per_technique(file, technique.name(), floor)
        .ok_or_else(|| Error::Other(format!("no SPIR-V for {file} with technique {} (build.rs's TECHNIQUES lists it?)", technique.name())))?;
    let name = format!("{kernel:?} {}{}", technique.name(), if floor { " floor" } else { "" }).to_lowercase();
    Ok((name, words))
}

/// Compiles a self-contained GLSL compute shader (no `#include`) to SPIR-V with the options
/// build.rs compiles the built-in kernels with: Vulkan 1.1, optimised for performance, warnings
/// as errors, debug info. `name` names the source in errors.
pub fn compile_compute(name: &str, source: &str) -> Result<Vec<u32>> {
    let fail = |what: String| Error::Other(format!("shaderc: {name}: {what}"));
    let compiler = shaderc::Compiler::new().map_err(|e| fail(format!("no compiler: {e}")))?;
    let mut options = shaderc::CompileOptions::new().map_err(|e| fail(format!("no compile options: {e}")))?;
    options.set_target_env(shaderc::TargetEnv::Vulkan, shaderc::EnvVersion::Vulkan1_1 as u32);
    options.set_optimization_level(shaderc::OptimizationLevel::Performance);
    options.set_warnings_as_errors();
    options.set_generate_debug_info();
    let artifact = compiler.compile_into_spirv(source, shaderc::ShaderKind::Compute, name, "main", Some(&options)).map_err(|e| fail(e.to_string()))?;
    if artifact.get_num_warnings() > 0 {
        return Err(fail(artifact.get_warning_messages()));
    }
    Ok(artifact.as_binary().to_vec())
}

#[cfg(test)]
mod tests {
    use super::kernel;
    use crate::ao::plan::{CrossMode, KernelSpec, LineOutput, Mode, TransportMode};
    use crate::ao::technique::{TapDepth, Technique};

    /// Every technique's name finds its four kernels and their floor twins in the table
    /// build.rs generated (a technique missing from build.rs's TECHNIQUES fails here).
    #[test]
    fn every_technique_has_its_kernels_and_floor_twins() {
        for technique in Technique::ALL {
            for mode in [Mode::Full, Mode::Line(LineOutput::Occ), Mode::Transport(TransportMode::Naive), Mode::Cross(CrossMode::Naive)] {
                for floor in [false, true] {
                    let spec = KernelSpec { mode, technique: Some(technique), floor, half_taps: 1, dir_count: 1, pattern: 4, mip_levels: 0, tap_depth: TapDepth::Gbuffer, deinterleave: false, bent: false };
                    let k = spec.kernel();
                    let (name, words) = kernel(&spec).unwrap_or_else(|e| panic!("{technique} {k:?}: {e}"));
                    assert_eq!(words[0], 0x0723_0203, "{name}: not SPIR-V");
                    assert_eq!(name.ends_with(" floor"), floor, "{name}");
                }
            }
        }
    }
}
