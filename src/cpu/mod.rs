//! The CPU side. Here: the twin of every AO kernel of `glsl/`, written again in Rust line for
//! line, with the same G-buffer in, the same frame table and the same plan of passes; the tests
//! check the GPU against it. The tap positions are integer arithmetic on both sides and every
//! estimator is continuous in its inputs, so the two agree to float rounding (see
//! ao_common.glsl), and the shading's ambient term ([`shading`]). Beside it: each technique's own quantity integrated densely ([`dense_reference`]) and
//! the ray-traced truths ([`truth`]), the references the estimates are judged against.

mod dense;
mod estimators;
pub mod reference_cache;
pub mod shading;
pub mod temporal;
pub mod truth;

pub use dense::{dense_reference, dense_reference_at, dense_reference_name};
pub use estimators::{Crytek, Estimator, Floor, Gtao, Hbao, Vb, Vo};
pub(crate) use estimators::with_estimator;

pub use crate::ao::GBuffer;
use crate::ao::pattern::FrameTable;
use crate::ao::layout::{CELL_COS_LIMIT, DEPTH_MIP_LOG_OFFSET, MAX_STEP_PX, STEP_SUBPIXEL, TAP_LAYOUT_PIXEL, TAP_SHIFT};
use crate::ao::plan::{AoPush, BlurStep, KernelSpec, LineOutput, Mode, PassImage, Plan, TransportMode};
use crate::ao::technique::{Downsample, TapDepth, Upsample};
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

// MAX_STEP_PX, STEP_SUBPIXEL, TAP_SHIFT, CELL_COS_LIMIT: build.rs's TAPS table, as the GLSL's.
const MIP_LOG_OFFSET: i32 = DEPTH_MIP_LOG_OFFSET as i32;

/// `tap_step` of ao_common.glsl: a pass's tap step, in quarter pixels, for a centre at linear
/// depth `depth` (world layout: (R f / h) / z, capped; pixel layout: one pixel).
pub fn tap_step(push: &AoPush, depth: f32) -> i32 {
    if push.tap_layout == TAP_LAYOUT_PIXEL {
        return STEP_SUBPIXEL;
    }
    ((push.step_scale / depth).min(MAX_STEP_PX) * STEP_SUBPIXEL as f32) as i32
}

/// What every kernel reads: the G-buffer, the frame table, the pass's specialisation constants
/// and its push constants.
pub struct KernelContext<'a> {
    pub gbuffer: &'a GBuffer,
    pub frames: &'a FrameTable,
    pub spec: KernelSpec,
    pub push: AoPush,
    /// The floor twin's kernels (`ESTIMATOR_FLOOR`): the geometric weight is the tap's depth.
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
        if self.spec.tap_depth == TapDepth::Gbuffer {
            return self.fetch_surface(q);
        }
        let z = self.gbuffer.texels[(q.y * self.push.size[0] + q.x) as usize][3];
        let depth = if self.spec.tap_depth == TapDepth::R16f { half_round(z) } else { z };
        Surface { depth, normal: Vec3::ZERO, pos: depth * self.view_ray(q) }
    }

    fn pattern_cell(&self, p: IVec2) -> usize {
        let m = self.spec.pattern as i32;
        ((p.x & (m - 1)) + m * (p.y & (m - 1))) as usize
    }

    fn frame_dir(&self, p: IVec2, j: i32) -> IVec2 {
        let d = self.frames.dirs[self.pattern_cell(p) * self.spec.dir_count as usize + j as usize];
        IVec2::new(d[0], d[1])
    }

    fn tap_step(&self, depth: f32) -> i32 {
        tap_step(&self.push, depth)
    }

    /// `tap_pixel` of ao_common.glsl: deinterleaved, the nearest pixel of p's own layer.
    fn tap_pixel(&self, p: IVec2, offset_fixed: IVec2) -> IVec2 {
        let half = 1 << (TAP_SHIFT - 1);
        let d = IVec2::new((offset_fixed.x + half) >> TAP_SHIFT, (offset_fixed.y + half) >> TAP_SHIFT);
        if self.spec.deinterleave {
            let m = self.spec.pattern as i32;
            let snap = |v: IVec2| IVec2::new(v.x & !(m - 1), v.y & !(m - 1));
            let d = snap(d + m / 2);
            let phase = IVec2::new(p.x & (m - 1), p.y & (m - 1));
            return (p + d).clamp(phase, phase + snap(self.size() - 1 - phase));
        }
        (p + d).clamp(IVec2::ZERO, self.size() - 1)
    }

    fn line_tap(&self, p: IVec2, s4: i32, e: IVec2, t: i32) -> IVec2 {
        self.tap_pixel(p, e * (t * s4))
    }

    /// `mip_level` of ao_common.glsl: the depth MIP level of a tap `reach4` quarter pixels out.
    fn mip_level(&self, reach4: i32) -> i32 {
        let msb = if reach4 >> 2 == 0 { -1 } else { 31 - (reach4 >> 2).leading_zeros() as i32 };
        (msb - MIP_LOG_OFFSET).clamp(0, self.spec.mip_levels as i32)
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
        if E::KIND.center_tap && !polar {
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

/// `bent_direction` of bent.glsl: B = normalize(n - (3/2) mean(o)) from the lines' mean
/// occluded directions (the shading normal where B vanishes).
fn bent_direction(mean_occluded: Vec3, normal: Vec3) -> Vec3 {
    let b = normal - 1.5 * mean_occluded;
    let len = b.length();
    if len > 1e-20 {
        b / len
    } else {
        normal
    }
}

/// ao_cross.comp at pixel p: the AO, and the bent normal it stores (0 on background).
fn cross_pixel<E: Estimator>(ctx: &KernelContext, p: IVec2) -> (f32, Vec3) {
    let c = ctx.fetch_surface(p);
    if c.is_background() {
        return (1.0, Vec3::ZERO);
    }
    let polar = ctx.spec.mode.walks_polar(E::KIND);
    let ex = ctx.frame_dir(p, 0);
    let s4 = ctx.tap_step(c.depth);
    let h = ctx.spec.half_taps as i32;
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
    (1.0 - occ, bent_direction(0.5 * (E::line_occluded(&x_line) + E::line_occluded(&y_line)), c.normal))
}

/// ao_full.comp at pixel p: the AO, and the bent normal it stores (0 on background).
fn full_pixel<E: Estimator>(ctx: &KernelContext, p: IVec2) -> (f32, Vec3) {
    let c = ctx.fetch_surface(p);
    if c.is_background() {
        return (1.0, Vec3::ZERO);
    }
    let s4 = ctx.tap_step(c.depth);
    let h = ctx.spec.half_taps as i32;
    let mut occluded = Vec3::ZERO;
    let occ = if E::KIND.star_layout {
        let mut sums = Vec2::ZERO;
        for j in 0..ctx.spec.dir_count as i32 {
            let line = ctx.walk_line::<E>(p, &c, ctx.frame_dir(p, j), s4, h, false, |_, _, _, _| {});
            sums += E::line_sums(&line);
            occluded += E::line_occluded(&line);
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
    (1.0 - occ, bent_direction(occluded * (1.0 / ctx.spec.dir_count as f32), c.normal))
}

/// What ao_line.comp writes at one pixel: the value of `BINDING_OCC_LINE` (OCC or the near
/// occupancy) or `BINDING_AO_RAW` (AO), the polar sums of `BINDING_LINE_SUMS`, and the line's
/// occluded directions (`BINDING_BENT_LINE`) and bent normal (`BINDING_BENT_RAW`).
#[derive(Clone, Copy, Default)]
struct LineOut {
    value: f32,
    sums: Vec2,
    bent_line: Vec3,
    bent: Vec3,
}

/// ao_line.comp at pixel p.
fn line_pixel<E: Estimator>(ctx: &KernelContext, output: LineOutput, p: IVec2) -> LineOut {
    let polar = Mode::Line(output).walks_polar(E::KIND);
    let c = ctx.fetch_surface(p);
    let (mut acc, mut near) = (E::begin(&c, IVec2::ZERO), E::begin(&c, IVec2::ZERO));
    if !c.is_background() {
        let e = ctx.frame_dir(p, 0);
        let s4 = ctx.tap_step(c.depth);
        acc = ctx.walk_line::<E>(p, &c, e, s4, ctx.spec.half_taps as i32, polar, |_, _, _, _| {});
        if output == LineOutput::SumsAndNear {
            near = ctx.walk_line::<E>(p, &c, e, s4, 1, false, |_, _, _, _| {});
        }
    }
    let occ = if c.is_background() { 0.0 } else { E::occlusion(&acc) };
    let value = match output {
        LineOutput::Ao => 1.0 - occ,
        LineOutput::SumsAndNear => E::occlusion(&near),
        LineOutput::Occ | LineOutput::Sums => occ,
    };
    let bent_line = if c.is_background() { Vec3::ZERO } else { E::line_occluded(&acc) };
    let bent = if c.is_background() { Vec3::ZERO } else { bent_direction(bent_line, c.normal) };
    LineOut { value, sums: E::sums(&acc), bent_line, bent }
}

/// ao_transport.comp at pixel p, given pass 1's images (`bent_line`, its lines' occluded
/// directions, empty unless it wrote them): the AO, and the bent normal it stores (0 on
/// background).
fn transport_pixel<E: Estimator>(ctx: &KernelContext, mode: TransportMode, occ_line: &[f32], line_sums: &[Vec2], bent_line: &[Vec3], p: IVec2) -> (f32, Vec3) {
    let c = ctx.fetch_surface(p);
    if c.is_background() {
        return (1.0, Vec3::ZERO);
    }
    let bent_at = |q: IVec2| bent_line.get((q.y * ctx.push.size[0] + q.x) as usize).copied().unwrap_or(Vec3::ZERO);
    let mut moved_occluded = Vec3::ZERO;
    let polar = Mode::Transport(mode).walks_polar(E::KIND);
    let width = ctx.push.size[0];
    let at = |q: IVec2| (q.y * width + q.x) as usize;
    let (mut moved, mut moved_weight) = (0.0f32, 0.0f32);
    let ey = perp(ctx.frame_dir(p, 0));
    let h = ctx.spec.half_taps as i32;
    let inv_rows = 1.0 / (h + 1) as f32;
    let acc = ctx.walk_line::<E>(p, &c, ey, ctx.tap_step(c.depth), h, polar, |q, tap, t, tap_sums| {
        if t == 0 {
            return;
        }
        match mode {
            TransportMode::Separable if E::KIND.weighted_sums => {
                if t.abs() >= 2 {
                    let in_cell = ey.dot(ctx.frame_dir(q, 0)).abs() <= CELL_COS_LIMIT;
                    let w = if in_cell { ctx.geometric_weight(&c, tap) } else { 0.0 };
                    moved += t.abs() as f32 * w * (tap_sums.y * occ_line[at(q)] - tap_sums.x);
                }
            }
            TransportMode::Separable => {
                if t.abs() == 1 {
                    let w = ctx.geometric_weight(&c, tap);
                    moved += w * occ_line[at(q)];
                    moved_weight += w;
                    moved_occluded += w * bent_at(q);
                }
            }
            TransportMode::WholeLines => {
                let beta = t as f32 * inv_rows;
                let w = ctx.geometric_weight(&c, tap) * (1.0 - beta * beta);
                moved += w * occ_line[at(q)];
                moved_weight += w;
                moved_occluded += w * bent_at(q);
            }
            TransportMode::Naive | TransportMode::Polar => {}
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
    (1.0 - occ, bent_direction((bent_at(p) + E::line_occluded(&acc) + moved_occluded) / (2.0 + moved_weight), c.normal))
}

/// ao_blur.comp at pixel p: `input` is the image the pass reads (the raw AO, or the x pass's
/// output for [`BlurStep::Y`]), `bent_input` the bent normal it reads (empty without one). The
/// blurred AO, and the bent normal filtered with the same weights, normalised (0 on background).
fn blur_pixel(ctx: &KernelContext, step: BlurStep, input: &[f32], bent_input: &[Vec3], p: IVec2) -> (f32, Vec3) {
    let c = ctx.fetch_surface(p);
    if c.is_background() {
        return (1.0, Vec3::ZERO);
    }
    let mut bent = Vec3::ZERO;
    let r = ctx.spec.pattern as i32 / 2;
    let even = ctx.spec.pattern % 2 == 0;
    let box_weight = |o: i32| if even && o.abs() == r && r > 0 { 0.5 } else { 1.0 };
    let size = ctx.size();
    let inside = |q: IVec2| q.x >= 0 && q.y >= 0 && q.x < size.x && q.y < size.y;
    let at = |q: IVec2| input[(q.y * size.x + q.x) as usize];
    let bent_at = |q: IVec2| bent_input.get((q.y * size.x + q.x) as usize).copied().unwrap_or(Vec3::ZERO);
    let (mut sum, mut weight) = (0.0f32, 0.0f32);
    if let BlurStep::X | BlurStep::Y = step {
        let axis = if step == BlurStep::X { IVec2::X } else { IVec2::Y };
        for o in -r..=r {
            let q = p + axis * o;
            if !inside(q) {
                continue;
            }
            let w = box_weight(o) * ctx.geometric_weight(&c, &ctx.fetch_surface(q));
            sum += w * at(q);
            weight += w;
            bent += w * bent_at(q);
        }
    } else {
        for dy in -r..=r {
            for dx in -r..=r {
                let q = p + IVec2::new(dx, dy);
                if !inside(q) {
                    continue;
                }
                let g = if step == BlurStep::Box {
                    if ctx.fetch_surface(q).depth > 0.0 { 1.0 } else { 0.0 }
                } else {
                    ctx.geometric_weight(&c, &ctx.fetch_surface(q))
                };
                let w = box_weight(dx) * box_weight(dy) * g;
                sum += w * at(q);
                weight += w;
                bent += w * bent_at(q);
            }
        }
    }
    let len = bent.length();
    (sum / weight, if len > 1e-20 { bent / len } else { c.normal })
}

/// ao_downsample.comp over the whole image: the half-size G-buffer, each texel one G-buffer
/// texel of its 2 × 2 block by `rule`, with the half-size intrinsics (focal length and principal
/// point halved).
pub fn downsample(gbuffer: &GBuffer, rule: Downsample) -> GBuffer {
    let (w, h) = (gbuffer.width.div_ceil(2), gbuffer.height.div_ceil(2));
    let last = IVec2::new(gbuffer.width as i32 - 1, gbuffer.height as i32 - 1);
    let at = |q: IVec2| gbuffer.texels[(q.y * gbuffer.width as i32 + q.x) as usize];
    let texels = per_pixel(w, h, |x| {
        let nearest = rule == Downsample::Nearest || (rule == Downsample::Checker && (x.x + x.y) & 1 == 0);
        let mut picked = at((2 * x).min(last));
        let mut found = picked[3] > 0.0;
        for i in 1..4 {
            let g = at((2 * x + IVec2::new(i & 1, i >> 1)).min(last));
            if !(g[3] > 0.0) {
                continue;
            }
            if !found || (if nearest { g[3] < picked[3] } else { g[3] > picked[3] }) {
                picked = g;
            }
            found = true;
        }
        picked
    });
    let intrinsics = crate::ao::Intrinsics { focal: gbuffer.intrinsics.focal * 0.5, principal: gbuffer.intrinsics.principal.map(|c| c * 0.5) };
    GBuffer { width: w, height: h, intrinsics, texels }
}

/// ao_upsample.comp at full-size pixel p: `ctx` is the upsample pass's (the full-size G-buffer
/// and push block), `half` the half-size G-buffer and `input` the half-size AO.
fn upsample_pixel(ctx: &KernelContext, half: &GBuffer, input: &[f32], filter: Upsample, p: IVec2) -> f32 {
    let c = ctx.fetch_surface(p);
    if c.is_background() {
        return 1.0;
    }
    let half_size: IVec2 = (ctx.size() + 1) >> 1;
    let b: IVec2 = (p - 1) >> 1;
    let f = Vec2::new(if p.x & 1 == 1 { 0.25 } else { 0.75 }, if p.y & 1 == 1 { 0.25 } else { 0.75 });
    let (principal, inv_focal) = (Vec2::from(ctx.push.principal) * 0.5, ctx.push.inv_focal * 2.0);
    let fetch_half = |q: IVec2| {
        let g = half.texels[(q.y * half_size.x + q.x) as usize];
        let r = (Vec2::new(q.x as f32 + 0.5, q.y as f32 + 0.5) - principal) * inv_focal;
        Surface { depth: g[3], normal: Vec3::new(g[0], g[1], g[2]), pos: g[3] * Vec3::new(r.x, -r.y, -1.0) }
    };
    let (mut sum, mut weight) = (0.0f32, 0.0f32);
    let (mut nearest_ao, mut nearest_dz) = (1.0f32, 3.0e38f32);
    for j in 0..2 {
        for i in 0..2 {
            let q = (b + IVec2::new(i, j)).clamp(IVec2::ZERO, half_size - 1);
            let mut beta = (if i == 1 { f.x } else { 1.0 - f.x }) * (if j == 1 { f.y } else { 1.0 - f.y });
            let ao = input[(q.y * half_size.x + q.x) as usize];
            if filter == Upsample::Joint {
                let s = fetch_half(q);
                beta *= ctx.geometric_weight(&c, &s);
                let dz = (s.depth - c.depth).abs();
                if !s.is_background() && dz < nearest_dz {
                    nearest_dz = dz;
                    nearest_ao = ao;
                }
            }
            sum += beta * ao;
            weight += beta;
        }
    }
    if weight > 0.0 {
        sum / weight
    } else {
        nearest_ao
    }
}

/// ao_upsample.comp over the whole image, outside a plan: `half_ao` (of `half`'s size, the
/// G-buffer [`downsample`] made from `gbuffer`) to `gbuffer`'s size, the joint weights' σR
/// from `radius` and `weight_sigma` as a plan's. Sizes that do not fit together are an error.
pub fn upsample(gbuffer: &GBuffer, half: &GBuffer, half_ao: &[f32], filter: Upsample, radius: f32, weight_sigma: f32) -> crate::Result<Vec<f32>> {
    let half_size = (gbuffer.width.div_ceil(2), gbuffer.height.div_ceil(2));
    if (half.width, half.height) != half_size || half.texels.len() != half_ao.len() || half_ao.len() != (half_size.0 * half_size.1) as usize {
        return Err(crate::Error::InvalidParameter(format!(
            "upsample: a {}×{} G-buffer needs a {}×{} half-size G-buffer and AO, given {}×{} and {} values",
            gbuffer.width, gbuffer.height, half_size.0, half_size.1, half.width, half.height, half_ao.len()
        )));
    }
    let params = crate::ao::technique::AoParams { radius, weight_sigma, ..Default::default() };
    let frames = FrameTable::new(&params);
    let push = AoPush {
        size: [gbuffer.width as i32, gbuffer.height as i32],
        principal: gbuffer.intrinsics.principal,
        inv_focal: 1.0 / gbuffer.intrinsics.focal,
        radius,
        weight_sigma,
        ..AoPush::default()
    };
    let spec = KernelSpec { mode: Mode::Upsample { blurred_input: false, filter }, technique: None, floor: false, half_taps: 0, dir_count: 0, pattern: 0, mip_levels: 0, tap_depth: TapDepth::Gbuffer, deinterleave: false, bent: false };
    let ctx = KernelContext { gbuffer, frames: &frames, spec, push, floor: false };
    Ok(per_pixel(gbuffer.width, gbuffer.height, |p| upsample_pixel(&ctx, half, half_ao, filter, p)))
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
    /// The separable blur's x pass (empty unless the plan runs it).
    pub ao_blur_x: Vec<f32>,
    /// At half resolution: the half-size G-buffer the AO ran on, and the upsampled AO.
    pub gbuffer_half: Option<GBuffer>,
    pub ao_upsampled: Vec<f32>,
    /// The bent normal's images, where the plan computes it (`AoParams::bent_normals`): pass
    /// 1's line vectors, the unblurred and the blurred bent normal (the floats the GPU's rgba16f
    /// images hold rounded), the separable blur's x pass.
    pub bent_line: Vec<Vec3>,
    pub bent_raw: Vec<Vec3>,
    pub bent_blurred: Vec<Vec3>,
    pub bent_blur_x: Vec<Vec3>,
    /// The image that holds the plan's final AO ([`Plan::output`]).
    output: PassImage,
    /// And its bent normal ([`Plan::bent_output`]).
    bent_output: Option<PassImage>,
}

impl ReferenceOutput {
    /// The plan's final AO image (blurred where it blurs).
    pub fn ao(&self) -> &[f32] {
        self.image(self.output)
    }

    /// The plan's final bent normal (blurred where it blurs), when it computes one.
    pub fn bent(&self) -> Option<&[Vec3]> {
        Some(self.bent_image(self.bent_output?))
    }

    /// One of the bent normal's images by its name; the others give none.
    pub fn bent_image(&self, image: PassImage) -> &[Vec3] {
        match image {
            PassImage::BentLine => &self.bent_line,
            PassImage::BentRaw => &self.bent_raw,
            PassImage::Bent => &self.bent_blurred,
            PassImage::BentBlurX => &self.bent_blur_x,
            _ => &[],
        }
    }

    /// One of the AO images (one value a pixel) by the name the passes declare it with; the
    /// others (the sums, the history, the prefilters' copies) have no such image and give none.
    pub fn image(&self, image: PassImage) -> &[f32] {
        match image {
            PassImage::OccLine => &self.occ_line,
            PassImage::AoRaw => &self.ao_raw,
            PassImage::Ao => &self.ao_blurred,
            PassImage::AoBlurX => &self.ao_blur_x,
            PassImage::AoTemporal => &self.ao_temporal,
            PassImage::AoUpsampled => &self.ao_upsampled,
            PassImage::LineSums | PassImage::DepthMip | PassImage::History | PassImage::PrevGbuffer | PassImage::TapDepth | PassImage::HalfGbuffer => &[],
            PassImage::BentLine | PassImage::BentRaw | PassImage::Bent | PassImage::BentBlurX => &[],
        }
    }

    fn image_mut(&mut self, image: PassImage) -> &mut Vec<f32> {
        match image {
            PassImage::OccLine => &mut self.occ_line,
            PassImage::Ao => &mut self.ao_blurred,
            PassImage::AoBlurX => &mut self.ao_blur_x,
            PassImage::AoTemporal => &mut self.ao_temporal,
            PassImage::AoUpsampled => &mut self.ao_upsampled,
            // (only the one-value images are routed here)
            _ => &mut self.ao_raw,
        }
    }
}

fn per_pixel<T: Send>(width: u32, height: u32, f: impl Fn(IVec2) -> T + Sync) -> Vec<T> {
    let f = &f;
    (0..height as i32).into_par_iter().flat_map_iter(|y| (0..width as i32).map(move |x| f(IVec2::new(x, y)))).collect()
}

/// Runs each pass's twin, reading the images the pass declares it reads and storing into those
/// it declares it writes ([`crate::ao::plan::Pass::reads`], [`crate::ao::plan::Pass::writes`]).
fn run_plan_with<E: Estimator>(full_gbuffer: &GBuffer, plan: &Plan, temporal: (&ReprojectionBlock, Option<&temporal::History>)) -> ReferenceOutput {
    let mut out = ReferenceOutput { output: plan.output(), bent_output: plan.bent_output(), ..ReferenceOutput::default() };
    for pass in &plan.passes {
        // each pass over the image it writes; those that read the half-size G-buffer read it
        // where they read their G-buffer, but the upsample, which reads both
        let (w, h) = (pass.push.size[0] as u32, pass.push.size[1] as u32);
        let half = out.gbuffer_half.as_ref().filter(|_| pass.reads().contains(&PassImage::HalfGbuffer) && pass.kernel() != crate::ao::plan::Kernel::Upsample);
        let gbuffer = half.unwrap_or(full_gbuffer);
        let ctx = KernelContext { gbuffer, frames: &plan.frames, spec: pass.spec, push: pass.push, floor: pass.spec.floor };
        // the one-value image the pass reads first, if any
        let input = pass.reads().first().copied();
        // (value, bent normal) a pixel; the bent normal is stored where the pass writes one
        let values: Vec<(f32, Vec3)> = match pass.spec.mode {
            Mode::Full => per_pixel(w, h, |p| full_pixel::<E>(&ctx, p)),
            Mode::Line(output) => {
                let line = per_pixel(w, h, |p| line_pixel::<E>(&ctx, output, p));
                if pass.writes().contains(&PassImage::LineSums) {
                    out.line_sums = line.iter().map(|l| l.sums).collect();
                }
                if pass.writes().contains(&PassImage::BentLine) {
                    out.bent_line = line.iter().map(|l| l.bent_line).collect();
                }
                line.iter().map(|l| (l.value, l.bent)).collect()
            }
            Mode::Transport(mode) => {
                let (occ_line, line_sums, bent_line) = (&out.occ_line, &out.line_sums, &out.bent_line);
                per_pixel(w, h, |p| transport_pixel::<E>(&ctx, mode, occ_line, line_sums, bent_line, p))
            }
            Mode::Cross(_) => per_pixel(w, h, |p| cross_pixel::<E>(&ctx, p)),
            // The levels (and the compact chain) are copies of G-buffer texels (depths), which
            // the CPU reads in place (mip_snap, fetch_tap).
            Mode::DepthMip { .. } | Mode::TapDepth { .. } => continue,
            Mode::Accumulate { .. } => {
                let from = input.unwrap_or(PassImage::AoRaw);
                let (block, history) = temporal;
                out.history = per_pixel(w, h, |p| temporal::accumulate_pixel(&ctx, out.image(from), block, history, p));
                out.ao_temporal = out.history.iter().map(|v| v[0]).collect();
                // A blur after the accumulation reads its output where it reads the unblurred
                // AO, as the GPU copies it there.
                if from == PassImage::AoRaw {
                    out.ao_raw = out.ao_temporal.clone();
                }
                continue;
            }
            Mode::Blur(step) => {
                let from = out.image(input.unwrap_or(PassImage::AoRaw));
                let bent_from = pass.reads().iter().find_map(|&i| Some(out.bent_image(i)).filter(|b| !b.is_empty())).unwrap_or(&[]);
                per_pixel(w, h, |p| blur_pixel(&ctx, step, from, bent_from, p))
            }
            Mode::Downsample(rule) => {
                out.gbuffer_half = Some(downsample(full_gbuffer, rule));
                continue;
            }
            Mode::Upsample { filter, .. } => {
                let half = out.gbuffer_half.as_ref().expect("a plan's upsample follows its downsample");
                let from = out.image(input.unwrap_or(PassImage::AoRaw));
                per_pixel(w, h, |p| (upsample_pixel(&ctx, half, from, filter, p), Vec3::ZERO))
            }
        };
        // the pass's bent normal, where it writes one: the float value, which the GPU's rgba16f
        // image holds rounded by the device's own conversion (Vulkan lets it round to nearest or
        // towards zero), so the twin does not round it
        for (image, slot) in [(PassImage::BentRaw, &mut out.bent_raw), (PassImage::Bent, &mut out.bent_blurred), (PassImage::BentBlurX, &mut out.bent_blur_x)] {
            if pass.writes().contains(&image) {
                *slot = values.iter().map(|&(_, b)| b).collect();
            }
        }
        // the pass's one-value image: the first it writes that is not its sums
        let vector_images = [PassImage::LineSums, PassImage::BentLine, PassImage::BentRaw, PassImage::Bent, PassImage::BentBlurX];
        if let Some(&target) = pass.writes().iter().find(|m| !vector_images.contains(m)) {
            *out.image_mut(target) = values.into_iter().map(|(v, _)| v).collect();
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

#[cfg(test)]
mod tests {
    use super::{run_plan, GBuffer};
    use crate::ao::plan::{PassImage, Plan};
    use crate::ao::technique::{AoParams, BlurKind, Technique, Variant};
    use crate::ao::temporal::{BlurOrder, Temporal};
    use crate::ao::Intrinsics;

    /// A plane facing the camera at z = 4, its left columns background.
    fn plane(width: u32, height: u32) -> GBuffer {
        let texels = (0..width * height).map(|i| if i % width < 3 { [0.0; 4] } else { [0.0, 0.0, 1.0, 4.0] }).collect();
        GBuffer { width, height, intrinsics: Intrinsics { focal: 20.0, principal: [width as f32 / 2.0, height as f32 / 2.0] }, texels }
    }

    /// The twin stores each pass's values into the images the pass declares it writes, and
    /// nowhere else: an image is filled exactly when a pass of the plan writes it, and the plan's
    /// output is the image its last pass declares.
    #[test]
    fn the_twin_routes_each_pass_to_the_images_it_declares() {
        let (w, h) = (16, 12);
        let gbuffer = plane(w, h);
        let temporal = |blur| Temporal { blur, ..Temporal::default() };
        let mut cases = Vec::new();
        for technique in [Technique::Crytek, Technique::Hbao] {
            for variant in Variant::all_for(technique) {
                for two_pass_cross in [false, true] {
                    cases.push(AoParams { technique, variant, two_pass_cross, blur_kind: BlurKind::Separable, ..AoParams::default() });
                }
            }
        }
        cases.push(AoParams { temporal: Some(temporal(BlurOrder::After)), ..AoParams::default() });
        cases.push(AoParams { temporal: Some(temporal(BlurOrder::Before)), ..AoParams::default() });
        cases.push(AoParams { temporal: Some(temporal(BlurOrder::After)), blur: false, ..AoParams::default() });
        for params in cases {
            let plan = Plan::new(&params, gbuffer.intrinsics, w, h);
            let out = run_plan(&gbuffer, &plan);
            let written = |image: PassImage| plan.passes.iter().any(|p| p.writes().contains(&image));
            let what = format!("{} {} two-pass {} temporal {:?}", params.technique, params.variant, params.two_pass_cross, params.temporal.map(|t| t.blur));
            for image in [PassImage::OccLine, PassImage::Ao, PassImage::AoBlurX, PassImage::AoTemporal] {
                assert_eq!(!out.image(image).is_empty(), written(image), "{what}: {image:?}");
            }
            assert_eq!(!out.line_sums.is_empty(), written(PassImage::LineSums), "{what}: sums");
            assert_eq!(!out.history.is_empty(), written(PassImage::History), "{what}: history");
            assert_eq!(out.ao().len(), (w * h) as usize, "{what}");
            assert_eq!(out.ao(), out.image(plan.output()), "{what}");
        }
    }

    /// A plane through (0, 0, -4) with unit normal `n` (facing the camera), ray-cast at the
    /// pixel centres: its depth at each pixel in closed form.
    fn tilted_plane(width: u32, height: u32, n: glam::Vec3) -> GBuffer {
        let intrinsics = Intrinsics { focal: 20.0, principal: [width as f32 / 2.0, height as f32 / 2.0] };
        let p0 = glam::Vec3::new(0.0, 0.0, -4.0);
        let texels = (0..width * height)
            .map(|i| {
                let d = glam::Vec3::new(((i % width) as f32 + 0.5 - intrinsics.principal[0]) / intrinsics.focal, -(((i / width) as f32 + 0.5 - intrinsics.principal[1]) / intrinsics.focal), -1.0);
                let t = n.dot(p0) / n.dot(d);
                if t > 0.0 { [n.x, n.y, n.z, t] } else { [0.0; 4] }
            })
            .collect();
        GBuffer { width, height, intrinsics, texels }
    }

    /// The bent normal's maths on an open plane, before its half-float store: every line of
    /// every variant (the star, the crosses, one line, pass 1's line vector through the
    /// transports) gives the normal, within 1e-4, face-on and tilted up to 80° from
    /// the view axis. (The GPU's image, rounded to half floats: tests/bent.rs.) Beside it, what
    /// XeGTAO's form (the slices' own open bent vectors summed, normalised) gives on an open
    /// plane where the slices are not spread evenly around V: one slice on the 40° plane at the
    /// image's centre, and the star of 9 screen directions at a pixel 25° off the axis on a plane
    /// facing the camera (bent.glsl says why it is not used).
    #[test]
    fn an_open_planes_bent_normal_is_its_normal_before_the_store() {
        use super::{cross_pixel, full_pixel, line_pixel, transport_pixel, Gtao, KernelContext};
        use crate::ao::plan::{LineOutput, Mode};
        use glam::{IVec2, Vec3};
        let (w, h) = (24, 20);
        let mut worst = 0.0f32;
        let mut single_slice = 0.0f32;
        for (case, (tilt, turn)) in [(0.0f32, 0.0f32), (40.0, 30.0), (70.0, 100.0), (80.0, 200.0)].into_iter().enumerate() {
            let (tilt, turn) = (tilt.to_radians(), turn.to_radians());
            let n = Vec3::new(tilt.sin() * turn.cos(), tilt.sin() * turn.sin(), tilt.cos());
            let gbuffer = tilted_plane(w, h, n);
            if case == 1 {
                // XeGTAO's form, one open slice at the image's centre
                let c = super::Surface { pos: Vec3::new(0.0, 0.0, -4.0), normal: n, depth: 4.0 };
                for turn_deg in (0..180).step_by(15) {
                    let a = (turn_deg as f32).to_radians();
                    let e = IVec2::new((4096.0 * a.cos()) as i32, (4096.0 * a.sin()) as i32);
                    let b = super::estimators::Slice::new(&c, e).bent([0.0; 2]);
                    single_slice = single_slice.max(b.normalize().dot(n).clamp(-1.0, 1.0).acos().to_degrees());
                }
            }
            for variant in Variant::all_for(Technique::Gtao) {
                let params = AoParams { technique: Technique::Gtao, variant, size: 7, radius: 0.5, bent_normals: true, tap_depth: crate::TapDepth::Gbuffer, ..AoParams::default() };
                let plan = Plan::new(&params, gbuffer.intrinsics, w, h);
                let mut bent_line = Vec::new();
                for pass in &plan.passes {
                    let ctx = KernelContext { gbuffer: &gbuffer, frames: &plan.frames, spec: pass.spec, push: pass.push, floor: false };
                    for y in 2..h as i32 - 2 {
                        for x in 3..w as i32 - 3 {
                            let p = IVec2::new(x, y);
                            let i = (y as u32 * w + x as u32) as usize;
                            if gbuffer.texels[i][3] == 0.0 {
                                continue;
                            }
                            let bent = match pass.spec.mode {
                                Mode::Full => full_pixel::<Gtao>(&ctx, p).1,
                                Mode::Cross(_) => cross_pixel::<Gtao>(&ctx, p).1,
                                Mode::Line(output) => {
                                    let line = line_pixel::<Gtao>(&ctx, output, p);
                                    if output == LineOutput::Ao { line.bent } else { super::bent_direction(line.bent_line, n) }
                                }
                                Mode::Transport(mode) => {
                                    if bent_line.is_empty() {
                                        bent_line = (0..w * h).map(|j| line_pixel::<Gtao>(&ctx, LineOutput::Occ, IVec2::new((j % w) as i32, (j / w) as i32)).bent_line).collect();
                                    }
                                    transport_pixel::<Gtao>(&ctx, mode, &vec![0.0; (w * h) as usize], &[], &bent_line, p).1
                                }
                                // (the blur of an open plane's bent normals, all n, is n whatever its weights:
                                // tests/bent.rs checks the blur against the GPU)
                                _ => continue,
                            };
                            let off = (bent - n).abs().max_element();
                            worst = worst.max(off);
                            assert!(off < 1e-4, "{variant} {:?} at {p}: bent {bent} against n {n}", pass.spec.mode);
                        }
                    }
                }
            }
        }
        // XeGTAO's form, the star of 9 screen directions at a pixel 25° off the axis, face-on
        let off_axis = Vec3::new(25f32.to_radians().tan(), 0.0, -1.0) * 4.0;
        let c = super::Surface { pos: off_axis, normal: Vec3::Z, depth: 4.0 };
        let star: Vec3 = (0..9)
            .map(|j| {
                let a = std::f32::consts::PI * j as f32 / 9.0;
                super::estimators::Slice::new(&c, IVec2::new((4096.0 * a.cos()) as i32, (4096.0 * a.sin()) as i32)).bent([0.0; 2])
            })
            .sum();
        let star_off = star.normalize().dot(Vec3::Z).clamp(-1.0, 1.0).acos().to_degrees();
        eprintln!("open plane: the bent normal's maths at most {worst:.2e} off the normal; XeGTAO's form: one slice on the 40° plane up to {single_slice:.2}° off n, the star 25° off the axis {star_off:.2}°");
        assert!(single_slice > 0.5 && star_off > 0.5, "XeGTAO's form leans off n where the slices are uneven: {single_slice}°, {star_off}°");
    }
}
