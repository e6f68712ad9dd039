//! The CPU twins of `glsl/include/estimator_*.glsl`; see those files for the math.

use super::{KernelContext, Surface};
use crate::ao::technique::{EstimatorKind, Technique};
use glam::{IVec2, Vec2, Vec3};

/// A technique's per-tap estimator (the interface of glsl/include/estimator.glsl).
pub trait Estimator {
    type Acc: Copy;
    /// The estimator's shape: its technique's [`Technique::kind`], as the GLSL gets it
    /// (`EST_CENTER_TAP`, `EST_STAR_LAYOUT`, `EST_WEIGHTED_SUMS`).
    const KIND: EstimatorKind;
    /// `est_begin(centre, e)`: a line in screen direction `e` (1/4096 units) starts.
    fn begin(c: &Surface, e: IVec2) -> Self::Acc;
    fn tap(acc: &mut Self::Acc, ctx: &KernelContext, c: &Surface, q: IVec2, tap: &Surface, side: usize);
    fn occlusion(acc: &Self::Acc) -> f32;
    /// A weighted-sum estimator's (num, den) of one tap (`est_tap_sums`); `None` for the others.
    fn tap_sums(_ctx: &KernelContext, _c: &Surface, _q: IVec2, _tap: &Surface) -> Option<Vec2> {
        None
    }
    /// A weighted-sum estimator's accumulated (Σ w num, Σ w den), and adding to it (`acc.sums`).
    fn sums(_acc: &Self::Acc) -> Vec2 {
        Vec2::ZERO
    }
    fn add_sums(_acc: &mut Self::Acc, _sums: Vec2) {}
    /// A horizon estimator's line as (numerator, weight), lines combining as Σ num / Σ weight
    /// (`est_line_sums`); by default the mean of their OCC.
    fn line_sums(acc: &Self::Acc) -> Vec2 {
        Vec2::new(Self::occlusion(acc), 1.0)
    }
    /// The line's occluded directions o (`est_line_occluded`, bent.glsl), for an estimator with
    /// a bent normal (`KIND.bent_normal`); zero for the others.
    fn line_occluded(_acc: &Self::Acc) -> Vec3 {
        Vec3::ZERO
    }
}

/// `hemisphere_chord` of hemisphere_chord.glsl: (λ_enter, λ_exit).
fn hemisphere_chord(ctx: &KernelContext, c: &Surface, q: IVec2) -> Vec2 {
    let ray = ctx.view_ray(q);
    let a = ray.dot(ray);
    let b = ray.dot(c.pos);
    let r = ctx.push.radius;
    let disc = b * b - a * (c.pos.dot(c.pos) - r * r);
    if disc <= 0.0 {
        return Vec2::ZERO;
    }
    let root = disc.sqrt();
    let l0 = (b - root) / a;
    let l1 = (b + root) / a;
    let h0 = (l0 * ray - c.pos).dot(c.normal);
    let h1 = (l1 * ray - c.pos).dot(c.normal);
    if h0 <= 0.0 && h1 <= 0.0 {
        return Vec2::ZERO;
    }
    if h0 >= 0.0 && h1 >= 0.0 {
        return Vec2::new(l0, l1);
    }
    let cut = l0 + (l1 - l0) * (h0 / (h0 - h1));
    if h0 > 0.0 {
        Vec2::new(l0, cut)
    } else {
        Vec2::new(cut, l1)
    }
}

fn range_weight(ctx: &KernelContext, d: f32) -> f32 {
    (5.0 - d * (5.0 / ctx.push.radius)).clamp(0.0, 1.0)
}

/// `Acc` of the weighted-sum estimators: (Σ w num, Σ w den).
#[derive(Clone, Copy, Debug, Default)]
pub struct RatioAcc {
    pub(super) sums: Vec2,
}

/// What Crytek and VO share: the interface around their per-tap (num, den).
macro_rules! weighted_sum_estimator {
    ($ty:ty, $technique:expr) => {
        impl Estimator for $ty {
            type Acc = RatioAcc;
            const KIND: EstimatorKind = $technique.kind();
            fn begin(_c: &Surface, _e: IVec2) -> RatioAcc {
                RatioAcc::default()
            }
            fn tap(acc: &mut RatioAcc, ctx: &KernelContext, c: &Surface, q: IVec2, tap: &Surface, _side: usize) {
                acc.sums += <$ty>::num_den(ctx, c, q, tap);
            }
            fn occlusion(acc: &RatioAcc) -> f32 {
                if acc.sums.y > 0.0 {
                    acc.sums.x / acc.sums.y
                } else {
                    0.0
                }
            }
            fn tap_sums(ctx: &KernelContext, c: &Surface, q: IVec2, tap: &Surface) -> Option<Vec2> {
                Some(<$ty>::num_den(ctx, c, q, tap))
            }
            fn sums(acc: &RatioAcc) -> Vec2 {
                acc.sums
            }
            fn add_sums(acc: &mut RatioAcc, sums: Vec2) {
                acc.sums += sums;
            }
        }
    };
}

pub struct Crytek;
const CRYTEK_EPSILON: f32 = 0.1;

impl Crytek {
    /// `est_tap_sums` of estimator_crytek.glsl.
    fn num_den(ctx: &KernelContext, c: &Surface, q: IVec2, tap: &Surface) -> Vec2 {
        let chord = hemisphere_chord(ctx, c, q);
        let len = chord.y - chord.x;
        if !(len > 0.0) {
            return Vec2::ZERO;
        }
        if tap.is_background() {
            return Vec2::new(0.0, len);
        }
        let sample_depth = 0.5 * (chord.x + chord.y);
        let in_front = ((sample_depth - tap.depth) * (1.0 / (CRYTEK_EPSILON * ctx.push.radius))).clamp(0.0, 1.0);
        Vec2::new(len * in_front * range_weight(ctx, tap.pos.distance(c.pos)), len)
    }
}
weighted_sum_estimator!(Crytek, Technique::Crytek);

pub struct Vo;

impl Vo {
    /// `est_tap_sums` of estimator_vo.glsl.
    fn num_den(ctx: &KernelContext, c: &Surface, q: IVec2, tap: &Surface) -> Vec2 {
        let chord = hemisphere_chord(ctx, c, q);
        let len = chord.y - chord.x;
        if !(len > 0.0) {
            return Vec2::ZERO;
        }
        if tap.is_background() {
            return Vec2::new(0.0, len);
        }
        let occupied = (chord.y - chord.x.max(tap.depth)).max(0.0);
        Vec2::new(occupied * range_weight(ctx, tap.pos.distance(c.pos)), len)
    }
}
weighted_sum_estimator!(Vo, Technique::Vo);

pub struct Hbao;
const HBAO_SIN_BIAS: f32 = 0.1;

#[derive(Clone, Copy, Debug)]
pub struct HorizonAcc {
    sin_horizon: [f32; 2],
    ao: [f32; 2],
}

impl Estimator for Hbao {
    type Acc = HorizonAcc;
    const KIND: EstimatorKind = Technique::Hbao.kind();
    fn begin(_c: &Surface, _e: IVec2) -> HorizonAcc {
        HorizonAcc { sin_horizon: [HBAO_SIN_BIAS; 2], ao: [0.0; 2] }
    }
    fn tap(acc: &mut HorizonAcc, ctx: &KernelContext, c: &Surface, _q: IVec2, tap: &Surface, side: usize) {
        if tap.is_background() {
            return;
        }
        let v = tap.pos - c.pos;
        let r2 = v.dot(v);
        if !(r2 > 0.0) {
            return;
        }
        let r2_rel = r2 * (1.0 / (ctx.push.radius * ctx.push.radius));
        if r2_rel >= 1.0 {
            return;
        }
        let sin_h = v.dot(c.normal) / r2.sqrt();
        let rise = sin_h - acc.sin_horizon[side];
        if rise > 0.0 {
            acc.ao[side] += (1.0 - r2_rel) * rise;
            acc.sin_horizon[side] = sin_h;
        }
    }
    fn occlusion(acc: &HorizonAcc) -> f32 {
        0.5 * (acc.ao[0] + acc.ao[1]) / (1.0 - HBAO_SIN_BIAS)
    }
}

/// `Slice` of slice.glsl: one GTAO slice's geometry, shared by GTAO and VB.
#[derive(Clone, Copy, Debug)]
pub struct Slice {
    projected: f32,
    inv_projected: f32,
    cos_gamma: f32,
    sin_gamma: f32,
    gamma: f32,
    view: Vec3,
    tangent: Vec3,
}

const SLICE_HALF_PI: f32 = 1.57079632679;

/// `gtao_asin` of slice.glsl: Abramowitz & Stegun 4.4.46, the same operations.
pub fn gtao_asin(x: f32) -> f32 {
    let a = x.abs().min(1.0);
    let mut p = -0.0012624911f32;
    for coefficient in [0.0066700901f32, -0.0170881256, 0.0308918810, -0.0501743046, 0.0889789874, -0.2145988016, 1.5707963050] {
        p = p * a + coefficient;
    }
    let r = SLICE_HALF_PI - (1.0 - a).sqrt() * p;
    if x < 0.0 {
        -r
    } else {
        r
    }
}

impl Slice {
    /// `slice_begin` of slice.glsl.
    pub fn new(c: &Surface, e: IVec2) -> Slice {
        let view = (-c.pos).normalize();
        let d = Vec3::new(e.x as f32, -(e.y as f32), 0.0);
        let t = d - view * d.dot(view);
        let t_len = t.length();
        let t = if t_len > 0.0 { t / t_len } else { Vec3::X };
        let a = t.cross(view);
        let n_p = c.normal - a * c.normal.dot(a);
        let projected = n_p.length();
        let inv_projected = if projected > 0.0 { 1.0 / projected } else { 0.0 };
        let sin_gamma = n_p.dot(t) * inv_projected;
        Slice { projected, inv_projected, cos_gamma: n_p.dot(view) * inv_projected, sin_gamma, gamma: gtao_asin(sin_gamma), view, tangent: t }
    }

    /// `slice_bent_side` of slice.glsl: one side's share of the slice's bent normal, from V to
    /// the horizon of elevation sin ε = `sin_e`, side σ = `sigma`.
    fn bent_side(&self, sin_e: f32, sigma: f32) -> Vec3 {
        let cos_e = (1.0 - sin_e * sin_e).max(0.0).sqrt();
        let sg = sigma * self.sin_gamma;
        let cg = self.cos_gamma;
        let sin_a = cg * cos_e + sg * sin_e;
        let cos_a = cg * sin_e - sg * cos_e;
        let sin3 = sin_a * sin_a * sin_a;
        let cos3 = cos_a * cos_a * cos_a;
        let iv = (cg * (1.0 - cos3) + sg * sin3) * (1.0 / 3.0);
        let it = (cg * sin3 + sg * (2.0 - 3.0 * cos_a + cos3)) * (1.0 / 3.0);
        self.view * iv + (sigma * it) * self.tangent
    }

    /// `slice_bent` of slice.glsl: the slice's bent normal b between its two horizons.
    pub fn bent(&self, sin_e: [f32; 2]) -> Vec3 {
        self.projected * (self.bent_side(sin_e[0], 1.0) + self.bent_side(sin_e[1], -1.0))
    }

    /// `slice_open`: â_open = |n_p| (cos γ + γ sin γ).
    pub fn open(&self) -> f32 {
        self.projected * (self.cos_gamma + self.gamma * self.sin_gamma)
    }
}

/// `SLICE_MEAN_DIR` of slice.glsl: jπ/8 on the screen, y down.
const SLICE_MEAN_DIR: [[f32; 2]; 8] = [
    [1.0, 0.0],
    [0.92387953, 0.38268343],
    [0.70710678, 0.70710678],
    [0.38268343, 0.92387953],
    [0.0, 1.0],
    [-0.38268343, 0.92387953],
    [-0.70710678, 0.70710678],
    [-0.92387953, 0.38268343],
];

/// â_open in the slice of the view-space direction `d` (z = 0), as `slice_mean_open` computes it.
fn open_towards(normal: Vec3, view: Vec3, d: Vec3) -> f32 {
    let nv = normal.dot(view);
    let dv = d.dot(view);
    let nt = (normal.dot(d) - nv * dv) / (1.0 - dv * dv).max(1e-30).sqrt();
    let p = (nv * nv + nt * nt).sqrt();
    let gamma = gtao_asin(if p > 0.0 { nt / p } else { 0.0 });
    nv + gamma * nt
}

/// `slice_mean_open` of slice.glsl: D(P), the mean open visibility over 8 screen directions.
pub fn slice_mean_open(normal: Vec3, view: Vec3) -> f32 {
    let sum: f32 = SLICE_MEAN_DIR.iter().map(|d| open_towards(normal, view, Vec3::new(d[0], -d[1], 0.0))).sum();
    sum * (1.0 / SLICE_MEAN_DIR.len() as f32)
}

/// `slice_occlusion` of slice.glsl: a line's OCC, its occluded visibility over D(P).
fn slice_occlusion(line_sums: Vec2, mean_open: f32) -> f32 {
    if mean_open > 0.0 {
        (line_sums.x / mean_open).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// GTAO's and VB's falloff: 1 up to 0.95 R, 0 from R.
fn slice_falloff(ctx: &KernelContext, d: f32) -> f32 {
    ((ctx.push.radius - d) * (1.0 / (0.05 * ctx.push.radius))).clamp(0.0, 1.0)
}

pub struct Gtao;

/// `Acc` of estimator_gtao.glsl.
#[derive(Clone, Copy, Debug)]
pub struct SliceAcc {
    slice: Slice,
    mean_open: f32,
    sin_horizon: [f32; 2],
}

impl Estimator for Gtao {
    type Acc = SliceAcc;
    const KIND: EstimatorKind = Technique::Gtao.kind();
    fn begin(c: &Surface, e: IVec2) -> SliceAcc {
        let slice = Slice::new(c, e);
        SliceAcc { slice, mean_open: slice_mean_open(c.normal, slice.view), sin_horizon: [0.0; 2] }
    }
    fn tap(acc: &mut SliceAcc, ctx: &KernelContext, c: &Surface, _q: IVec2, tap: &Surface, side: usize) {
        let v = tap.pos - c.pos;
        let d = v.length();
        if tap.is_background() || !(d > 0.0) {
            return;
        }
        let sin_e = (v.dot(c.normal) / d.max(1e-30) * acc.slice.inv_projected).min(1.0);
        acc.sin_horizon[side] = acc.sin_horizon[side].max(sin_e * slice_falloff(ctx, d));
    }
    fn line_sums(acc: &SliceAcc) -> Vec2 {
        let sl = &acc.slice;
        let (cg, sg, gamma) = (sl.cos_gamma, sl.sin_gamma, sl.gamma);
        let [s0, s1] = acc.sin_horizon;
        let (c0, c1) = ((1.0 - s0 * s0).max(0.0).sqrt(), (1.0 - s1 * s1).max(0.0).sqrt());
        let (e0, e1) = (gtao_asin(s0), gtao_asin(s1));
        let arc0 = cg * (1.0 - 2.0 * s0 * s0) + sg * (2.0 * s0 * c0);
        let arc1 = cg * (1.0 - 2.0 * s1 * s1) - sg * (2.0 * s1 * c1);
        let visible = sl.projected * 0.25 * (arc0 + arc1 + 2.0 * cg + (4.0 * gamma - 2.0 * e0 + 2.0 * e1) * sg);
        let open = sl.open();
        Vec2::new((open - visible).max(0.0), open)
    }
    fn occlusion(acc: &SliceAcc) -> f32 {
        slice_occlusion(Self::line_sums(acc), acc.mean_open)
    }
    fn line_occluded(acc: &SliceAcc) -> Vec3 {
        acc.slice.bent([0.0; 2]) - acc.slice.bent(acc.sin_horizon)
    }
}

/// Visibility-bitmask AO with GTAO's weights (estimator_vb.glsl): its sector count.
pub const VB_SECTORS: i32 = 32;

pub struct Vb;

/// `Acc` of estimator_vb.glsl.
#[derive(Clone, Copy, Debug)]
pub struct BitmaskAcc {
    slice: Slice,
    mean_open: f32,
    k_top: f32,
    inv_k_open: f32,
    occupied: u32,
    /// per side, the previous tap's own interval and its distance along −V: (u_lo, u_hi, along),
    /// along < 0 where there is none to bridge to
    prev: [[f32; 3]; 2],
}

/// `vb_cumulative` of estimator_vb.glsl: K(θ) at elevation asin(s) above `side`'s tangent.
fn vb_cumulative(sl: &Slice, s: f32, side: usize) -> f32 {
    let sigma = if side == 0 { 1.0 } else { -1.0 };
    let c = (1.0 - s * s).max(0.0).sqrt();
    let theta = sl.gamma + sigma * (SLICE_HALF_PI - gtao_asin(s));
    let f = 0.25 * (sl.cos_gamma * (1.0 - 2.0 * s * s) + sigma * sl.sin_gamma * (2.0 * s * c)) + 0.5 * theta * sl.sin_gamma;
    let f0 = -0.25 * sl.cos_gamma;
    if theta >= 0.0 {
        f - f0
    } else {
        f0 - f
    }
}

/// `VB_NO_PREVIOUS`: no tap to bridge to.
const VB_NO_PREVIOUS: [f32; 3] = [0.0, 0.0, -1.0];

/// `vb_bits_below`: the bits below sector n.
fn vb_bits_below(n: i32) -> u32 {
    if n >= VB_SECTORS {
        u32::MAX
    } else {
        (1u32 << n.max(0)) - 1
    }
}

impl BitmaskAcc {
    /// `vb_share`: the share of the open visibility between side 0's tangent and the direction.
    fn share(&self, s: f32, side: usize) -> f32 {
        (self.k_top - vb_cumulative(&self.slice, s, side)) * self.inv_k_open
    }

    /// `vb_boundary_integral` of estimator_vb.glsl: Φ at the boundary of sector `i`.
    fn boundary_integral(&self, i: i32) -> Vec3 {
        let u = i as f32 * (1.0 / VB_SECTORS as f32);
        let side = if u <= self.share(1.0, 0) { 0 } else { 1 };
        let (mut lo, mut hi) = (0.0f32, 1.0f32);
        for _ in 0..VB_BISECTIONS {
            let mid = 0.5 * (lo + hi);
            let higher = if side == 0 { self.share(mid, 0) < u } else { self.share(mid, 1) > u };
            if higher {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let s = if i == 0 || i == VB_SECTORS { 0.0 } else { 0.5 * (lo + hi) };
        vb_direction_integral(&self.slice, s, if side == 0 { 1.0 } else { -1.0 })
    }
}

/// `VB_BISECTIONS` of estimator_vb.glsl.
const VB_BISECTIONS: usize = 16;

/// `vb_direction_integral` of estimator_vb.glsl: Φ(θ) at elevation sin ε = `s` on side σ.
fn vb_direction_integral(sl: &Slice, s: f32, sigma: f32) -> Vec3 {
    let c = (1.0 - s * s).max(0.0).sqrt();
    let cos_t = sl.cos_gamma * s - sigma * sl.sin_gamma * c;
    let sin_t = sl.sin_gamma * s + sigma * sl.cos_gamma * c;
    let sin3 = sin_t * sin_t * sin_t;
    let cos3 = cos_t * cos_t * cos_t;
    let iv = (sl.cos_gamma * (1.0 - cos3) + sl.sin_gamma * sin3) * (1.0 / 3.0);
    let it = (sl.cos_gamma * sin3 + sl.sin_gamma * (2.0 - 3.0 * cos_t + cos3)) * (1.0 / 3.0);
    (if sin_t < 0.0 { -1.0 } else { 1.0 }) * (sl.view * iv + it * sl.tangent)
}

impl Estimator for Vb {
    type Acc = BitmaskAcc;
    const KIND: EstimatorKind = Technique::Vb.kind();
    fn begin(c: &Surface, e: IVec2) -> BitmaskAcc {
        let slice = Slice::new(c, e);
        let k_top = vb_cumulative(&slice, 0.0, 0);
        let k_open = k_top - vb_cumulative(&slice, 0.0, 1);
        let inv_k_open = if k_open > 0.0 { 1.0 / k_open } else { 0.0 };
        BitmaskAcc { slice, mean_open: slice_mean_open(c.normal, slice.view), k_top, inv_k_open, occupied: 0, prev: [VB_NO_PREVIOUS; 2] }
    }
    fn tap(acc: &mut BitmaskAcc, ctx: &KernelContext, c: &Surface, _q: IVec2, tap: &Surface, side: usize) {
        let front = tap.pos - c.pos;
        let d = front.length();
        if tap.is_background() || !(d > 0.0) {
            acc.prev[side] = VB_NO_PREVIOUS;
            return;
        }
        let back = front - ctx.push.thickness * acc.slice.view;
        let falloff = slice_falloff(ctx, d);
        let sine = |v: Vec3, len: f32| (v.dot(c.normal) / len.max(1e-30) * acc.slice.inv_projected).clamp(0.0, 1.0) * falloff;
        let u_front = acc.share(sine(front, d), side);
        let u_back = acc.share(sine(back, back.length()).min(sine(front, d)), side);
        let own = [u_front.min(u_back), u_front.max(u_back)];
        // the bridge to the previous tap of this side, where both slabs overlap in depth
        let along = -tap.pos.dot(acc.slice.view);
        let [p_lo, p_hi, p_along] = acc.prev[side];
        let whole = falloff >= 1.0;
        let bridged = whole && p_along >= 0.0 && (along - p_along).abs() <= ctx.push.thickness;
        let (u_lo, u_hi) = if bridged { (own[0].min(p_lo), own[1].max(p_hi)) } else { (own[0], own[1]) };
        acc.prev[side] = if whole { [own[0], own[1], along] } else { VB_NO_PREVIOUS };
        let sectors = VB_SECTORS as f32;
        let lo = (sectors * u_lo + 0.5).floor() as i32;
        let hi = (sectors * u_hi + 0.5).floor() as i32;
        acc.occupied |= vb_bits_below(hi) & !vb_bits_below(lo);
    }
    fn line_sums(acc: &BitmaskAcc) -> Vec2 {
        let open = acc.slice.open();
        Vec2::new(open * acc.occupied.count_ones() as f32 * (1.0 / VB_SECTORS as f32), open)
    }
    fn occlusion(acc: &BitmaskAcc) -> f32 {
        slice_occlusion(Self::line_sums(acc), acc.mean_open)
    }
    /// `est_line_occluded` of estimator_vb.glsl: Φ over each run of set sectors.
    fn line_occluded(acc: &BitmaskAcc) -> Vec3 {
        let mut o = Vec3::ZERO;
        let mut m = acc.occupied;
        let mut run = 0;
        while run < VB_SECTORS / 2 && m != 0 {
            let a = m.trailing_zeros() as i32;
            let unset_above = !m & !vb_bits_below(a);
            let b = if unset_above == 0 { VB_SECTORS } else { unset_above.trailing_zeros() as i32 };
            o += acc.boundary_integral(a) - acc.boundary_integral(b);
            m &= !vb_bits_below(b);
            run += 1;
        }
        acc.slice.projected * o
    }
}

/// The floor twin of `E` (glsl/include/estimator_floor.glsl): `E`'s layout, and per tap only its
/// depth and its normal's x summed, OCC = s / (1 + s) with s = 10^-3 (Σ num + Σ den).
pub struct Floor<E>(std::marker::PhantomData<E>);

impl<E: Estimator> Estimator for Floor<E> {
    type Acc = RatioAcc;
    const KIND: EstimatorKind = E::KIND;
    fn begin(_c: &Surface, _e: IVec2) -> RatioAcc {
        RatioAcc::default()
    }
    fn tap(acc: &mut RatioAcc, _ctx: &KernelContext, _c: &Surface, _q: IVec2, tap: &Surface, _side: usize) {
        acc.sums += floor_tap_sums(tap);
    }
    fn occlusion(acc: &RatioAcc) -> f32 {
        let s = 1e-3 * (acc.sums.x + acc.sums.y);
        s / (1.0 + s)
    }
    fn tap_sums(_ctx: &KernelContext, _c: &Surface, _q: IVec2, tap: &Surface) -> Option<Vec2> {
        E::KIND.weighted_sums.then(|| floor_tap_sums(tap))
    }
    fn sums(acc: &RatioAcc) -> Vec2 {
        acc.sums
    }
    fn add_sums(acc: &mut RatioAcc, sums: Vec2) {
        acc.sums += sums;
    }
    fn line_occluded(acc: &RatioAcc) -> Vec3 {
        if E::KIND.bent_normal {
            Vec3::new(0.0, 0.0, 1e-3 * acc.sums.x)
        } else {
            Vec3::ZERO
        }
    }
}

fn floor_tap_sums(tap: &Surface) -> Vec2 {
    Vec2::new(tap.depth, 1.0 + tap.normal.x)
}

/// Calls `$f::<E>($args)` with `E` the CPU twin of `$technique`'s estimator: the one place that
/// maps a technique to its estimator.
macro_rules! with_estimator {
    ($technique:expr, $f:ident($($args:expr),*)) => {
        match $technique {
            crate::Technique::Crytek => $f::<$crate::cpu::Crytek>($($args),*),
            crate::Technique::Vo => $f::<$crate::cpu::Vo>($($args),*),
            crate::Technique::Hbao => $f::<$crate::cpu::Hbao>($($args),*),
            crate::Technique::Gtao => $f::<$crate::cpu::Gtao>($($args),*),
            crate::Technique::Vb => $f::<$crate::cpu::Vb>($($args),*),
        }
    };
}
pub(crate) use with_estimator;

#[cfg(test)]
mod tests {
    use super::{open_towards, slice_mean_open, Estimator, Floor};
    use crate::ao::technique::{EstimatorKind, Technique};
    use glam::Vec3;

    /// D(P), the mean open visibility a GTAO or VB line's OCC is divided by (slice.glsl), from 8
    /// screen directions, against the mean over 4096 (what the star's slices tend to), at normals
    /// facing the camera tilted 0 … 88° from V and at pixels out to 45° off the axis (a 90° field
    /// of view's corners). On the axis D is 1 (the open hemisphere's visibility); off it the
    /// screen's directions are not the slices' uniform angles and D is not 1 — by up to 12 % at
    /// 45°, which is why D is computed, not taken as 1. Measured when written (worst relative
    /// error of the 8 directions, by tilt): 0 at 0°, 1.3e-6 at 30°, 3.8e-5 at 60°, 2.7e-3 at 80°,
    /// 9.1e-3 at 88° (the open visibility has a kink there, where n·V → 0). Bounds: 1.5 × those
    /// (1e-6 at 0°).
    #[test]
    fn the_mean_open_visibility_of_eight_directions_is_the_dense_one() {
        for (tilt_deg, bound) in [(0.0f32, 1e-6f64), (30.0, 2e-6), (60.0, 5.7e-5), (80.0, 4.1e-3), (88.0, 1.4e-2)] {
            let (mut worst, mut off_one) = (0.0f64, 0.0f64);
            for off_axis_deg in [0.0f32, 20.0, 45.0] {
                for azimuth_deg in [0.0f32, 30.0, 75.0] {
                    let (oa, az) = (off_axis_deg.to_radians(), azimuth_deg.to_radians());
                    let view = Vec3::new(oa.sin() * az.cos(), oa.sin() * az.sin(), oa.cos());
                    for turn_deg in [0.0f32, 45.0, 100.0, 200.0] {
                        // the normal tilted from V by `tilt` towards a direction turned by `turn`
                        let (tilt, turn) = (tilt_deg.to_radians(), turn_deg.to_radians());
                        let across = view.any_orthonormal_pair();
                        let normal = (view * tilt.cos() + (across.0 * turn.cos() + across.1 * turn.sin()) * tilt.sin()).normalize();
                        let n = 4096;
                        let dense = (0..n)
                            .map(|j| {
                                let a = std::f64::consts::PI * (j as f64 + 0.5) / n as f64;
                                open_towards(normal, view, Vec3::new(a.cos() as f32, -(a.sin() as f32), 0.0)) as f64
                            })
                            .sum::<f64>()
                            / n as f64;
                        if off_axis_deg == 0.0 {
                            assert!((dense - 1.0).abs() < 1e-4, "on the axis D is 1: {dense} (tilt {tilt_deg}°)");
                        }
                        off_one = off_one.max((dense - 1.0).abs());
                        worst = worst.max(((slice_mean_open(normal, view) as f64 - dense) / dense).abs());
                    }
                }
            }
            eprintln!("normal {tilt_deg}° from V: D from 8 directions within {worst:.1e} (relative) of 4096's; D differs from 1 by up to {off_one:.3}");
            assert!(worst < bound, "tilt {tilt_deg}°: D from 8 directions off by {worst} relative (bound {bound})");
        }
    }

    fn kind_of<E: Estimator>() -> EstimatorKind {
        assert_eq!(Floor::<E>::KIND, E::KIND, "a floor twin keeps its technique's shape");
        E::KIND
    }

    /// The estimator's shape is one fact, build.rs's `TECHNIQUES`: the defines each technique's
    /// kernels are compiled with, `Technique::kind()` and the CPU twin's estimator agree, no
    /// estimator's GLSL states a shape of its own, and no star has weighted sums (ao_full.comp
    /// sums a star's lines with `est_line_sums`).
    #[test]
    fn the_glsl_defines_the_technique_and_the_cpu_twin_share_one_estimator_shape() {
        for technique in Technique::ALL {
            let kind = technique.kind();
            assert_eq!(with_estimator!(technique, kind_of()), kind, "{technique}");
            let defines = crate::shaders::layout::estimator_defines(technique.name()).expect("build.rs's TECHNIQUES names it");
            let flag = |name: &str| defines.iter().find(|(n, _)| *n == name).map(|(_, v)| *v == "1");
            assert_eq!(flag("EST_CENTER_TAP"), Some(kind.center_tap), "{technique}");
            assert_eq!(flag("EST_STAR_LAYOUT"), Some(kind.star_layout), "{technique}");
            assert_eq!(flag("EST_WEIGHTED_SUMS"), Some(kind.weighted_sums), "{technique}");
            assert!(!(kind.star_layout && kind.weighted_sums), "{technique}: a weighted star");
            let file = format!("estimator_{}.glsl", technique.name());
            let source = crate::shaders::glsl_source(&file).expect("the estimator's GLSL");
            for name in ["EST_CENTER_TAP", "EST_STAR_LAYOUT", "EST_WEIGHTED_SUMS"] {
                let states = source.lines().any(|l| !l.trim_start().starts_with("//") && (l.contains(&format!("#define {name}")) || l.contains(&format!("bool {name}"))));
                assert!(!states, "{file} states {name} itself");
            }
        }
    }
}
