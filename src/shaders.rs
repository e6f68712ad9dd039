//! The SPIR-V that build.rs compiled from `glsl/`, as aligned `u32` words.

use crate::render::Kernel;
use crate::technique::Technique;

#[allow(dead_code)]
mod generated {
    include!(concat!(env!("OUT_DIR"), "/shaders.rs"));
}
pub use generated::*;

/// The SPIR-V of one AO kernel for one technique (the blur is shared by all), with a name.
pub fn kernel(kernel: Kernel, technique: Technique) -> (String, &'static [u32]) {
    use Technique::*;
    let words: &'static [u32] = match (kernel, technique) {
        (Kernel::Blur, _) => AO_BLUR_COMP,
        (Kernel::DepthMip, _) => DEPTH_MIP_COMP,
        (Kernel::Full, Crytek) => AO_FULL_COMP_CRYTEK,
        (Kernel::Full, Vo) => AO_FULL_COMP_VO,
        (Kernel::Full, Hbao) => AO_FULL_COMP_HBAO,
        (Kernel::Full, Gtao) => AO_FULL_COMP_GTAO,
        (Kernel::Line, Crytek) => AO_LINE_COMP_CRYTEK,
        (Kernel::Line, Vo) => AO_LINE_COMP_VO,
        (Kernel::Line, Hbao) => AO_LINE_COMP_HBAO,
        (Kernel::Line, Gtao) => AO_LINE_COMP_GTAO,
        (Kernel::Transport, Crytek) => AO_TRANSPORT_COMP_CRYTEK,
        (Kernel::Transport, Vo) => AO_TRANSPORT_COMP_VO,
        (Kernel::Transport, Hbao) => AO_TRANSPORT_COMP_HBAO,
        (Kernel::Transport, Gtao) => AO_TRANSPORT_COMP_GTAO,
    };
    let name = match kernel {
        Kernel::Blur => "ao_blur".to_string(),
        Kernel::DepthMip => "depth_mip".to_string(),
        k => format!("{k:?} {}", technique.name()).to_lowercase(),
    };
    (name, words)
}
