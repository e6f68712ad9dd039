//! The method under study, done right (issue #11): the AO of a scene's mirror image is the
//! mirror image of its AO for every technique and variant; the transport is active; and the
//! separable form stays as close to the full form as was measured.

mod common;

use common::*;
use sepao::eval::metrics::rmse;
use sepao::gpu::Frame;
use sepao::scene;
use sepao::{AoParams, Technique, Variant};

/// The final (blurred) AO of `params`, and the mask of the pixels with geometry.
fn render(frame: &mut Frame, params: &AoParams) -> (Vec<f32>, Vec<bool>) {
    frame.record_ao(params).unwrap();
    frame.run().unwrap();
    let mask = frame.read_gbuffer().unwrap().coverage_mask();
    (frame.read_ao().unwrap(), mask)
}

/// The image mirrored left to right.
fn mirror(image: &[f32], w: u32) -> Vec<f32> {
    image.chunks_exact(w as usize).flat_map(|row| row.iter().rev().copied()).collect()
}

/// The mean over each 8 × 8 block of the pixels with geometry (1 where a block has none). Every
/// block holds each cell of the 4 × 4 pattern four times, so the per-pixel pattern noise (which
/// frame direction each pixel got) averages out and what remains is the image's structure.
fn blocks(image: &[f32], mask: &[bool], w: u32, h: u32) -> Vec<f32> {
    let mut out = Vec::new();
    for by in 0..h / 8 {
        for bx in 0..w / 8 {
            let pixels = (by * 8..by * 8 + 8).flat_map(|y| (bx * 8..bx * 8 + 8).map(move |x| (y * w + x) as usize));
            let (sum, n) = pixels.filter(|&i| mask[i]).fold((0.0f32, 0), |(s, n), i| (s + image[i], n + 1));
            out.push(if n > 0 { sum / n as f32 } else { 1.0 });
        }
    }
    out
}

fn mean_occlusion(image: &[f32], mask: &[bool]) -> f64 {
    let (sum, n) = image.iter().zip(mask).filter(|p| *p.1).fold((0.0f64, 0usize), |(s, n), (a, _)| (s + 1.0 - *a as f64, n + 1));
    sum / n as f64
}

/// Correct AO does not depend on the handedness of the scene. The pattern is not mirrored with
/// the scene, so the two images differ pixel by pixel by pattern noise; averaged over 8 × 8
/// blocks most of that noise goes, and what is left is measured against the same residual of
/// the technique's `separable-naive`, whose cross a quarter turn maps onto itself, so that its
/// residual is pattern noise alone.
///
/// Bounds, from the measurement (default scene, 256 × 192, k = 9, the default blur, the
/// separable one): the block RMSE was at most 2.67 × naive's for every technique and variant (HBAO
/// single-axis-2k the most), and the mean occlusions of the two differed by at most 0.78 %. With
/// the frames of every line-based variant spread over [0, π/2) only, as before #11, the
/// single-axis, whole-lines and separable variants of HBAO and GTAO (and whole-lines of Crytek
/// and VO) came out 4.6–19 × naive's, and their means differed by up to 6.8 %. The bounds,
/// 3 × naive's block RMSE and 1.5 %, sit between.
/// The frames of the rotation sequence the mirror test runs: the first, and Fibonacci indices.
const FRAMES: [u32; 6] = [0, 1, 2, 5, 13, 34];

#[test]
fn the_ao_of_a_mirrored_scene_is_the_mirrored_ao() {
    let device = Gpu::new();
    let scene = default_scene();
    let (w, h) = (256, 192);
    let mut original = Frame::ao_only(&device, &scene, w, h).unwrap();
    let mut mirrored = Frame::ao_only(&device, &scene.mirrored_x(), w, h).unwrap();
    // Frame 0, and frames of the per-frame rotation (#21): frame n's table is frame 0's turned by
    // δ_n, and its mirror image is frame 0's turned by −δ_n, frame P − n's (P the sequence's
    // period), so the mirrored scene runs at that frame.
    let period = sepao::ao::temporal::FRAME_SEQUENCE_PERIOD;
    for technique in Technique::ALL {
        let mut residual = |variant, frame_index: u32| {
            let params = AoParams { technique, variant, size: 9, radius: scene.suggested_radius, frame_index, ..AoParams::default() };
            let (a, mask) = render(&mut original, &params);
            let (b, mirrored_mask) = render(&mut mirrored, &AoParams { frame_index: (period - frame_index) % period, ..params });
            let b = mirror(&b, w);
            assert_eq!(mask, mirror_mask(&mirrored_mask, w), "the mirrored scene covers the mirrored pixels");
            let block_rmse = rmse(&blocks(&a, &mask, w, h), &blocks(&b, &mask, w, h), &vec![true; ((w / 8) * (h / 8)) as usize]);
            (block_rmse, mean_occlusion(&a, &mask), mean_occlusion(&b, &mask))
        };
        let noise: Vec<f64> = FRAMES.iter().map(|&n| residual(Variant::SeparableNaive, n).0).collect();
        for variant in Variant::all_for(technique) {
            let (mut sum_a, mut sum_b) = (0.0, 0.0);
            for (i, &frame_index) in FRAMES.iter().enumerate() {
                let (block_rmse, oa, ob) = residual(variant, frame_index);
                let asymmetry = (ob - oa).abs() / oa;
                eprintln!(
                    "{technique} {variant} frame {frame_index}: block RMSE {block_rmse:.5} ({:.2} × naive's), mean occlusion {oa:.5} against {ob:.5} ({:.2} %)",
                    block_rmse / noise[i],
                    100.0 * asymmetry
                );
                // Naive is the yardstick, so its block RMSE has nothing to be held against; its
                // mean occlusion is checked below like every variant's.
                if variant != Variant::SeparableNaive {
                    assert!(block_rmse <= 3.0 * noise[i], "{technique} {variant} frame {frame_index}: the mirrored scene's AO differs from the mirrored AO: block RMSE {block_rmse}, naive's {}", noise[i]);
                }
                if frame_index == 0 {
                    assert!(asymmetry <= 0.015, "{technique} {variant}: mean occlusion {oa} against {ob} mirrored");
                }
                sum_a += oa;
                sum_b += ob;
            }
            let asymmetry = (sum_b - sum_a).abs() / sum_a;
            eprintln!("{technique} {variant} over frames {FRAMES:?}: mean occlusion {:.5} against {:.5} ({:.2} %)", sum_a / FRAMES.len() as f64, sum_b / FRAMES.len() as f64, 100.0 * asymmetry);
            // The transports (`separable`, `separable-whole-lines`) read their neighbours' x
            // lines at the cells of the Bayer arrangement, which a mirror does not map onto
            // themselves; with the table turned, their mean moves with the arrangement (measured
            // over these frames up to 1.62 %, HBAO `separable`; 1.59 %, HBAO whole-lines): bound
            // 2.5 %. Every other variant's (measured up to 0.58 %, HBAO `separable-global`): 1.5 %.
            let reads_neighbours = matches!(variant, Variant::Separable | Variant::SeparableWholeLines);
            let bound = if reads_neighbours { 0.025 } else { 0.015 };
            assert!(asymmetry <= bound, "{technique} {variant}: over frames {FRAMES:?}, mean occlusion {sum_a} against {sum_b} mirrored");
        }
    }
}

fn mirror_mask(mask: &[bool], w: u32) -> Vec<bool> {
    mask.chunks_exact(w as usize).flat_map(|row| row.iter().rev().copied()).collect()
}

/// Where a neighbour's pass-1 line carries what p's own taps miss (the box corner's creases run
/// diagonally across the screen), the transport changes the image: `separable` differs from the
/// same form without transport (the polar cross for VO, the naive cross for HBAO and GTAO).
/// Bounds: half the RMSE measured (128 × 96, k = 9, the default separable blur): VO 0.0026
/// unblurred and 0.0011 blurred, HBAO 0.021 and 0.0090, GTAO 0.0383 and 0.0148, VB 0.0384 and
/// 0.0148. For Crytek the transport is all but inert, and this is
/// asserted too: its neighbours' middle taps are point samples that a crease almost never
/// occludes (1 pixel in 12k on this scene), so its `separable` equals `separable-polar` within
/// 1e-4 RMSE (measured 0).
#[test]
fn the_transport_changes_the_image_at_creases() {
    let device = Gpu::new();
    let corner = scene::box_corner_scene();
    let mut r = Frame::ao_only(&device, &corner, 128, 96).unwrap();
    for technique in Technique::ALL {
        let without = if technique.weighted_sums() { Variant::SeparablePolar } else { Variant::SeparableNaive };
        for blur in [false, true] {
            let base = AoParams { technique, size: 9, radius: corner.suggested_radius, blur, ..AoParams::default() };
            let (a, mask) = render(&mut r, &AoParams { variant: Variant::Separable, ..base });
            let (b, _) = render(&mut r, &AoParams { variant: without, ..base });
            let (n, _) = render(&mut r, &AoParams { variant: Variant::SeparableNaive, ..base });
            let moved = rmse(&a, &b, &mask);
            eprintln!("{technique}, blur {blur}: separable against {without}: RMSE {moved:.5}; against naive {:.5}", rmse(&a, &n, &mask));
            match (technique, blur) {
                (Technique::Crytek, _) => assert!(moved <= 1e-4, "crytek, blur {blur}: {moved}"),
                (Technique::Vo, false) => assert!(moved >= 0.0013, "vo unblurred: {moved}"),
                (Technique::Vo, true) => assert!(moved >= 0.0005, "vo blurred: {moved}"),
                (Technique::Hbao, false) => assert!(moved >= 0.0105, "hbao unblurred: {moved}"),
                (Technique::Hbao, true) => assert!(moved >= 0.0045, "hbao blurred: {moved}"),
                (Technique::Gtao, false) => assert!(moved >= 0.0192, "gtao unblurred: {moved}"),
                (Technique::Gtao, true) => assert!(moved >= 0.0074, "gtao blurred: {moved}"),
                (Technique::Vb, false) => assert!(moved >= 0.0192, "vb unblurred: {moved}"),
                (Technique::Vb, true) => assert!(moved >= 0.0074, "vb blurred: {moved}"),
            }
        }
    }
}

/// On the default scene (256 × 192, k = 9), against `full`, blur off and on (the default
/// separable blur): `separable` stays within its measured RMSE plus 25 % (measured: Crytek
/// 0.0255 and 0.0051, VO 0.0202 and 0.0038, HBAO 0.0201 and 0.0078, GTAO 0.0424 and 0.0150,
/// VB at T = 0.25 0.0294 and 0.0110), and the orderings docs/findings.md reports hold: `separable` is
/// closer than `single-axis-2k` for every technique, and with the blur `separable-polar` is
/// closer than `separable-naive` for Crytek and VO.
#[test]
fn separable_stays_as_close_to_full_as_measured() {
    let device = Gpu::new();
    let scene = default_scene();
    let mut r = Frame::ao_only(&device, &scene, 256, 192).unwrap();
    for technique in Technique::ALL {
        for blur in [false, true] {
            let base = AoParams { technique, size: 9, radius: scene.suggested_radius, blur, ..AoParams::default() };
            let (full, mask) = render(&mut r, &AoParams { variant: Variant::Full, ..base });
            let mut error = |variant| rmse(&render(&mut r, &AoParams { variant, ..base }).0, &full, &mask);
            let separable = error(Variant::Separable);
            let two_k = error(Variant::SingleAxis2k);
            let measured = match (technique, blur) {
                (Technique::Crytek, false) => 0.0255,
                (Technique::Crytek, true) => 0.0051,
                (Technique::Vo, false) => 0.0202,
                (Technique::Vo, true) => 0.0038,
                (Technique::Hbao, false) => 0.0201,
                (Technique::Hbao, true) => 0.0078,
                (Technique::Gtao, false) => 0.0424,
                (Technique::Gtao, true) => 0.0150,
                (Technique::Vb, false) => 0.0294,
                (Technique::Vb, true) => 0.0110,
            };
            eprintln!("{technique}, blur {blur}: RMSE against full: separable {separable:.5} (measured {measured}), single-axis-2k {two_k:.5}");
            assert!(separable <= 1.25 * measured, "{technique}, blur {blur}: separable RMSE {separable} against the measured {measured}");
            assert!(separable < two_k, "{technique}, blur {blur}: separable {separable} is not closer to full than single-axis-2k {two_k}");
            if technique.weighted_sums() && blur {
                let (polar, naive) = (error(Variant::SeparablePolar), error(Variant::SeparableNaive));
                assert!(polar < naive, "{technique}: separable-polar {polar} is not closer to full than separable-naive {naive}");
            }
        }
    }
}
