//! What the AO is, whatever runs it: techniques, variants and parameters, the interleaved
//! frames, the plans of passes, the pass identities, the camera's intrinsics and the G-buffer as
//! data. No GPU code: the GPU frame (`gpu/`) and the CPU twin (`cpu/`) both
//! depend on this module, and it depends on neither.

pub mod overrides;
pub mod pattern;
pub mod plan;
pub mod technique;
pub mod temporal;

/// The AO set's bindings, the specialisation-constant ids, the depth MIP's constants and the
/// kernels' modes, from build.rs's tables (`AO_BINDINGS`, `SPEC_IDS`, `DEPTH_MIP`, `MODES`),
/// which the shaders read too, as `ao_layout.glsl`.
pub mod layout {
    include!(concat!(env!("OUT_DIR"), "/ao_layout.rs"));
}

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

/// Whether a G-buffer texel holds geometry: its linear depth is positive (0 is background).
pub fn is_covered(texel: &[f32; 4]) -> bool {
    texel[3] > 0.0
}

impl GBuffer {
    /// For each pixel, whether it holds geometry ([`is_covered`]): the mask every metric reads.
    pub fn coverage_mask(&self) -> Vec<bool> {
        self.texels.iter().map(is_covered).collect()
    }

    /// For each pixel, whether it holds geometry within `reach` pixels (Chebyshev distance) of a
    /// depth discontinuity: a pair of 4-neighbours of which one is background and the other not,
    /// or whose linear depths differ by more than [`EDGE_DEPTH_JUMP`] of the nearer. Where a
    /// half-resolution AO or a blur can read across a silhouette: the metrics report its error
    /// apart from the rest's.
    pub fn edge_mask(&self, reach: u32) -> Vec<bool> {
        let (w, h) = (self.width as usize, self.height as usize);
        let depth = |x: usize, y: usize| self.texels[y * w + x][3];
        let jump = |a: f32, b: f32| (a > 0.0) != (b > 0.0) || (a > 0.0 && (a - b).abs() > EDGE_DEPTH_JUMP * a.min(b));
        let mut discontinuity = vec![false; w * h];
        for y in 0..h {
            for x in 0..w {
                let z = depth(x, y);
                let right = x + 1 < w && jump(z, depth(x + 1, y));
                let down = y + 1 < h && jump(z, depth(x, y + 1));
                if right {
                    discontinuity[y * w + x] = true;
                    discontinuity[y * w + x + 1] = true;
                }
                if down {
                    discontinuity[y * w + x] = true;
                    discontinuity[(y + 1) * w + x] = true;
                }
            }
        }
        let r = reach as usize;
        (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .map(|(x, y)| {
                is_covered(&self.texels[y * w + x])
                    && (y.saturating_sub(r)..(y + r + 1).min(h)).any(|qy| (x.saturating_sub(r)..(x + r + 1).min(w)).any(|qx| discontinuity[qy * w + qx]))
            })
            .collect()
    }
}

/// The relative jump in linear depth between 4-neighbours that [`GBuffer::edge_mask`] calls a
/// discontinuity: 5 % of the nearer depth. A plane whose normal is α from the view ray changes
/// depth by about tan α / f a pixel near the image's centre (1.2 % at α = 80° for f = 463 px,
/// 384 rows at a 45° field of view), so only planes beyond about 87° count as edges there.
pub const EDGE_DEPTH_JUMP: f32 = 0.05;

/// Which pass a timestamp closes: what timings, reports and tests look a pass up by (its
/// `name` is what reports print and JSON carries).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PassId {
    Gbuffer,
    DepthMip,
    TapDepth,
    AoFull,
    AoCross,
    AoLine,
    AoLine2k,
    AoLineX,
    AoTransportY,
    AoNaiveY,
    AoPolarY,
    AoWholeLinesY,
    AoBlur,
    AoAccumulate,
    AoBlurX,
    AoBlurY,
    AoDownsample,
    AoUpsample,
    ShadowMap,
    Shading,
}

impl PassId {
    pub fn name(self) -> &'static str {
        match self {
            PassId::Gbuffer => "gbuffer",
            PassId::DepthMip => "depth_mip",
            PassId::TapDepth => "tap_depth",
            PassId::AoFull => "ao_full",
            PassId::AoCross => "ao_cross",
            PassId::AoLine => "ao_line",
            PassId::AoLine2k => "ao_line_2k",
            PassId::AoLineX => "ao_line_x",
            PassId::AoTransportY => "ao_transport_y",
            PassId::AoNaiveY => "ao_naive_y",
            PassId::AoPolarY => "ao_polar_y",
            PassId::AoWholeLinesY => "ao_whole_lines_y",
            PassId::AoBlur => "ao_blur",
            PassId::AoAccumulate => "ao_accumulate",
            PassId::AoBlurX => "ao_blur_x",
            PassId::AoBlurY => "ao_blur_y",
            PassId::AoDownsample => "ao_downsample",
            PassId::AoUpsample => "ao_upsample",
            PassId::ShadowMap => "shadow_map",
            PassId::Shading => "shading",
        }
    }

    /// The AO passes proper, what Table 1 times: the estimator's passes, the depth MIP's
    /// prefilter, the compact taps' one and, at half resolution, the downsample and the upsample
    /// (without which there is no full-size AO); not the G-buffer, the blur, the accumulation,
    /// the shadow maps or the shading.
    pub fn is_ao(self) -> bool {
        !matches!(self, PassId::Gbuffer | PassId::AoAccumulate | PassId::ShadowMap | PassId::Shading) && !self.is_blur()
    }

    /// A pass of the blur (whole, or one of its two 1-D passes).
    pub fn is_blur(self) -> bool {
        matches!(self, PassId::AoBlur | PassId::AoBlurX | PassId::AoBlurY)
    }
}

/// As its name.
impl Serialize for PassId {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> std::result::Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}

impl std::fmt::Display for PassId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::{GBuffer, Intrinsics};

    /// A face-on plane at z = 2 left of column 5 and z = 4 from it on (a jump of 100 %), row 0
    /// background: the discontinuities are columns 4 and 5 and the row pair 0–1; within 2 px of
    /// them lie columns 2 … 7 and rows 1 … 3 (the covered ones: row 0 is background). A 3 % step (below 5 %)
    /// is no edge.
    #[test]
    fn the_edge_mask_marks_the_covered_pixels_within_reach_of_a_jump() {
        let (w, h) = (12u32, 6u32);
        let gbuffer = |far: f32| {
            let texels = (0..w * h).map(|i| (i % w, i / w)).map(|(x, y)| if y == 0 { [0.0; 4] } else { [0.0, 0.0, 1.0, if x < 5 { 2.0 } else { far }] }).collect();
            GBuffer { width: w, height: h, intrinsics: Intrinsics { focal: 10.0, principal: [6.0, 3.0] }, texels }
        };
        let mask = gbuffer(4.0).edge_mask(2);
        for y in 0..h {
            for x in 0..w {
                let expected = y > 0 && ((2..=7).contains(&x) || y <= 3);
                assert_eq!(mask[(y * w + x) as usize], expected, "({x}, {y})");
            }
        }
        let gentle = gbuffer(2.06).edge_mask(2);
        assert!((0..w * h).all(|i| gentle[i as usize] == (i / w > 0 && i / w <= 3)), "a 3 % step counted as an edge");
    }
}
