//! ao_accumulate.comp on the CPU: the reprojection of the history, its filters, clips and
//! rejections, and the accumulation, line for line, and [`Sequence`], which carries the history
//! from one frame to the next as the GPU frame does.

use super::{GBuffer, KernelContext, Surface};
use crate::ao::plan::{Mode, Plan};
use crate::ao::temporal::{Accumulator, HistoryBlend, HistoryClip, HistoryFilter, Rejection, ReprojectionBlock};
use glam::{IVec2, Vec2, Vec3};

/// `SNAP` of ao_accumulate.comp.
const SNAP: f32 = 1.0 / 1024.0;
/// `CLIP_SCALE_FLOOR` of ao_accumulate.comp: the least box half width the adaptive count cut
/// divides by.
const CLIP_SCALE_FLOOR: f32 = 1.0 / 1024.0;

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

/// The surface at pixel q of a G-buffer, as `fetch_surface` reconstructs it.
pub fn surface_at(gbuffer: &GBuffer, q: IVec2) -> Surface {
    let g = gbuffer.texels[(q.y * gbuffer.width as i32 + q.x) as usize];
    let inv_focal = 1.0 / gbuffer.intrinsics.focal;
    let [cx, cy] = gbuffer.intrinsics.principal;
    let ray = Vec3::new(((q.x as f32 + 0.5) - cx) * inv_focal, -(((q.y as f32 + 0.5) - cy) * inv_focal), -1.0);
    Surface { depth: g[3], normal: Vec3::new(g[0], g[1], g[2]), pos: g[3] * ray }
}

/// Catmull-Rom weights of the texels at −1, 0, 1, 2 for a fraction t (`catmull_rom` of
/// ao_accumulate.comp): exactly (0, 1, 0, 0) at t = 0.
pub fn catmull_rom(t: f32) -> [f32; 4] {
    [t * (-0.5 + t * (1.0 - 0.5 * t)), 1.0 + t * t * (-2.5 + 1.5 * t), t * (0.5 + t * (2.0 - 1.5 * t)), t * t * (-0.5 + 0.5 * t)]
}

/// The history at its reprojected place, as ao_accumulate.comp's `reprojected_history` reads it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HistoryRead {
    /// H, the history's AO (0 where there is none).
    pub value: f32,
    /// c, its frame count: 0 where no texel saw p's surface.
    pub count: f32,
    /// Whether p's surface lies off p's own centre in the previous frame (s snapped to a pixel
    /// centre within 1/1024 per axis ≠ p); false where it has no place there.
    pub moved: bool,
}

impl HistoryRead {
    const NONE: HistoryRead = HistoryRead { value: 0.0, count: 0.0, moved: false };
}

/// Where p's surface is in the previous frame, with the plane distance a texel may have.
struct Reprojected {
    p1: Vec3,
    n1: Vec3,
    tau: f32,
}

/// What the rejection says of a history texel: it saw p's surface, or why not.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Verdict {
    Valid,
    /// Outside the previous image.
    Outside,
    /// Background in the previous frame.
    Background,
    /// Farther from p's tangent plane than the rejection allows.
    Plane,
    /// Its normal makes a cosine below τ_n with p's.
    Normal,
}

/// `valid_texel` of ao_accumulate.comp: whether the previous frame's texel q saw p's surface,
/// and if not, the first test it failed.
fn texel_verdict(block: &ReprojectionBlock, previous: &GBuffer, r: &Reprojected, q: IVec2) -> Verdict {
    let (w, h) = (previous.width as i32, previous.height as i32);
    if q.x < 0 || q.y < 0 || q.x >= w || q.y >= h {
        return Verdict::Outside;
    }
    let g = previous.texels[(q.y * w + q.x) as usize];
    if !(g[3] > 0.0) {
        return Verdict::Background;
    }
    let k = block.previous_intrinsics;
    let d = (Vec2::new(q.x as f32, q.y as f32) + 0.5 - Vec2::new(k[1], k[2])) * k[0];
    let q1 = g[3] * Vec3::new(d.x, -d.y, -1.0);
    if !((q1 - r.p1).dot(r.n1).abs() <= r.tau) {
        return Verdict::Plane;
    }
    if !(Vec3::new(g[0], g[1], g[2]).dot(r.n1) >= block.history[3]) {
        return Verdict::Normal;
    }
    Verdict::Valid
}

fn valid_texel(block: &ReprojectionBlock, previous: &GBuffer, r: &Reprojected, q: IVec2) -> bool {
    texel_verdict(block, previous, r, q) == Verdict::Valid
}

/// The verdicts on the 2 × 2 texels the bilinear read of p's history weighs, with their weights
/// (nonzero ones only), under `rejection`; empty where p lies behind the previous camera.
pub fn bilinear_verdicts(block: &ReprojectionBlock, previous: &GBuffer, c: &Surface, rejection: Rejection) -> Vec<(f32, Verdict)> {
    let Some((p1, n1, s)) = reproject(block, c) else { return Vec::new() };
    let r = Reprojected { p1, n1, tau: plane_tolerance(block, p1, n1, rejection) };
    let base = s.floor();
    let f = Vec2::new(snap(s.x - base.x), snap(s.y - base.y));
    let mut verdicts = Vec::new();
    for dy in 0..=1 {
        for dx in 0..=1 {
            let b = (if dx == 1 { f.x } else { 1.0 - f.x }) * (if dy == 1 { f.y } else { 1.0 - f.y });
            if b > 0.0 {
                verdicts.push((b, texel_verdict(block, previous, &r, IVec2::new(base.x as i32 + dx, base.y as i32 + dy))));
            }
        }
    }
    verdicts
}

/// τ: how far from p's tangent plane (P', n') a valid texel may lie.
fn plane_tolerance(block: &ReprojectionBlock, p1: Vec3, n1: Vec3, rejection: Rejection) -> f32 {
    match rejection {
        Rejection::Fixed => block.history[2],
        Rejection::Footprint => {
            let facing = (n1.dot(p1).abs() / p1.length()).max(0.25);
            block.adapt[1] * -p1.z * block.previous_intrinsics[0] / facing
        }
    }
}

/// `reprojected_history` of ao_accumulate.comp: the history (H, c) at the place in the previous
/// frame of pixel `p`'s surface `c`, read by the accumulator's filter from the texels that saw the
/// same surface (its rejection), and how far p moved; c = 0 where no texel did.
pub fn reprojected_history(block: &ReprojectionBlock, history: Option<&History>, c: &Surface, p: IVec2, accumulator: Accumulator) -> HistoryRead {
    reprojected_history_shifted(block, history, c, p, accumulator, Vec2::ZERO)
}

/// [`reprojected_history`] read `shift` pixels away from the reprojected place (the resampling
/// study's round trip; zero in the kernel).
pub fn reprojected_history_shifted(block: &ReprojectionBlock, history: Option<&History>, c: &Surface, p: IVec2, accumulator: Accumulator, shift: Vec2) -> HistoryRead {
    let Some(history) = history.filter(|_| block.has_history()) else { return HistoryRead::NONE };
    let Some((p1, n1, s)) = reproject(block, c) else { return HistoryRead::NONE };
    let s = s + shift;
    let r = Reprojected { p1, n1, tau: plane_tolerance(block, p1, n1, accumulator.rejection) };
    let w = history.gbuffer.width as i32;
    let value_at = |q: IVec2| history.values[(q.y * w + q.x) as usize];
    let base = s.floor();
    let f = Vec2::new(snap(s.x - base.x), snap(s.y - base.y));
    let moved = base + f != p.as_vec2();
    let base = IVec2::new(base.x as i32, base.y as i32);
    let mut sum = Vec3::ZERO;
    for dy in 0..=1 {
        for dx in 0..=1 {
            let b = (if dx == 1 { f.x } else { 1.0 - f.x }) * (if dy == 1 { f.y } else { 1.0 - f.y });
            let q = base + IVec2::new(dx, dy);
            if b <= 0.0 || !valid_texel(block, &history.gbuffer, &r, q) {
                continue;
            }
            let [a, count] = value_at(q);
            sum += Vec3::new(b * a, b * count, b);
        }
    }
    if !(sum.z > 1e-3) {
        return HistoryRead { moved, ..HistoryRead::NONE };
    }
    let mut value = sum.x / sum.z;
    let off_centre = f.x > 0.0 && f.x < 1.0 || f.y > 0.0 && f.y < 1.0;
    if accumulator.filter == HistoryFilter::CatmullRom && off_centre {
        let (wx, wy) = (catmull_rom(f.x), catmull_rom(f.y));
        let (mut v, mut weight) = (0.0f32, 0.0f32);
        let complete = (0..4).all(|j| {
            (0..4).all(|i| {
                let b = wx[i] * wy[j];
                if b == 0.0 {
                    return true;
                }
                let q = base + IVec2::new(i as i32 - 1, j as i32 - 1);
                if !valid_texel(block, &history.gbuffer, &r, q) {
                    return false;
                }
                v += b * value_at(q)[0];
                weight += b;
                true
            })
        });
        if complete {
            value = (v / weight).clamp(0.0, 1.0);
        }
    }
    HistoryRead { value, count: sum.y / sum.z, moved }
}

/// The 3 × 3 neighbourhood's box the history is held to, and its half width β: the min–max, or
/// the mean ± γσ.
pub fn neighbourhood_box(gbuffer: &GBuffer, input: &[f32], p: IVec2, clip: HistoryClip, gamma: f32) -> (f32, f32) {
    let (width, height) = (gbuffer.width as i32, gbuffer.height as i32);
    let at = |q: IVec2| (q.y * width + q.x) as usize;
    let a = input[at(p)];
    let (mut lo, mut hi, mut d1, mut d2, mut count) = (a, a, 0.0f32, 0.0f32, 0.0f32);
    for dy in -1..=1 {
        for dx in -1..=1 {
            let q = p + IVec2::new(dx, dy);
            if q.x < 0 || q.y < 0 || q.x >= width || q.y >= height || !(gbuffer.texels[at(q)][3] > 0.0) {
                continue;
            }
            let v = input[at(q)];
            lo = lo.min(v);
            hi = hi.max(v);
            d1 += v - a;
            d2 += (v - a) * (v - a);
            count += 1.0;
        }
    }
    if clip == HistoryClip::Variance {
        let shift = d1 / count;
        let mean = a + shift;
        let sigma = (d2 / count - shift * shift).max(0.0).sqrt();
        return (mean - gamma * sigma, mean + gamma * sigma);
    }
    (lo, hi)
}

/// ao_accumulate.comp at pixel p: (A, c') from this frame's `input` AO.
pub(super) fn accumulate_pixel(ctx: &KernelContext, input: &[f32], block: &ReprojectionBlock, history: Option<&History>, p: IVec2) -> [f32; 2] {
    let c = ctx.fetch_surface(p);
    if c.is_background() {
        return [1.0, 0.0];
    }
    let Mode::Accumulate { accumulator, .. } = ctx.spec.mode else { unreachable!("accumulate_pixel runs the accumulation's mode") };
    let width = ctx.push.size[0];
    let a = input[(p.y * width + p.x) as usize];
    let read = reprojected_history(block, history, &c, p, accumulator);
    let (mut h, mut count) = (read.value, read.count);
    let moved = read.moved;
    let adaptive = accumulator.blend == HistoryBlend::Adaptive;
    let clips = accumulator.clip == HistoryClip::Minmax || (accumulator.clip == HistoryClip::Variance && moved);
    if clips && count > 0.0 {
        let (lo, hi) = neighbourhood_box(ctx.gbuffer, input, p, accumulator.clip, block.adapt[0]);
        // GLSL's clamp, min(max(h, lo), hi): f32::clamp would panic on a NaN bound
        let clipped = h.max(lo).min(hi);
        if adaptive {
            let half_width = (0.5 * (hi - lo)).max(CLIP_SCALE_FLOOR);
            let moved_by = (h - clipped).abs();
            if moved && moved_by > 0.0 {
                count *= half_width / (half_width + moved_by);
            }
        }
        h = clipped;
    }
    let n = if adaptive && moved { block.adapt[2] } else { block.history[1] };
    let w = (1.0 / (count + 1.0)).max(1.0 / n);
    let accumulated = h * (1.0 - w) + a * w;
    [accumulated, (count + 1.0).min(n)]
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
