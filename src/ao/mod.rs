//! What the AO is, whatever runs it: techniques, variants and parameters, the interleaved
//! frames, the plans of passes, the pass identities, the camera's intrinsics and the G-buffer as
//! data. No GPU code: the Vulkan renderer (`render/`) and the CPU twin (`reference/`) both
//! depend on this module, and it depends on neither.

pub mod pattern;
pub mod plan;
pub mod technique;

use serde::Serialize;

/// Focal length and principal point, in pixels.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Intrinsics {
    pub focal: f32,
    pub principal: [f32; 2],
}

/// A G-buffer as the GPU wrote it: (n.x, n.y, n.z, linear depth) per pixel, row-major.
#[derive(Clone, Debug)]
pub struct GBuffer {
    pub width: u32,
    pub height: u32,
    pub intrinsics: Intrinsics,
    pub texels: Vec<[f32; 4]>,
}

/// Which pass a timestamp closes: what timings, reports and tests look a pass up by (its
/// `name` is what reports print and JSON carries).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum PassId {
    #[serde(rename = "gbuffer")]
    Gbuffer,
    #[serde(rename = "depth_mip")]
    DepthMip,
    #[serde(rename = "ao_full")]
    AoFull,
    #[serde(rename = "ao_line")]
    AoLine,
    #[serde(rename = "ao_line_2k")]
    AoLine2k,
    #[serde(rename = "ao_line_x")]
    AoLineX,
    #[serde(rename = "ao_transport_y")]
    AoTransportY,
    #[serde(rename = "ao_naive_y")]
    AoNaiveY,
    #[serde(rename = "ao_polar_y")]
    AoPolarY,
    #[serde(rename = "ao_whole_lines_y")]
    AoWholeLinesY,
    #[serde(rename = "ao_blur")]
    AoBlur,
    #[serde(rename = "shadow_map")]
    ShadowMap,
    #[serde(rename = "shading")]
    Shading,
}

impl PassId {
    pub fn name(self) -> &'static str {
        match self {
            PassId::Gbuffer => "gbuffer",
            PassId::DepthMip => "depth_mip",
            PassId::AoFull => "ao_full",
            PassId::AoLine => "ao_line",
            PassId::AoLine2k => "ao_line_2k",
            PassId::AoLineX => "ao_line_x",
            PassId::AoTransportY => "ao_transport_y",
            PassId::AoNaiveY => "ao_naive_y",
            PassId::AoPolarY => "ao_polar_y",
            PassId::AoWholeLinesY => "ao_whole_lines_y",
            PassId::AoBlur => "ao_blur",
            PassId::ShadowMap => "shadow_map",
            PassId::Shading => "shading",
        }
    }

    /// The AO passes proper, what Table 1 times: the estimator's passes and the depth MIP's
    /// prefilter; not the G-buffer, the blur, the shadow maps or the shading.
    pub fn is_ao(self) -> bool {
        !matches!(self, PassId::Gbuffer | PassId::AoBlur | PassId::ShadowMap | PassId::Shading)
    }
}

impl std::fmt::Display for PassId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

