//! The SPIR-V that build.rs compiled from `glsl/`, as aligned `u32` words.

use crate::error::{Error, Result};
use crate::ao::plan::Kernel;
use crate::ao::technique::Technique;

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
    }
}

/// The defines a shared kernel is built with for a pass's `tap_depth` (the compact chain's
/// prefilter, once per format); none for the others.
pub fn shared_defines(kernel: Kernel, tap_depth: i32) -> &'static [&'static str] {
    match kernel {
        Kernel::TapDepth if tap_depth == layout::TAP_DEPTH_R16F => &["TAP_CHAIN_R16F"],
        _ => &[],
    }
}
/// Also here, beside the SPIR-V that uses it.
pub use crate::ao::layout;

/// The SPIR-V of one AO kernel for one technique (the blur and the depth MIP's prefilter are
/// shared by all), or its floor twin (`floor`: the same taps without the estimator's maths,
/// glsl/include/estimator_floor.glsl), with a name. `tap_depth` (the pass's `AoPush::tap_depth`)
/// picks the compact prefilter's format.
pub fn kernel(kernel: Kernel, technique: Technique, floor: bool, tap_depth: i32) -> Result<(String, &'static [u32])> {
    let file = match kernel {
        Kernel::Blur => return Ok(("ao_blur".to_string(), AO_BLUR_COMP)),
        Kernel::DepthMip => return Ok(("depth_mip".to_string(), DEPTH_MIP_COMP)),
        Kernel::Accumulate => return Ok(("ao_accumulate".to_string(), AO_ACCUMULATE_COMP)),
        Kernel::TapDepth if tap_depth == layout::TAP_DEPTH_R16F => return Ok(("tap_depth r16f".to_string(), TAP_DEPTH_COMP_R16F)),
        Kernel::TapDepth => return Ok(("tap_depth r32f".to_string(), TAP_DEPTH_COMP)),
        Kernel::Full | Kernel::Line | Kernel::Transport | Kernel::Cross => kernel_file(kernel),
    };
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
    use crate::ao::plan::Kernel;
    use crate::ao::technique::Technique;

    /// Every technique's name finds its four kernels and their floor twins in the table
    /// build.rs generated (a technique missing from build.rs's TECHNIQUES fails here).
    #[test]
    fn every_technique_has_its_kernels_and_floor_twins() {
        for technique in Technique::ALL {
            for k in [Kernel::Full, Kernel::Line, Kernel::Transport, Kernel::Cross] {
                for floor in [false, true] {
                    let (name, words) = kernel(k, technique, floor, 0).unwrap_or_else(|e| panic!("{technique} {k:?}: {e}"));
                    assert_eq!(words[0], 0x0723_0203, "{name}: not SPIR-V");
                    assert_eq!(name.ends_with(" floor"), floor, "{name}");
                }
            }
        }
    }
}
