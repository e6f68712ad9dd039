//! Each technique's own quantity, integrated densely: the reference that a technique's variants
//! are judged against when the question is how well they estimate what the technique defines,
//! apart from what it defines (which the mesh and depth truths judge, in `crate::cpu::truth`).
//!
//! - Column estimators (Crytek, VO): the estimator's taps over every pixel of the projected
//!   window around P, [-r, r]² with r = R f / z_p (so every column whose chord through the
//!   hemisphere is not empty), one ratio of sums, no rotation, no interleaving, no blur. Where
//!   r exceeds 48 px the window is sampled every ⌈r / 48⌉ pixels (at most 97² taps).
//!   For VO this is the occupied fraction of the hemisphere's volume below the depth buffer;
//!   for Crytek, its mid-chord comparison summed over all those columns.
//! - HBAO, GTAO, VB: 64 half-lines at evenly spaced angles, each marched at every pixel out to r (at
//!   most 64 taps: every ⌈r / 64⌉ px beyond), combined as the estimator combines its lines: for
//!   HBAO its solid-angle horizon integral with its falloff, for GTAO its cosine-weighted
//!   visibility, taken over all directions, for VB the same visibility with its bitmask of slabs
//!   of thickness T (so at T → ∞ GTAO's, up to the sectors' rounding).
//!
//! Taps are clamped to the image like the kernels' (`tap_pixel`), and the estimators are the CPU
//! twins of the kernels', so this is the limit the full form tends to as k grows.

use super::estimators::Estimator;
use super::{per_pixel, with_estimator, GBuffer, KernelContext};
use crate::ao::pattern::{FrameTable, DIR_ONE};
use crate::ao::plan::{AoPush, KernelSpec, Mode};
use crate::ao::technique::TapDepth;
use crate::ao::technique::Technique;
use glam::IVec2;

/// Widest window (in taps per half side) and longest half-line of the dense integration.
const MAX_HALF_TAPS: i32 = 48;
const HALF_LINES: usize = 64;
const MAX_LINE_TAPS: i32 = 64;

/// The technique's own quantity at every pixel of `gbuffer`: AO = 1 − OCC, 1 for background.
/// `thickness` is the bitmask technique's T (the others do not read it).
pub fn dense_reference(gbuffer: &GBuffer, technique: Technique, radius: f32, thickness: f32) -> Vec<f32> {
    let frames = unrotated();
    let ctx = context(gbuffer, &frames, radius, thickness);
    per_pixel(gbuffer.width, gbuffer.height, |p| at_pixel(&ctx, technique, p))
}

/// [`dense_reference`] at one pixel.
pub fn dense_reference_at(gbuffer: &GBuffer, technique: Technique, radius: f32, thickness: f32, pixel: (u32, u32)) -> f32 {
    let frames = unrotated();
    at_pixel(&context(gbuffer, &frames, radius, thickness), technique, IVec2::new(pixel.0 as i32, pixel.1 as i32))
}

/// What a cache calls [`dense_reference`]'s image: the technique, R, and T where it reads one
/// (so that the other techniques' cached references keep their names).
pub fn dense_reference_name(technique: Technique, radius: f32, thickness: f32) -> String {
    if technique.has_thickness() {
        format!("dense {technique} {radius} thickness {thickness}")
    } else {
        format!("dense {technique} {radius}")
    }
}

/// The dense integration needs no frames; the context wants a table all the same.
fn unrotated() -> FrameTable {
    FrameTable { pattern: 1, dir_count: 1, dirs: vec![[DIR_ONE as i32, 0]] }
}

fn context<'a>(gbuffer: &'a GBuffer, frames: &'a FrameTable, radius: f32, thickness: f32) -> KernelContext<'a> {
    let push = AoPush {
        size: [gbuffer.width as i32, gbuffer.height as i32],
        principal: gbuffer.intrinsics.principal,
        inv_focal: 1.0 / gbuffer.intrinsics.focal,
        radius,
        thickness,
        ..AoPush::default()
    };
    // the G-buffer's own taps, the one-cell table above; the estimators read only R from these
    let spec = KernelSpec { mode: Mode::Full, technique: Some(Technique::Crytek), floor: false, half_taps: 0, dir_count: 1, pattern: 1, mip_levels: 0, tap_depth: TapDepth::Gbuffer, deinterleave: false, bent: false };
    KernelContext { gbuffer, frames, spec, push, floor: false }
}

fn at_pixel(ctx: &KernelContext, technique: Technique, p: IVec2) -> f32 {
    with_estimator!(technique, dense_at(ctx, p))
}

/// The dense integral of an estimator: its window (grid estimators) or its star.
fn dense_at<E: Estimator>(ctx: &KernelContext, p: IVec2) -> f32 {
    if E::KIND.star_layout {
        star::<E>(ctx, p)
    } else {
        window::<E>(ctx, p)
    }
}

fn clamp_to_image(ctx: &KernelContext, q: IVec2) -> IVec2 {
    q.clamp(IVec2::ZERO, IVec2::new(ctx.push.size[0], ctx.push.size[1]) - 1)
}

/// The projected radius r = R f / z in pixels.
fn radius_px(ctx: &KernelContext, depth: f32) -> f32 {
    ctx.push.radius / (ctx.push.inv_focal * depth)
}

fn window<E: Estimator>(ctx: &KernelContext, p: IVec2) -> f32 {
    let c = ctx.fetch_surface(p);
    if c.is_background() {
        return 1.0;
    }
    let r = radius_px(ctx, c.depth).min(1e6);
    let stride = (r / MAX_HALF_TAPS as f32).ceil().max(1.0) as i32;
    let n = (r / stride as f32).ceil() as i32;
    let mut acc = E::begin(&c, IVec2::new(DIR_ONE as i32, 0));
    for dy in -n..=n {
        for dx in -n..=n {
            let q = clamp_to_image(ctx, p + IVec2::new(dx, dy) * stride);
            E::tap(&mut acc, ctx, &c, q, &ctx.fetch_surface(q), 0);
        }
    }
    1.0 - E::occlusion(&acc)
}

fn star<E: Estimator>(ctx: &KernelContext, p: IVec2) -> f32 {
    let c = ctx.fetch_surface(p);
    if c.is_background() {
        return 1.0;
    }
    let r = radius_px(ctx, c.depth).min(1e6);
    let taps = (r.ceil() as i32).clamp(1, MAX_LINE_TAPS);
    let step = r / taps as f32;
    let mut sums = glam::Vec2::ZERO;
    // A line is two half-lines (sides 0 and 1 of the estimator); HALF_LINES / 2 lines over π.
    for j in 0..HALF_LINES / 2 {
        let theta = std::f32::consts::PI * j as f32 / (HALF_LINES / 2) as f32;
        let e = glam::Vec2::new(theta.cos(), theta.sin());
        let mut acc = E::begin(&c, IVec2::new((e.x * DIR_ONE as f32).round() as i32, (e.y * DIR_ONE as f32).round() as i32));
        for t in 1..=taps {
            for (side, sign) in [(0, 1.0f32), (1, -1.0)] {
                let offset = e * (sign * step * t as f32);
                let q = clamp_to_image(ctx, p + IVec2::new(offset.x.round() as i32, offset.y.round() as i32));
                E::tap(&mut acc, ctx, &c, q, &ctx.fetch_surface(q), side);
            }
        }
        sums += E::line_sums(&acc);
    }
    1.0 - if sums.y > 0.0 { sums.x / sums.y } else { 0.0 }
}
