//! ao_accumulate.comp on the CPU: the reprojection of the history and the accumulation, line
//! for line, and [`Sequence`], which carries the history from one frame to the next as the GPU
//! frame does.

use super::{GBuffer, KernelContext, Surface};
use crate::ao::plan::{Mode, Plan};
use crate::ao::temporal::ReprojectionBlock;
use glam::{IVec2, Vec2, Vec3};

/// `SNAP` of ao_accumulate.comp.
const SNAP: f32 = 1.0 / 1024.0;

/// The previous frame as the accumulation reads it: its (A, c) and its G-buffer.
#[derive(Clone, Debug)]
pub struct History {
    pub values: Vec<[f32; 2]>,
    pub gbuffer: GBuffer,
}

fn snap(f: f32) -> f32 {
    if f < SNAP {
        0.0
    } else if f > 1.0 - SNAP {
        1.0
    } else {
        f
    }
}

/// Where the surface `c` (this frame's view space) lies in the previous frame: its position and
/// normal in the previous view space and s, the previous frame's pixel space (pixel q's centre
/// at s = q). `None` when it lies behind the previous camera.
pub fn reproject(block: &ReprojectionBlock, c: &Surface) -> Option<(Vec3, Vec3, Vec2)> {
    let p1 = block.point_to_previous(c.pos);
    let n1 = block.direction_to_previous(c.normal);
    let z1 = -p1.z;
    if !(z1 > 0.0) {
        return None;
    }
    let k = block.previous_intrinsics;
    let s = Vec2::new(k[1] + p1.x / (z1 * k[0]), k[2] - p1.y / (z1 * k[0])) - 0.5;
    Some((p1, n1, s))
}

/// `reprojected_history` of ao_accumulate.comp: the history (H, c) at c's place in the previous
/// frame, read bilinearly from the taps that saw the same surface; c = 0 where none did.
pub fn reprojected_history(block: &ReprojectionBlock, history: Option<&History>, c: &Surface) -> Vec2 {
    let Some(history) = history.filter(|_| block.has_history()) else { return Vec2::ZERO };
    let Some((p1, n1, s)) = reproject(block, c) else { return Vec2::ZERO };
    let (w, h) = (history.gbuffer.width as i32, history.gbuffer.height as i32);
    let k = block.previous_intrinsics;
    let base = s.floor();
    let f = Vec2::new(snap(s.x - base.x), snap(s.y - base.y));
    let mut sum = Vec3::ZERO;
    for dy in 0..=1 {
        for dx in 0..=1 {
            let b = (if dx == 1 { f.x } else { 1.0 - f.x }) * (if dy == 1 { f.y } else { 1.0 - f.y });
            let q = IVec2::new(base.x as i32 + dx, base.y as i32 + dy);
            if b <= 0.0 || q.x < 0 || q.y < 0 || q.x >= w || q.y >= h {
                continue;
            }
            let i = (q.y * w + q.x) as usize;
            let g = history.gbuffer.texels[i];
            if !(g[3] > 0.0) {
                continue;
            }
            let d = (Vec2::new(q.x as f32, q.y as f32) + 0.5 - Vec2::new(k[1], k[2])) * k[0];
            let q1 = g[3] * Vec3::new(d.x, -d.y, -1.0);
            let near_plane = (q1 - p1).dot(n1).abs() <= block.history[2];
            let same_facing = Vec3::new(g[0], g[1], g[2]).dot(n1) >= block.history[3];
            if !(near_plane && same_facing) {
                continue;
            }
            let [a, count] = history.values[i];
            sum += Vec3::new(b * a, b * count, b);
        }
    }
    if !(sum.z > 1e-3) {
        return Vec2::ZERO;
    }
    Vec2::new(sum.x, sum.y) / sum.z
}

/// ao_accumulate.comp at pixel p: (A, c') from this frame's `input` AO.
pub(super) fn accumulate_pixel(ctx: &KernelContext, input: &[f32], block: &ReprojectionBlock, history: Option<&History>, p: IVec2) -> [f32; 2] {
    let c = ctx.fetch_surface(p);
    if c.is_background() {
        return [1.0, 0.0];
    }
    let width = ctx.push.size[0];
    let at = |q: IVec2| (q.y * width + q.x) as usize;
    let a = input[at(p)];
    let mut h = reprojected_history(block, history, &c);
    if matches!(ctx.spec.mode, Mode::Accumulate { clamp: true, .. }) && h.y > 0.0 {
        let (mut lo, mut hi) = (a, a);
        for dy in -1..=1 {
            for dx in -1..=1 {
                let q = p + IVec2::new(dx, dy);
                if q.x < 0 || q.y < 0 || q.x >= width || q.y >= ctx.push.size[1] || !(ctx.gbuffer.texels[at(q)][3] > 0.0) {
                    continue;
                }
                lo = lo.min(input[at(q)]);
                hi = hi.max(input[at(q)]);
            }
        }
        h.x = h.x.clamp(lo, hi);
    }
    let n = block.history[1];
    let w = (1.0 / (h.y + 1.0)).max(1.0 / n);
    let accumulated = h.x * (1.0 - w) + a * w;
    [accumulated, (h.y + 1.0).min(n)]
}

/// Frames of an accumulating plan run on the CPU one after another, the history carried from
/// each to the next, as the GPU frame carries it from run to run.
#[derive(Default)]
pub struct Sequence {
    pub history: Option<History>,
}

impl Sequence {
    /// Runs `plan` over `gbuffer` with the reprojection `block` (the one the GPU frame used, which
    /// its `reprojection()` gives before the run), and keeps its history for the next frame.
    pub fn step(&mut self, gbuffer: &GBuffer, plan: &Plan, block: &ReprojectionBlock) -> super::ReferenceOutput {
        let out = super::run_plan_accumulating(gbuffer, plan, block, self.history.as_ref());
        self.history = Some(History { values: out.history.clone(), gbuffer: gbuffer.clone() });
        out
    }
}
