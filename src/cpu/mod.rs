//! The CPU side. Here: the twin of every AO kernel of `glsl/`, written again in Rust line for
//! line, with the same G-buffer in, the same frame table and the same plan of passes; the tests
//! check the GPU against it. The tap positions are integer arithmetic on both sides and every
//! estimator is continuous in its inputs, so the two agree to float rounding (see
//! ao_common.glsl). Beside it: each technique's own quantity integrated densely ([`dense_reference`]) and
//! the ray-traced truths ([`truth`]), the references the estimates are judged against.

mod dense;
mod estimators;
pub mod reference_cache;
pub mod temporal;
pub mod truth;

pub use dense::{dense_reference, dense_reference_at};
pub use estimators::{Crytek, Estimator, Floor, Gtao, Hbao, Vo};
pub(crate) use estimators::with_estimator;

pub use crate::ao::GBuffer;
use crate::ao::pattern::FrameTable;
use crate::ao::layout::{
    BLUR_BOX, BLUR_X, BLUR_Y, CROSS_POLAR, LINE_AXIS_Y, LINE_WRITES_AO, LINE_WRITES_NEAR, LINE_WRITES_SUMS, TAP_DEPTH_GBUFFER, TAP_DEPTH_R16F,
    TAP_LAYOUT_PIXEL, TRANSPORT_POLAR, TRANSPORT_SEPARABLE, TRANSPORT_WHOLE_LINES,
};
use crate::ao::plan::{AoPush, Kernel, Plan};
use crate::ao::temporal::ReprojectionBlock;
use glam::{IVec2, Vec2, Vec3};
use rayon::prelude::*;


/// One G-buffer sample (`Surface` in ao_common.glsl).
#[derive(Clone, Copy, Debug)]
pub struct Surface {
    pub pos: Vec3,
    pub normal: Vec3,
    pub depth: f32,
}

impl Surface {
    pub fn is_background(&self) -> bool {
        !(self.depth > 0.0)
    }
}

const MAX_STEP_PX: f32 = 1024.0;
const STEP_SUBPIXEL: f32 = 4.0;
const TAP_SHIFT: i32 = 14;
const MIP_LOG_OFFSET: i32 = crate::ao::layout::DEPTH_MIP_LOG_OFFSET as i32;

/// `tap_step` of ao_common.glsl: a pass's tap step, in quarter pixels, for a centre at linear
/// depth `depth` (world layout: (R f / h) / z, capped; pixel layout: one pixel).
pub fn tap_step(push: &AoPush, depth: f32) -> i32 {
    if push.tap_layout == TAP_LAYOUT_PIXEL {
        return STEP_SUBPIXEL as i32;
    }
    ((push.step_scale / depth).min(MAX_STEP_PX) * STEP_SUBPIXEL) as i32
}

/// What every kernel reads: the G-buffer, the frame table and the pass's push constants.
pub struct KernelContext<'a> {
    pub gbuffer: &'a GBuffer,
    pub frames: &'a FrameTable,
    pub push: AoPush,
    /// The floor twin's kernels (`FLOOR_KERNEL`): the geometric weight is the tap's depth.
    pub floor: bool,
}

impl KernelContext<'_> {
    fn size(&self) -> IVec2 {
        IVec2::new(self.push.size[0], self.push.size[1])
    }

    pub fn view_ray(&self, q: IVec2) -> Vec3 {
        let cx = ((q.x as f32 + 0.5) - self.push.principal[0]) * self.push.inv_focal;
        let cy = ((q.y as f32 + 0.5) - self.push.principal[1]) * self.push.inv_focal;
        Vec3::new(cx, -cy, -1.0)
    }

    pub fn fetch_surface(&self, q: IVec2) -> Surface {
        let g = self.gbuffer.texels[(q.y * self.push.size[0] + q.x) as usize];
        Surface { depth: g[3], normal: Vec3::new(g[0], g[1], g[2]), pos: g[3] * self.view_ray(q) }
    }

    /// `fetch_tap` of ao_common.glsl: a tap from the G-buffer, or from the compact chain — the
    /// G-buffer's depth at the (snapped) pixel, as tap_depth.comp copied it (r16f: rounded by
    /// [`half_round`]), and no normal.
    pub fn fetch_tap(&self, q: IVec2) -> Surface {
        if self.push.tap_depth == TAP_DEPTH_GBUFFER {
            return self.fetch_surface(q);
        }
        let z = self.gbuffer.texels[(q.y * self.push.size[0] + q.x) as usize][3];
        let depth = if self.push.tap_depth == TAP_DEPTH_R16F { half_round(z) } else { z };
        Surface { depth, normal: Vec3::ZERO, pos: depth * self.view_ray(q) }
    }

    fn pattern_cell(&self, p: IVec2) -> usize {
        let m = self.push.pattern;
        ((p.x & (m - 1)) + m * (p.y & (m - 1))) as usize
    }

    fn frame_dir(&self, p: IVec2, j: i32) -> IVec2 {
        let d = self.frames.dirs[self.pattern_cell(p) * self.push.dir_count as usize + j as usize];
        IVec2::new(d[0], d[1])
    }

    fn tap_step(&self, depth: f32) -> i32 {
        tap_step(&self.push, depth)
    }

    fn tap_pixel(&self, p: IVec2, offset_fixed: IVec2) -> IVec2 {
        let half = 1 << (TAP_SHIFT - 1);
        let q = p + IVec2::new((offset_fixed.x + half) >> TAP_SHIFT, (offset_fixed.y + half) >> TAP_SHIFT);
        q.clamp(IVec2::ZERO, self.size() - 1)
    }

    fn line_tap(&self, p: IVec2, s4: i32, e: IVec2, t: i32) -> IVec2 {
        self.tap_pixel(p, e * (t * s4))
    }

    /// `mip_level` of ao_common.glsl: the depth MIP level of a tap `reach4` quarter pixels out.
    fn mip_level(&self, reach4: i32) -> i32 {
        let msb = if reach4 >> 2 == 0 { -1 } else { 31 - (reach4 >> 2).leading_zeros() as i32 };
        (msb - MIP_LOG_OFFSET).clamp(0, self.push.mip_levels)
    }

    /// `mip_snap` of ao_common.glsl: the pixel whose texel the level holds for q's block. The
    /// level's texel is a copy of that pixel's G-buffer texel (depth_mip.comp), so the CPU reads
    /// the G-buffer there: `fetch_level(q, l)` is `fetch_surface(mip_snap(q, l))`.
    fn mip_snap(&self, q: IVec2, level: i32) -> IVec2 {
        if level == 0 {
            return q;
        }
        (((q >> level) << level) + (1 << (level - 1))).min(self.size() - 1)
    }

    /// `geometric_weight` of ao_common.glsl.
    pub fn geometric_weight(&self, c: &Surface, q: &Surface) -> f32 {
        if self.floor {
            return q.depth;
        }
        if q.is_background() {
            return 0.0;
        }
        let plane_dist = (q.pos - c.pos).dot(c.normal).abs() * (1.0 / (self.push.weight_sigma * self.push.radius));
        let w_plane = (1.0 - plane_dist * plane_dist).max(0.0);
        let cn = c.normal.dot(q.normal).max(0.0);
        let cn2 = cn * cn;
        let cn4 = cn2 * cn2;
        w_plane * (cn4 * cn4)
    }

    /// `walk_line` of line_walk.glsl, with `on_tap` as a closure (q, tap, t, the tap's
    /// unweighted (num, den) for a weighted-sum estimator or zero).
    fn walk_line<E: Estimator>(
        &self,
        p: IVec2,
        c: &Surface,
        e: IVec2,
        s4: i32,
        h: i32,
        polar: bool,
        mut on_tap: impl FnMut(IVec2, &Surface, i32, Vec2),
    ) -> E::Acc {
        let mut acc = E::begin(c, e);
        let mut walk_tap = |acc: &mut E::Acc, q: IVec2, s: &Surface, t: i32, side: usize| match E::tap_sums(self, c, q, s) {
            Some(tap_sums) => {
                E::add_sums(acc, (if polar { t.abs() as f32 } else { 1.0 }) * tap_sums);
                on_tap(q, s, t, tap_sums);
            }
            None => {
                E::tap(acc, self, c, q, s, side);
                on_tap(q, s, t, Vec2::ZERO);
            }
        };
        if E::CENTER_TAP && !polar {
            walk_tap(&mut acc, p, c, 0, 0);
        }
        for t in 1..=h {
            let level = self.mip_level(t * s4);
            let q_pos = self.mip_snap(self.line_tap(p, s4, e, t), level);
            walk_tap(&mut acc, q_pos, &self.fetch_tap(q_pos), t, 0);
            let q_neg = self.mip_snap(self.line_tap(p, s4, e, -t), level);
            walk_tap(&mut acc, q_neg, &self.fetch_tap(q_neg), -t, 1);
        }
        acc
    }
}

fn perp(e: IVec2) -> IVec2 {
    IVec2::new(-e.y, e.x)
}

/// `half_round` of tap_depth.comp: z rounded to the nearest half float (ties to even), as a
/// float; depths past 65504 clamp there.
pub fn half_round(z: f32) -> f32 {
    let b = z.min(65504.0).to_bits();
    let b = b.wrapping_add(0xFFF + ((b >> 13) & 1));
    f32::from_bits(b & !0x1FFF)
}

/// ao_cross.comp at pixel p.
fn cross_pixel<E: Estimator>(ctx: &KernelContext, p: IVec2) -> f32 {
    let c = ctx.fetch_surface(p);
    if c.is_background() {
        return 1.0;
    }
    let polar = E::WEIGHTED_SUMS && ctx.push.mode == CROSS_POLAR;
    let ex = ctx.frame_dir(p, 0);
    let s4 = ctx.tap_step(c.depth);
    let h = ctx.push.half_taps;
    let x_line = ctx.walk_line::<E>(p, &c, ex, s4, h, polar, |_, _, _, _| {});
    let y_line = ctx.walk_line::<E>(p, &c, perp(ex), s4, h, polar, |_, _, _, _| {});
    let occ = if polar {
        let sums = E::sums(&x_line) + E::sums(&y_line);
        if sums.y > 0.0 {
            sums.x / sums.y
        } else {
            0.0
        }
    } else {
        (E::occlusion(&x_line) + E::occlusion(&y_line)) / 2.0
    };
    1.0 - occ
}

/// ao_full.comp at pixel p.
fn full_pixel<E: Estimator>(ctx: &KernelContext, p: IVec2) -> f32 {
    let c = ctx.fetch_surface(p);
    if c.is_background() {
        return 1.0;
    }
    let s4 = ctx.tap_step(c.depth);
    let h = ctx.push.half_taps;
    let occ = if E::STAR_LAYOUT {
        let mut sums = Vec2::ZERO;
        for j in 0..ctx.push.dir_count {
            sums += E::line_sums(&ctx.walk_line::<E>(p, &c, ctx.frame_dir(p, j), s4, h, false, |_, _, _, _| {}));
        }
        if sums.y > 0.0 {
            sums.x / sums.y
        } else {
            0.0
        }
    } else {
        let ex = ctx.frame_dir(p, 0) * s4;
        let ey = perp(ex);
        let mut acc = E::begin(&c, ex);
        for b in -h..=h {
            for a in -h..=h {
                let level = ctx.mip_level(a.abs().max(b.abs()) * s4);
                let q = ctx.mip_snap(ctx.tap_pixel(p, ex * a + ey * b), level);
                E::tap(&mut acc, ctx, &c, q, &ctx.fetch_tap(q), 0);
            }
        }
        E::occlusion(&acc)
    };
    1.0 - occ
}

/// What ao_line.comp writes at one pixel: the value of `BINDING_OCC_LINE` (OCC or the near
/// occupancy) or `BINDING_AO_RAW` (AO), and the polar sums of `BINDING_LINE_SUMS`.
#[derive(Clone, Copy, Default)]
struct LineOut {
    value: f32,
    sums: Vec2,
}

/// ao_line.comp at pixel p.
fn line_pixel<E: Estimator>(ctx: &KernelContext, p: IVec2) -> LineOut {
    let mode = ctx.push.mode;
    let polar = mode & LINE_WRITES_SUMS != 0;
    let c = ctx.fetch_surface(p);
    let (mut acc, mut near) = (E::begin(&c, IVec2::ZERO), E::begin(&c, IVec2::ZERO));
    if !c.is_background() {
        let mut e = ctx.frame_dir(p, 0);
        if mode & LINE_AXIS_Y != 0 {
            e = perp(e);
        }
        let s4 = ctx.tap_step(c.depth);
        acc = ctx.walk_line::<E>(p, &c, e, s4, ctx.push.half_taps, polar, |_, _, _, _| {});
        if mode & LINE_WRITES_NEAR != 0 {
            near = ctx.walk_line::<E>(p, &c, e, s4, 1, false, |_, _, _, _| {});
        }
    }
    let occ = if c.is_background() { 0.0 } else { E::occlusion(&acc) };
    let value = if mode & LINE_WRITES_AO != 0 {
        1.0 - occ
    } else if mode & LINE_WRITES_NEAR != 0 {
        E::occlusion(&near)
    } else {
        occ
    };
    LineOut { value, sums: E::sums(&acc) }
}

/// ao_transport.comp at pixel p, given pass 1's images.
fn transport_pixel<E: Estimator>(ctx: &KernelContext, occ_line: &[f32], line_sums: &[Vec2], p: IVec2) -> f32 {
    let c = ctx.fetch_surface(p);
    if c.is_background() {
        return 1.0;
    }
    let mode = ctx.push.mode;
    let polar = E::WEIGHTED_SUMS && (mode == TRANSPORT_SEPARABLE || mode == TRANSPORT_POLAR);
    let width = ctx.push.size[0];
    let at = |q: IVec2| (q.y * width + q.x) as usize;
    let (mut moved, mut moved_weight) = (0.0f32, 0.0f32);
    let ey = perp(ctx.frame_dir(p, 0));
    let inv_rows = 1.0 / (ctx.push.half_taps + 1) as f32;
    let acc = ctx.walk_line::<E>(p, &c, ey, ctx.tap_step(c.depth), ctx.push.half_taps, polar, |q, tap, t, tap_sums| {
        if t == 0 {
            return;
        }
        match mode {
            TRANSPORT_SEPARABLE if E::WEIGHTED_SUMS => {
                if t.abs() >= 2 {
                    let in_cell = ey.dot(ctx.frame_dir(q, 0)).abs() <= CELL_COS_LIMIT;
                    let w = if in_cell { ctx.geometric_weight(&c, tap) } else { 0.0 };
                    moved += t.abs() as f32 * w * (tap_sums.y * occ_line[at(q)] - tap_sums.x);
                }
            }
            TRANSPORT_SEPARABLE => {
                if t.abs() == 1 {
                    let w = ctx.geometric_weight(&c, tap);
                    moved += w * occ_line[at(q)];
                    moved_weight += w;
                }
            }
            TRANSPORT_WHOLE_LINES => {
                let beta = t as f32 * inv_rows;
                let w = ctx.geometric_weight(&c, tap) * (1.0 - beta * beta);
                moved += w * occ_line[at(q)];
                moved_weight += w;
            }
            _ => {}
        }
    });
    let occ = if polar {
        let sums = line_sums[at(p)] + E::sums(&acc);
        if sums.y > 0.0 {
            (sums.x + moved) / sums.y
        } else {
            0.0
        }
    } else {
        (occ_line[at(p)] + E::occlusion(&acc) + moved) / (2.0 + moved_weight)
    };
    1.0 - occ
}

/// The cell transport's test |ey(p) · ex(q)| ≤ 1/2, in the frame table's integer units (2^-24).
const CELL_COS_LIMIT: i32 = 1 << (2 * 12 - 1);

/// ao_blur.comp at pixel p: `input` is the raw AO, or the x pass's output for `BLUR_Y`.
fn blur_pixel(ctx: &KernelContext, input: &[f32], p: IVec2) -> f32 {
    let c = ctx.fetch_surface(p);
    if c.is_background() {
        return 1.0;
    }
    let mode = ctx.push.mode;
    let r = ctx.push.pattern / 2;
    let even = ctx.push.pattern % 2 == 0;
    let box_weight = |o: i32| if even && o.abs() == r && r > 0 { 0.5 } else { 1.0 };
    let size = ctx.size();
    let inside = |q: IVec2| q.x >= 0 && q.y >= 0 && q.x < size.x && q.y < size.y;
    let at = |q: IVec2| input[(q.y * size.x + q.x) as usize];
    let (mut sum, mut weight) = (0.0f32, 0.0f32);
    if mode == BLUR_X || mode == BLUR_Y {
        let axis = if mode == BLUR_X { IVec2::X } else { IVec2::Y };
        for o in -r..=r {
            let q = p + axis * o;
            if !inside(q) {
                continue;
            }
            let w = box_weight(o) * ctx.geometric_weight(&c, &ctx.fetch_surface(q));
            sum += w * at(q);
            weight += w;
        }
    } else {
        for dy in -r..=r {
            for dx in -r..=r {
                let q = p + IVec2::new(dx, dy);
                if !inside(q) {
                    continue;
                }
                let g = if mode == BLUR_BOX {
                    if ctx.fetch_surface(q).depth > 0.0 { 1.0 } else { 0.0 }
                } else {
                    ctx.geometric_weight(&c, &ctx.fetch_surface(q))
                };
                let w = box_weight(dx) * box_weight(dy) * g;
                sum += w * at(q);
                weight += w;
            }
        }
    }
    sum / weight
}

/// Every image the plan produced.
#[derive(Clone, Debug, Default)]
pub struct ReferenceOutput {
    pub occ_line: Vec<f32>,
    pub line_sums: Vec<Vec2>,
    pub ao_raw: Vec<f32>,
    /// The blurred AO (empty when the plan has no blur).
    pub ao_blurred: Vec<f32>,
    /// The accumulated AO and (A, c), when the plan accumulates.
    pub ao_temporal: Vec<f32>,
    pub history: Vec<[f32; 2]>,
    /// The accumulation is the plan's last pass (its output is the plan's).
    temporal_last: bool,
    /// The separable blur's x pass (empty unless the plan runs it).
    pub ao_blur_x: Vec<f32>,
}

impl ReferenceOutput {
    /// The plan's final AO image (blurred where it blurs).
    pub fn ao(&self) -> &[f32] {
        if self.temporal_last {
            &self.ao_temporal
        } else if self.ao_blurred.is_empty() {
            &self.ao_raw
        } else {
            &self.ao_blurred
        }
    }
}

fn per_pixel<T: Send>(width: u32, height: u32, f: impl Fn(IVec2) -> T + Sync) -> Vec<T> {
    let f = &f;
    (0..height as i32).into_par_iter().flat_map_iter(|y| (0..width as i32).map(move |x| f(IVec2::new(x, y)))).collect()
}

fn run_plan_with<E: Estimator>(gbuffer: &GBuffer, plan: &Plan, temporal: (&ReprojectionBlock, Option<&temporal::History>)) -> ReferenceOutput {
    let (w, h) = (gbuffer.width, gbuffer.height);
    let mut out = ReferenceOutput::default();
    for pass in &plan.passes {
        out.temporal_last = pass.kernel == Kernel::Accumulate;
        let ctx = KernelContext { gbuffer, frames: &plan.frames, push: pass.push, floor: plan.floor && pass.kernel.has_floor_twin() };
        match pass.kernel {
            Kernel::Full => out.ao_raw = per_pixel(w, h, |p| full_pixel::<E>(&ctx, p)),
            Kernel::Line => {
                let line = per_pixel(w, h, |p| line_pixel::<E>(&ctx, p));
                let mode = pass.push.mode;
                let values = line.iter().map(|l| l.value).collect();
                if mode & LINE_WRITES_AO != 0 {
                    out.ao_raw = values;
                } else {
                    out.occ_line = values;
                }
                if mode & LINE_WRITES_SUMS != 0 {
                    out.line_sums = line.iter().map(|l| l.sums).collect();
                }
            }
            Kernel::Transport => {
                let (occ_line, line_sums) = (&out.occ_line, &out.line_sums);
                out.ao_raw = per_pixel(w, h, |p| transport_pixel::<E>(&ctx, occ_line, line_sums, p));
            }
            Kernel::Cross => out.ao_raw = per_pixel(w, h, |p| cross_pixel::<E>(&ctx, p)),
            // The levels (and the compact chain) are copies of G-buffer texels (depths), which
            // the CPU reads in place (mip_snap, fetch_tap).
            Kernel::DepthMip | Kernel::TapDepth => {}
            Kernel::Accumulate => {
                let input = if temporal::reads_blurred(pass.push.mode) { &out.ao_blurred } else { &out.ao_raw };
                let (block, history) = temporal;
                out.history = per_pixel(w, h, |p| temporal::accumulate_pixel(&ctx, input, block, history, p));
                out.ao_temporal = out.history.iter().map(|v| v[0]).collect();
                // A blur after the accumulation reads its output where it reads the unblurred
                // AO, as the GPU copies it there.
                if !temporal::reads_blurred(pass.push.mode) {
                    out.ao_raw = out.ao_temporal.clone();
                }
            }
            Kernel::Blur if pass.push.mode == BLUR_X => {
                let raw = &out.ao_raw;
                out.ao_blur_x = per_pixel(w, h, |p| blur_pixel(&ctx, raw, p));
            }
            Kernel::Blur => {
                let input = if pass.push.mode == BLUR_Y { &out.ao_blur_x } else { &out.ao_raw };
                out.ao_blurred = per_pixel(w, h, |p| blur_pixel(&ctx, input, p));
            }
        }
    }
    out
}


/// Runs a plan on the CPU, with its technique's estimator, over a G-buffer the GPU produced (a
/// floor plan with the technique's floor twin).
/// A plan that accumulates starts its history here (the first frame of a sequence).
pub fn run_plan(gbuffer: &GBuffer, plan: &Plan) -> ReferenceOutput {
    let start = ReprojectionBlock::new(glam::Mat4::IDENTITY, None, &plan.params.temporal.unwrap_or_default(), plan.params.radius);
    run_plan_accumulating(gbuffer, plan, &start, None)
}

/// [`run_plan`] with the accumulation's per-frame block and the previous frame's history
/// ([`temporal::Sequence`] carries it from frame to frame).
pub fn run_plan_accumulating(gbuffer: &GBuffer, plan: &Plan, block: &ReprojectionBlock, history: Option<&temporal::History>) -> ReferenceOutput {
    let technique = plan.params.technique;
    if plan.floor {
        with_estimator!(technique, run_floor_plan(gbuffer, plan, (block, history)))
    } else {
        with_estimator!(technique, run_plan_with(gbuffer, plan, (block, history)))
    }
}

fn run_floor_plan<E: Estimator>(gbuffer: &GBuffer, plan: &Plan, temporal: (&ReprojectionBlock, Option<&temporal::History>)) -> ReferenceOutput {
    run_plan_with::<Floor<E>>(gbuffer, plan, temporal)
}
