//! Where a moving camera's accumulation error comes from (`sepao temporal --sources`): the
//! error of an accumulated frame taken apart, per pixel, into
//!
//! - **lag**: screen-space AO depends on the view, so a history seen d frames ago is another
//!   image. Measured on converged `full` F_k at every camera k of the path: the RMSE between
//!   F_n and F_{n−d} reprojected once to camera n (Catmull-Rom, and bilinear beside it), over the
//!   pixels whose history the rejection keeps;
//! - **resampling**: each reprojection filters the history, and the filtering compounds. A still
//!   camera's converged `full` F is accumulated against itself with its history read half a pixel
//!   off and back each frame (two reads, the content where it was): the error against F after
//!   n frames is the resampling's alone;
//! - **rejection**: for each pair of frames along the path, the covered pixels whose surface the
//!   previous camera saw (the mesh knows: the ray from the previous eye to the point meets no
//!   other triangle) and that lost their history anyway (false rejections, by the test the
//!   heaviest texel failed), and those it could not see that kept one (a ghost, or the same
//!   surface read beside an occluder's edge);
//! - **their shares**: the accumulation run on the F_k themselves (no variance: what is left is
//!   lag, resampling and rejection), once as the kernel runs it (a read per frame, compounding)
//!   and once with each F_k reprojected straight to camera n with the same weights (lag alone,
//!   one read each); the resampling's share is the difference of the squares, the rejection's the
//!   part of the squared error on pixels whose history restarted.
//!
//! Everything here runs on the CPU twin's reads (`cpu::temporal`), on images the GPU rendered.

use super::{converge, CameraPath, TemporalOptions};
use crate::ao::temporal::{Accumulator, HistoryFilter, Rejection, ReprojectionBlock, Temporal};
use crate::ao::technique::{AoParams, Technique, Variant};
use crate::ao::GBuffer;
use crate::cpu::temporal::{bilinear_verdicts, reproject, reprojected_history, reprojected_history_shifted, surface_at, History, Verdict};
use crate::cpu::truth::view_space_bvh;
use crate::error::{Error, Result};
use crate::eval::metrics::rmse;
use crate::experiments::report::MarkdownTable;
use crate::gpu::Frame;
use crate::progress::Progress;
use crate::scene::{Camera, Scene};
use crate::vk::Device;
use glam::{IVec2, Vec2, Vec3A};
use obvhs::ray::Ray;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::sync::Arc;

/// Lag at one distance d.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct LagRow {
    pub frames_apart: u32,
    /// RMSE between F_n and F_{n−d} reprojected to n, Catmull-Rom and bilinear.
    pub rmse_catmull_rom: f64,
    pub rmse_bilinear: f64,
    /// The covered pixels of frame n whose history the rejection keeps, as a fraction.
    pub kept_fraction: f64,
    /// The Catmull-Rom RMSE within [`EDGE_REACH`] px of a depth discontinuity of frame n
    /// (`GBuffer::edge_mask`) and off them, and the edge pixels' part of its square.
    pub rmse_at_edges: f64,
    pub rmse_off_edges: f64,
    pub edge_share: f64,
}

/// How near a depth discontinuity a pixel counts as at an edge for the lag's split, px.
pub const EDGE_REACH: u32 = 2;

/// The resampling alone, after some frames.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ResamplingRow {
    pub filter: HistoryFilter,
    pub history: u32,
    pub frames: u32,
    pub rmse: f64,
}

/// The rejection along the path, over every pair of consecutive frames.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RejectionRow {
    pub rejection: Rejection,
    /// Covered pixels of the later frames whose surface the earlier camera saw, summed over the
    /// pairs.
    pub visible_pixels: u64,
    /// Of those, the share that lost their history, and why (the share of each reason among
    /// them: the first failing test of the nearest weighted texel).
    pub false_rejection: f64,
    pub because_plane: f64,
    pub because_normal: f64,
    pub because_background_or_outside: f64,
    /// Covered pixels the earlier camera could not see.
    pub hidden_pixels: u64,
    /// Of those, the share that kept a history anyway: a texel within the 2 × 2 passed the tests
    /// (a ghost where it showed another surface; the same surface a pixel from an occluder's
    /// edge passes too, and the G-buffer cannot tell the two apart).
    pub false_acceptance: f64,
}

/// The accumulation of the noise-free F_k: how its error splits.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ShareRow {
    pub filter: HistoryFilter,
    pub history: u32,
    /// RMSE against F_n after the path, as the kernel accumulates (lag + resampling + rejection).
    pub rmse_accumulated: f64,
    /// The same weights, each F_k reprojected straight to n (lag alone).
    pub rmse_lag: f64,
    /// Shares of the accumulated error's square.
    pub lag_share: f64,
    pub resampling_share: f64,
    /// The part of the squared error on pixels whose history restarted on the way, and their
    /// share of the covered pixels.
    pub restarted_share: f64,
    pub restarted_pixels: f64,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SourcesReport {
    pub device: String,
    pub scene: String,
    pub width: u32,
    pub height: u32,
    pub radius: f32,
    pub path: CameraPath,
    pub technique: Technique,
    pub size: u32,
    /// Frames along the path (n − 1 is the last camera).
    pub frames: u32,
    pub lag: Vec<LagRow>,
    /// The same measure between the first camera and that camera moved sideways by half a pixel
    /// (at the target's distance; the view's direction unchanged): what a sub-pixel move alone
    /// changes in converged `full`, with no turn of the view.
    pub half_pixel_shift: LagRow,
    pub resampling: Vec<ResamplingRow>,
    pub rejection: Vec<RejectionRow>,
    pub shares: Vec<ShareRow>,
    /// |F_n − F_(n−1) reprojected| per pixel (0 where the history is rejected or background),
    /// for lag_d1.png.
    #[serde(skip)]
    pub lag_d1: Vec<f32>,
}

/// One camera of the path: converged `full`, its G-buffer and camera.
struct Still {
    full: Vec<f32>,
    gbuffer: GBuffer,
    camera: Camera,
}

/// `metrics::rmse` over the pixels `mask` takes, with their count (NaN over none).
fn rmse_where(a: &[f32], b: &[f32], mask: impl Fn(usize) -> bool) -> (f64, usize) {
    let mask: Vec<bool> = (0..a.len()).map(mask).collect();
    let n = mask.iter().filter(|&&m| m).count();
    (if n > 0 { rmse(a, b, &mask) } else { f64::NAN }, n)
}

fn pixels(g: &GBuffer) -> impl Iterator<Item = (usize, IVec2)> + '_ {
    (0..g.height as i32).flat_map(move |y| (0..g.width as i32).map(move |x| IVec2::new(x, y))).enumerate()
}

fn covered(g: &GBuffer, i: usize) -> bool {
    g.texels[i][3] > 0.0
}

/// `image` (of `from`) read at the place of each pixel of `to`: (value, kept) per pixel.
fn reprojected(from: &Still, image: &[f32], to: &Still, temporal: &Temporal, radius: f32, filter: HistoryFilter) -> Vec<Option<f32>> {
    let block = ReprojectionBlock::new(to.camera.view(), Some((from.camera.view(), from.gbuffer.intrinsics)), temporal, radius);
    let history = History { values: image.iter().map(|&a| [a, 1.0]).collect(), gbuffer: from.gbuffer.clone() };
    let accumulator = Accumulator { filter, ..temporal.accumulator() };
    pixels(&to.gbuffer)
        .map(|(i, p)| {
            if !covered(&to.gbuffer, i) {
                return None;
            }
            let read = reprojected_history(&block, Some(&history), &surface_at(&to.gbuffer, p), p, accumulator);
            (read.count > 0.0).then_some(read.value)
        })
        .collect()
}

/// The lag between two stills: `from`'s F reprojected once to `to` against `to`'s F, both
/// filters, split at and off `to`'s depth edges; and |difference| per pixel (Catmull-Rom; 0 where
/// the history is rejected), for lag_d1.png.
fn lag_row(from: &Still, to: &Still, frames_apart: u32, temporal: &Temporal, radius: f32) -> (LagRow, Vec<f32>) {
    let edges = to.gbuffer.edge_mask(EDGE_REACH);
    let covered_count = (0..to.full.len()).filter(|&i| covered(&to.gbuffer, i)).count().max(1);
    let measure = |filter| {
        let read = reprojected(from, &from.full, to, temporal, radius, filter);
        let values: Vec<f32> = read.iter().map(|v| v.unwrap_or(0.0)).collect();
        (read, values)
    };
    let (read, values) = measure(HistoryFilter::CatmullRom);
    let (e, kept) = rmse_where(&values, &to.full, |i| read[i].is_some());
    let (at, n_at) = rmse_where(&values, &to.full, |i| read[i].is_some() && edges[i]);
    let (off, _) = rmse_where(&values, &to.full, |i| read[i].is_some() && !edges[i]);
    let (read_bilinear, values_bilinear) = measure(HistoryFilter::Bilinear);
    let (e_bilinear, _) = rmse_where(&values_bilinear, &to.full, |i| read_bilinear[i].is_some());
    let difference = values.iter().zip(&to.full).zip(&read).map(|((v, f), r)| if r.is_some() { (v - f).abs() } else { 0.0 }).collect();
    let row = LagRow {
        frames_apart,
        rmse_catmull_rom: e,
        rmse_bilinear: e_bilinear,
        kept_fraction: kept as f64 / covered_count as f64,
        rmse_at_edges: at,
        rmse_off_edges: off,
        edge_share: if e > 0.0 && n_at > 0 { at * at * n_at as f64 / (e * e * kept as f64) } else { 0.0 },
    };
    (row, difference)
}

/// The path's stills, its lag, resampling, rejection and shares.
pub fn run(device: &Arc<Device>, scene: &Scene, options: &TemporalOptions, progress: &dyn Progress) -> Result<SourcesReport> {
    options.check()?;
    if !options.path.moves() {
        return Err(Error::InvalidParameter("--sources takes the error of a moving camera apart: give --path orbit or dolly".into()));
    }
    let technique = *options.techniques.first().ok_or_else(|| Error::InvalidParameter("--sources needs a technique".into()))?;
    let size = *options.sizes.first().ok_or_else(|| Error::InvalidParameter("--sources needs a size".into()))?;
    let n = *options.frames.last().unwrap_or(&1);
    if n < 2 {
        return Err(Error::InvalidParameter(format!("--sources along {n} frame(s): the path needs at least 2")));
    }
    let base = AoParams { technique, variant: Variant::Full, size, blur: options.blur, temporal: Some(options.temporal), ..options.ao.resolve(scene.suggested_radius) };
    base.validate()?;
    let radius = base.radius;
    let temporal = options.temporal;
    let bounds = scene.mesh.bounds();
    let mut frame = Frame::ao_only(device, scene, options.width, options.height)?;
    progress.stage("converged full at each camera (frames, at most)", n as u64 * options.converge_max as u64);
    let mut stills = Vec::new();
    for k in 0..n {
        let camera = options.path.camera(&scene.camera, k, bounds);
        let (full, _, _) = converge(&mut frame, &base, &camera, options.converge_tolerance, options.converge_max, &|| progress.advance(1))?;
        stills.push(Still { full, gbuffer: frame.read_gbuffer()?, camera });
    }
    progress.finish();
    let last = &stills[(n - 1) as usize];
    let last_mask = |i: usize| covered(&last.gbuffer, i);

    // Lag: F_{n−1−d} reprojected once to n − 1.
    let mut lag = Vec::new();
    let mut lag_d1 = Vec::new();
    for d in [1u32, 2, 4, 8, 16, 32].into_iter().filter(|&d| d < n) {
        let (row, difference) = lag_row(&stills[(n - 1 - d) as usize], last, d, &temporal, radius);
        if d == 1 {
            lag_d1 = difference;
        }
        lag.push(row);
    }

    // The first camera moved sideways by half a pixel, its F reprojected back.
    let half_pixel_shift = {
        let start = &stills[0];
        let (eye, target) = (glam::Vec3::from(start.camera.eye), glam::Vec3::from(start.camera.target));
        let forward = (target - eye).normalize();
        let right = forward.cross(glam::Vec3::from(start.camera.up)).normalize();
        let step = 0.5 * (target - eye).length() / start.gbuffer.intrinsics.focal;
        let camera = Camera { eye: (eye + right * step).into(), target: (target + right * step).into(), ..start.camera };
        let (full, _, _) = converge(&mut frame, &base, &camera, options.converge_tolerance, options.converge_max, &|| {})?;
        let shifted = Still { full, gbuffer: frame.read_gbuffer()?, camera };
        lag_row(&shifted, start, 0, &temporal, radius).0
    };

    // Resampling: the first camera's F accumulated against itself, its history read ½ px off
    // and back each frame.
    let first = &stills[0];
    let still_block = ReprojectionBlock::new(first.camera.view(), Some((first.camera.view(), first.gbuffer.intrinsics)), &temporal, radius);
    let mut resampling = Vec::new();
    for filter in [HistoryFilter::Bilinear, HistoryFilter::CatmullRom] {
        for history_n in [8u32, 64] {
            let accumulator = Accumulator { filter, ..temporal.accumulator() };
            let mut values: Vec<[f32; 2]> = first.full.iter().map(|&a| [a, 1.0]).collect();
            for done in 2..=n {
                let mut image = values.clone();
                for shift in [Vec2::splat(0.5), Vec2::splat(-0.5)] {
                    let history = History { values: image.clone(), gbuffer: first.gbuffer.clone() };
                    image = pixels(&first.gbuffer)
                        .map(|(i, p)| {
                            if !covered(&first.gbuffer, i) {
                                return [1.0, 0.0];
                            }
                            let read = reprojected_history_shifted(&still_block, Some(&history), &surface_at(&first.gbuffer, p), p, accumulator, shift);
                            if read.count > 0.0 { [read.value, read.count] } else { history.values[i] }
                        })
                        .collect();
                }
                values = image
                    .iter()
                    .zip(&first.full)
                    .map(|(h, &f)| {
                        let w = (1.0 / (h[1] + 1.0)).max(1.0 / history_n as f32);
                        [h[0] * (1.0 - w) + f * w, (h[1] + 1.0).min(history_n as f32)]
                    })
                    .collect();
                if done == 8 || done == n {
                    let ao: Vec<f32> = values.iter().map(|v| v[0]).collect();
                    let (e, _) = rmse_where(&ao, &first.full, |i| covered(&first.gbuffer, i));
                    resampling.push(ResamplingRow { filter, history: history_n, frames: done, rmse: e });
                }
            }
        }
    }

    // Rejection against the mesh's visibility, frame pair by frame pair.
    progress.message("rejection against the mesh");
    let mut rejection = Vec::new();
    let pairs: Vec<(usize, Vec<bool>)> = (1..n as usize)
        .map(|k| {
            let (before, now) = (&stills[k - 1], &stills[k]);
            let (tris, bvh) = view_space_bvh(&scene.mesh, &before.camera);
            let block = ReprojectionBlock::new(now.camera.view(), Some((before.camera.view(), before.gbuffer.intrinsics)), &temporal, radius);
            let (w, h) = (before.gbuffer.width as f32, before.gbuffer.height as f32);
            let seen: Vec<bool> = pixels(&now.gbuffer)
                .collect::<Vec<_>>()
                .par_iter()
                .map(|&(i, p)| {
                    if !covered(&now.gbuffer, i) {
                        return false;
                    }
                    let Some((p1, _, s)) = reproject(&block, &surface_at(&now.gbuffer, p)) else { return false };
                    if !(s.x >= -0.5 && s.y >= -0.5 && s.x < w - 0.5 && s.y < h - 0.5) {
                        return false;
                    }
                    let distance = p1.length();
                    let ray = Ray::new(Vec3A::ZERO, Vec3A::from(p1 / distance), 0.0, distance * (1.0 - 1e-3) - 1e-4);
                    bvh.ray_traverse_miss(ray, |ray, id| tris[bvh.primitive_indices[id] as usize].intersect(ray))
                })
                .collect();
            (k, seen)
        })
        .collect();
    for rule in [Rejection::Fixed, Rejection::Footprint] {
        let mut row = RejectionRow { rejection: rule, visible_pixels: 0, false_rejection: 0.0, because_plane: 0.0, because_normal: 0.0, because_background_or_outside: 0.0, hidden_pixels: 0, false_acceptance: 0.0 };
        let (mut rejected, mut plane, mut normal, mut other, mut ghosts) = (0u64, 0u64, 0u64, 0u64, 0u64);
        for (k, seen) in &pairs {
            let (before, now) = (&stills[k - 1], &stills[*k]);
            let block = ReprojectionBlock::new(now.camera.view(), Some((before.camera.view(), before.gbuffer.intrinsics)), &Temporal { rejection: rule, ..temporal }, radius);
            for (i, p) in pixels(&now.gbuffer) {
                if !covered(&now.gbuffer, i) {
                    continue;
                }
                let verdicts = bilinear_verdicts(&block, &before.gbuffer, &surface_at(&now.gbuffer, p), rule);
                // as the kernel: the valid texels' bilinear weights sum past 1e-3
                let kept = verdicts.iter().filter(|v| v.1 == Verdict::Valid).map(|v| v.0).sum::<f32>() > 1e-3;
                if seen[i] {
                    row.visible_pixels += 1;
                    if !kept {
                        rejected += 1;
                        let nearest = verdicts.iter().max_by(|a, b| a.0.total_cmp(&b.0)).map(|v| v.1);
                        match nearest {
                            Some(Verdict::Plane) => plane += 1,
                            Some(Verdict::Normal) => normal += 1,
                            _ => other += 1,
                        }
                    }
                } else {
                    row.hidden_pixels += 1;
                    ghosts += kept as u64;
                }
            }
        }
        let share = |x: u64, of: u64| x as f64 / of.max(1) as f64;
        row.false_rejection = share(rejected, row.visible_pixels);
        row.because_plane = share(plane, rejected);
        row.because_normal = share(normal, rejected);
        row.because_background_or_outside = share(other, rejected);
        row.false_acceptance = share(ghosts, row.hidden_pixels);
        rejection.push(row);
    }

    // Shares: the accumulation of the noise-free F_k, as run and with every F_k sent straight.
    let mut shares = Vec::new();
    for filter in [HistoryFilter::Bilinear, HistoryFilter::CatmullRom] {
        for history_n in [8u32, 64] {
            let t = Temporal { history: history_n, ..temporal.choosing(Accumulator { filter, ..Accumulator::CLASSIC }) };
            // As run: one read per frame, compounding.
            let mut values: Vec<[f32; 2]> = stills[0].full.iter().zip(&stills[0].gbuffer.texels).map(|(&a, g)| if g[3] > 0.0 { [a, 1.0] } else { [1.0, 0.0] }).collect();
            for k in 1..n as usize {
                let (before, now) = (&stills[k - 1], &stills[k]);
                let block = ReprojectionBlock::new(now.camera.view(), Some((before.camera.view(), before.gbuffer.intrinsics)), &t, radius);
                let history = History { values: values.clone(), gbuffer: before.gbuffer.clone() };
                values = pixels(&now.gbuffer)
                    .map(|(i, p)| {
                        if !covered(&now.gbuffer, i) {
                            return [1.0, 0.0];
                        }
                        let read = reprojected_history(&block, Some(&history), &surface_at(&now.gbuffer, p), p, t.accumulator());
                        let w = (1.0 / (read.count + 1.0)).max(1.0 / history_n as f32);
                        [read.value * (1.0 - w) + now.full[i] * w, (read.count + 1.0).min(history_n as f32)]
                    })
                    .collect();
            }
            let accumulated: Vec<f32> = values.iter().map(|v| v[0]).collect();
            let (e_acc, covered_count) = rmse_where(&accumulated, &last.full, last_mask);
            let expected = n.min(history_n) as f32;
            let restarted = |i: usize| last_mask(i) && values[i][1] < expected - 0.5;
            let (e_restarted, restarted_count) = rmse_where(&accumulated, &last.full, restarted);
            // Lag alone: the unbroken history's weights, frame j's F_j read straight at n − 1.
            let mut weights = vec![0.0f64; n as usize];
            let mut count = 0.0f64;
            for j in 0..n as usize {
                let w = (1.0 / (count + 1.0)).max(1.0 / history_n as f64);
                for x in weights.iter_mut().take(j) {
                    *x *= 1.0 - w;
                }
                weights[j] = w;
                count = (count + 1.0).min(history_n as f64);
            }
            let mut sum = vec![0.0f64; last.full.len()];
            let mut weight = vec![0.0f64; last.full.len()];
            for (j, still) in stills.iter().enumerate() {
                // the same rejection as the run above, the least blurring read
                let read: Vec<Option<f32>> = if j + 1 == n as usize { still.full.iter().map(|&a| Some(a)).collect() } else { reprojected(still, &still.full, last, &t, radius, HistoryFilter::CatmullRom) };
                for (i, v) in read.iter().enumerate() {
                    if let Some(v) = v {
                        sum[i] += weights[j] * *v as f64;
                        weight[i] += weights[j];
                    }
                }
            }
            let straight: Vec<f32> = sum.iter().zip(&weight).map(|(s, w)| if *w > 0.0 { (s / w) as f32 } else { 1.0 }).collect();
            let (e_lag, _) = rmse_where(&straight, &last.full, last_mask);
            let square = e_acc * e_acc;
            shares.push(ShareRow {
                filter,
                history: history_n,
                rmse_accumulated: e_acc,
                rmse_lag: e_lag,
                lag_share: (e_lag * e_lag / square).min(1.0),
                resampling_share: ((square - e_lag * e_lag) / square).max(0.0),
                restarted_share: if restarted_count > 0 { e_restarted * e_restarted * restarted_count as f64 / (square * covered_count as f64) } else { 0.0 },
                restarted_pixels: restarted_count as f64 / covered_count.max(1) as f64,
            });
        }
    }
    Ok(SourcesReport {
        device: device.info.name.clone(),
        scene: scene.name.clone(),
        width: options.width,
        height: options.height,
        radius,
        path: options.path,
        technique,
        size,
        frames: n,
        lag,
        half_pixel_shift,
        resampling,
        rejection,
        shares,
        lag_d1,
    })
}

impl SourcesReport {
    pub fn markdown(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "## Where a moving camera's error comes from — {}\n\nScene `{}`, {}×{}, R = {}, path `{}` over {} frames, converged `{}` `full` at k = {} at every camera (F_k).\n",
            self.device, self.scene, self.width, self.height, self.radius, self.path, self.frames, self.technique, self.size
        );
        let _ = writeln!(s, "### Lag\n\nRMSE between F_n and F_(n−d) reprojected once to camera n (n = {}), over the pixels whose history is kept; at edges: within {EDGE_REACH} px of a depth discontinuity of frame n.\n", self.frames - 1);
        let mut t = MarkdownTable::new(["d (frames)", "Catmull-Rom", "bilinear", "kept", "at edges", "off edges", "edges' share"]);
        let cells = |label: String, r: &LagRow| {
            [
                label,
                format!("{:.4}", r.rmse_catmull_rom),
                format!("{:.4}", r.rmse_bilinear),
                format!("{:.1} %", 100.0 * r.kept_fraction),
                format!("{:.4}", r.rmse_at_edges),
                format!("{:.4}", r.rmse_off_edges),
                format!("{:.0} %", 100.0 * r.edge_share),
            ]
        };
        for r in &self.lag {
            t.row(cells(r.frames_apart.to_string(), r));
        }
        t.row(cells("½ px sideways, no turn".to_string(), &self.half_pixel_shift));
        s.push_str(&t.finish());
        let _ = writeln!(s, "\n### Resampling\n\nThe first camera's F accumulated against itself, its history read half a pixel off and back each frame: RMSE against F.\n");
        let mut t = MarkdownTable::new(["filter", "N", "frames", "RMSE"]);
        for r in &self.resampling {
            t.row([r.filter.to_string(), r.history.to_string(), r.frames.to_string(), format!("{:.5}", r.rmse)]);
        }
        s.push_str(&t.finish());
        let _ = writeln!(s, "\n### Rejection\n\nOver the {} pairs of consecutive frames: covered pixels whose surface the earlier camera saw (the mesh's visibility) that lost their history, by the first failing test of the nearest weighted texel; and pixels it could not see that kept one anyway (a ghost where the texel kept showed another surface; the same surface beside an occluder's edge counts too: the G-buffer cannot tell them apart).\n", self.frames - 1);
        let mut t = MarkdownTable::new(["rejection", "visible px", "falsely rejected", "plane", "normal", "background / outside", "hidden px", "kept anyway"]);
        for r in &self.rejection {
            t.row([
                r.rejection.to_string(),
                r.visible_pixels.to_string(),
                format!("{:.3} %", 100.0 * r.false_rejection),
                format!("{:.0} %", 100.0 * r.because_plane),
                format!("{:.0} %", 100.0 * r.because_normal),
                format!("{:.0} %", 100.0 * r.because_background_or_outside),
                r.hidden_pixels.to_string(),
                format!("{:.1} %", 100.0 * r.false_acceptance),
            ]);
        }
        s.push_str(&t.finish());
        let _ = writeln!(s, "\n### Shares\n\nThe classic accumulation (no clip, one N, the fixed rejection) run on the F_k themselves: no variance, so its error against F_n is lag, resampling and rejection. Lag alone: the same weights, each F_k reprojected straight to n by Catmull-Rom under the same rejection; the lag's and the resampling's shares split the square, the restarted pixels' share is the part of it on those pixels (overlapping the two).\n");
        let mut t = MarkdownTable::new(["filter", "N", "RMSE accumulated", "RMSE lag alone", "lag share", "resampling share", "restarted pixels' share", "restarted pixels"]);
        for r in &self.shares {
            t.row([
                r.filter.to_string(),
                r.history.to_string(),
                format!("{:.4}", r.rmse_accumulated),
                format!("{:.4}", r.rmse_lag),
                format!("{:.0} %", 100.0 * r.lag_share),
                format!("{:.0} %", 100.0 * r.resampling_share),
                format!("{:.0} %", 100.0 * r.restarted_share),
                format!("{:.1} %", 100.0 * r.restarted_pixels),
            ]);
        }
        s.push_str(&t.finish());
        s
    }
}

impl crate::experiments::report::Report for SourcesReport {
    /// sources.md and sources.json.
    fn write(&self, dir: &std::path::Path) -> Result<Vec<std::path::PathBuf>> {
        crate::output::create_dir(dir)?;
        let md = crate::experiments::report::write_text(dir, "sources.md", &self.markdown())?;
        let json = dir.join("sources.json");
        crate::output::write_json(&json, self)?;
        let mut files = vec![md, json];
        if !self.lag_d1.is_empty() {
            // white: no difference; black: 0.1 or more
            let png = dir.join("lag_d1.png");
            let shade: Vec<f32> = self.lag_d1.iter().map(|d| 1.0 - (10.0 * d).min(1.0)).collect();
            crate::output::write_ao_png(&png, &shade, self.width, self.height, 1.0)?;
            files.push(png);
        }
        Ok(files)
    }
}
