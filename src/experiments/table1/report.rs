//! Table 1's report: table1.md's tables (Table 1 itself, the radius sweep's, the depth MIP's and
//! the variants'), table1.csv, and the files [`Report::write`] writes; the run that measures
//! them is the module's.

use super::{plots, ConfigResult, Table1Options, Table1Report};
use crate::ao::PassId;
use crate::ao::technique::{AoScale, BlurKind, TapDepth, TapLayout, Technique, Variant};
use crate::error::Result;
use crate::experiments::report::{csv_text, write_text, Fixed, MarkdownTable, Report, Shown};
use crate::experiments::timing::Spread;
use crate::output;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// table1.md: Table 1, or the radius sweep's table; then the depth MIP's table where the run
/// has it, and the variants' after Table 1.
pub(super) fn table1_markdown(r: &Table1Report, options: &Table1Options) -> String {
    let mut markdown = if options.radius_px.is_empty() { markdown(r, options) } else { radius_markdown(r, options) };
    if options.depth_mip {
        markdown.push_str(&mip_markdown(r, options));
    }
    if options.radius_px.is_empty() {
        markdown.push_str(&variants_markdown(r, options));
    }
    markdown
}

/// The paper's GTX 480 figures (ms, 1024×768, ~50k triangles): (full, separable) per size.
fn paper_ms(technique: Technique, variant: Variant, size: u32) -> Option<f64> {
    let row = match (technique, size) {
        (Technique::Crytek, 5) => (3.2, 3.4),
        (Technique::Crytek, 11) => (13.9, 5.8),
        (Technique::Crytek, 21) => (49.7, 9.9),
        (Technique::Vo, 5) => (3.5, 3.6),
        (Technique::Vo, 11) => (14.8, 5.9),
        (Technique::Vo, 21) => (51.9, 9.9),
        (Technique::Hbao, 5) => (3.6, 3.5),
        (Technique::Hbao, 11) => (15.0, 6.0),
        (Technique::Hbao, 21) => (51.9, 10.2),
        _ => return None,
    };
    match variant {
        Variant::Full => Some(row.0),
        Variant::Separable => Some(row.1),
        _ => None,
    }
}

impl Table1Report {
    /// The plot: time against size, or against radius for a radius sweep.
    pub fn write_plot(&self, dir: &Path) -> Result<PathBuf> {
        output::create_dir(dir)?;
        if self.results.iter().any(|c| c.radius_px.is_some()) {
            let path = dir.join("time_vs_radius.png");
            plots::time_vs_radius(self, &path)?;
            Ok(path)
        } else {
            let path = dir.join("time_vs_size.png");
            plots::time_vs_size(self, &path)?;
            Ok(path)
        }
    }
}

impl Report for Table1Report {
    /// table1.md, table1.csv, table1.json, and the plot when it was asked for.
    fn write(&self, dir: &Path) -> Result<Vec<PathBuf>> {
        output::create_dir(dir)?;
        let mut files = vec![write_text(dir, "table1.md", &self.markdown)?, write_text(dir, "table1.csv", &self.csv)?];
        let json = dir.join("table1.json");
        output::write_json(&json, self)?;
        files.push(json);
        if self.plot {
            files.push(self.write_plot(dir)?);
        }
        Ok(files)
    }
}

/// One configuration of a run at full resolution, by all that tells it apart.
fn find_config(r: &Table1Report, layout: TapLayout, t: Technique, v: Variant, k: u32, radius_px: Option<f32>, depth_mip: bool) -> Option<&ConfigResult> {
    r.results.iter().find(|c| c.layout == layout && c.technique == t && c.variant == v && c.size == k && c.radius_px == radius_px && c.depth_mip == depth_mip && c.ao_scale == AoScale::Full && !c.deinterleave && !c.bent_normals)
}

/// A configuration of Table 1 proper (without the depth MIP; the first tap depth and blur, the
/// cross in one pass: the configurations come in that order).
fn find(r: &Table1Report, layout: TapLayout, t: Technique, v: Variant, k: u32) -> Option<&ConfigResult> {
    find_config(r, layout, t, v, k, None, false)
}

/// A configuration without the MIP at full resolution, by its taps, blur and passes too.
fn find_exact(r: &Table1Report, layout: TapLayout, t: Technique, v: Variant, k: u32, tap: TapDepth, blur: BlurKind, two_pass: bool) -> Option<&ConfigResult> {
    find_at_scale(r, layout, t, v, k, tap, blur, two_pass, AoScale::Full, false)
}

/// [`find_exact`] at the AO scale `scale`.
#[allow(clippy::too_many_arguments)]
fn find_at_scale(r: &Table1Report, layout: TapLayout, t: Technique, v: Variant, k: u32, tap: TapDepth, blur: BlurKind, two_pass: bool, scale: AoScale, deinterleave: bool) -> Option<&ConfigResult> {
    r.results.iter().find(|c| {
        c.layout == layout
            && c.technique == t
            && c.variant == v
            && c.size == k
            && c.radius_px.is_none()
            && !c.depth_mip
            && c.tap_depth == tap
            && c.blur == blur
            && c.two_pass_cross == two_pass
            && c.ao_scale == scale
            && c.deinterleave == deinterleave
            && !c.bent_normals
    })
}

/// A configuration's name in the per-pass table: the variant, and whatever sets it apart.
fn config_label(c: &ConfigResult, options: &Table1Options) -> String {
    let mut label = c.variant.to_string();
    if c.depth_mip {
        label.push_str(" + MIP");
    }
    if c.two_pass_cross {
        label.push_str(", two passes");
    }
    if options.tap_depths.len() > 1 {
        label.push_str(&format!(", taps {}", c.tap_depth));
    }
    if options.blurs.len() > 1 {
        label.push_str(&format!(", blur {}", c.blur));
    }
    if c.ao_scale != AoScale::Full {
        label.push_str(&format!(", AO at {}", c.ao_scale));
    }
    if c.deinterleave {
        label.push_str(", deinterleaved");
    }
    if c.bent_normals {
        label.push_str(", bent normal");
    }
    label
}

/// A speed-up both ways: the median of the per-round ratios (with their min–max), and the ratio
/// of the two configurations' minimum times (noise only adds time, so each minimum is its
/// configuration's least disturbed frame).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct SpeedUp {
    pub per_round: Spread,
    pub of_minima: f64,
}

/// full / cheap, of the AO passes (`blur` false) or of AO + blur.
pub fn speed_up(full: &ConfigResult, cheap: &ConfigResult, blur: bool) -> SpeedUp {
    let (f, c) = if blur { (&full.ao_blur_ms_per_round, &cheap.ao_blur_ms_per_round) } else { (&full.ao_ms_per_round, &cheap.ao_ms_per_round) };
    let ratios: Vec<f64> = f.iter().zip(c).map(|(f, c)| f / c).collect();
    let of_minima = if blur { full.ao_blur_ms.min / cheap.ao_blur_ms.min } else { full.ao_ms.min / cheap.ao_ms.min };
    SpeedUp { per_round: Spread::of(&ratios), of_minima }
}

fn markdown(r: &Table1Report, options: &Table1Options) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "## Table 1 — {} ({}, driver {})", r.device.name, r.device.kind, r.device.driver_version);
    let _ = writeln!(
        s,
        "\n{}×{}, scene `{}` ({} triangles), radius {} (R f / z over the covered pixels: median {:.0} px, 5–95 % {:.0}–{:.0} px), \
         pattern {}×{}, workgroups {}×{}; every configuration timed in {} interleaved rounds \
         of {} warm-up and {} timed frame(s): median of the {} timed frames (min–max in brackets). \
         Times are the AO passes alone.\n",
        r.width,
        r.height,
        r.scene,
        r.triangles,
        r.radius,
        r.radius_projection_px.median,
        r.radius_projection_px.p5,
        r.radius_projection_px.p95,
        r.pattern,
        r.pattern,
        r.workgroup[0],
        r.workgroup[1],
        r.schedule.rounds,
        r.schedule.warmup,
        r.schedule.frames,
        r.schedule.timed_frames()
    );
    let techniques = &options.techniques;
    for &layout in &options.layouts {
        let (title, what) = match layout {
            TapLayout::World => ("World layout", "The k×k window scaled to the sphere of radius R around P: the tap step is (R f / z) / h pixels"),
            TapLayout::Pixel => ("Pixel layout", "The paper's Eq. (1): one tap a pixel of a k×k window, R only bounding which occluders count; the paper's Table 1 ran this one"),
        };
        let _ = writeln!(s, "\n### {title}\n\n{what}.{}\n", if layout == TapLayout::Pixel { " The paper's GTX 480 figures in parentheses." } else { "" });
        // The paper's figures stand beside the layout it measured.
        let paper_figures = |t: Technique, v: Variant, k: u32| if layout == TapLayout::Pixel { paper_ms(t, v, k) } else { None };
        let mut table = MarkdownTable::new(["Size", "Samples / Separable"].into_iter().chain(techniques.iter().map(|t| t.cited())));
        for &k in &options.sizes {
            for &v in &options.variants {
                let samples = match v {
                    Variant::Full => format!("{k}×{k} / no"),
                    Variant::Separable => format!("{k}×2 / yes"),
                    other => format!("{other}"),
                };
                let times = techniques.iter().map(|&t| match find(r, layout, t, v, k) {
                    Some(c) => {
                        let paper = paper_figures(t, v, k).map(|p| format!(" ({p} ms)")).unwrap_or_default();
                        format!("{:.1} ms [{:.1}–{:.1}]{paper}", c.ao_ms.median, c.ao_ms.min, c.ao_ms.max)
                    }
                    None => "–".into(),
                });
                table.row([k.to_string(), samples].into_iter().chain(times));
            }
        }
        s.push_str(&table.finish());
        for &cheap in options.variants.iter().filter(|&&v| v != Variant::Full && options.variants.contains(&Variant::Full)) {
            let _ = writeln!(
                s,
                "\n**Speed-up full / {cheap}, {layout} layout** (AO passes, then AO + {} blur after the slash; each as **the ratio of the two \
                 configurations' minimum times** — noise on a shared machine only adds time, so a minimum is the least disturbed frame — then \
                 the median of the per-round ratios, the AO's with their min–max; {}the sample-count bound is k²/2k = k/2)\n",
                options.blurs[0],
                if layout == TapLayout::Pixel { "the paper's figures in parentheses; " } else { "" }
            );
            let mut table = MarkdownTable::new(std::iter::once("Size").chain(techniques.iter().map(|t| t.cited())).chain(["bound"]));
            for &k in &options.sizes {
                let speedups = techniques.iter().map(|&t| match (find(r, layout, t, Variant::Full, k), find(r, layout, t, cheap, k)) {
                    (Some(f), Some(sep)) => {
                        let paper = match (paper_figures(t, Variant::Full, k), paper_figures(t, cheap, k)) {
                            (Some(a), Some(b)) => format!(" ({:.1}×)", a / b),
                            _ => String::new(),
                        };
                        let (ao, blurred) = (speed_up(f, sep, false), speed_up(f, sep, true));
                        format!(
                            "**{:.2}×** · {:.2}× [{:.2}–{:.2}] / **{:.2}×** · {:.2}×{paper}",
                            ao.of_minima, ao.per_round.median, ao.per_round.min, ao.per_round.max, blurred.of_minima, blurred.per_round.median
                        )
                    }
                    _ => "–".into(),
                });
                table.row(std::iter::once(k.to_string()).chain(speedups).chain([format!("{:.1}×", k as f64 / 2.0)]));
            }
            s.push_str(&table.finish());
        }
    }
    let _ = writeln!(s, "\n**Per pass**: median ms, and ns per tap per pixel (the full form's taps should cost no more than the separable passes')\n");
    let floors = r.results.iter().any(|c| c.passes.iter().any(|p| p.floor_ms.is_some()));
    if floors {
        let _ = writeln!(
            s,
            "With `--floors`, each AO pass beside its floor twin — the same taps at the same positions, each fetch kept alive by a sum and \
             nothing else (glsl/include/estimator_floor.glsl), timed in the same rounds: the floor is the pass's memory traffic on this \
             device, and time / floor what its arithmetic adds.\n"
        );
    }
    let floor_columns: &[&str] = if floors { &["floor ms", "÷ floor"] } else { &[] };
    let mut table = MarkdownTable::new(["layout", "technique", "variant", "k", "pass", "ms", "taps/px", "ns/tap"].iter().chain(floor_columns).chain(&["AO memory"]));
    for c in &r.results {
        for p in c.passes.iter().filter(|p| p.pass != PassId::Gbuffer) {
            let floor = match (floors, p.floor_ms, p.over_floor) {
                (false, ..) => vec![],
                (true, Some(f), Some(x)) => vec![format!("{f:.2}"), format!("{x:.2}×")],
                (true, ..) => vec!["–".into(), "–".into()],
            };
            let cells = [c.layout.to_string(), c.technique.to_string(), config_label(c, options), c.size.to_string(), p.pass.to_string(), format!("{:.2}", p.ms.median), p.taps_per_pixel.to_string(), format!("{:.3}", p.ns_per_tap)];
            table.row(cells.into_iter().chain(floor).chain([format!("{:.1} MiB", c.ao_memory_bytes as f64 / (1 << 20) as f64)]));
        }
    }
    s.push_str(&table.finish());
    s
}

/// A radius sweep's table: per technique, variant and size, the AO passes' time at each radius,
/// and each cheaper form's speed-up over the full form.
fn radius_markdown(r: &Table1Report, options: &Table1Options) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "## Cost against radius — {} ({}, driver {})", r.device.name, r.device.kind, r.device.driver_version);
    let _ = writeln!(
        s,
        "\n{}×{}, scene `{}` ({} triangles), world layout, pattern {}×{}; R set so that its projection R f / z at the scene's median \
         depth z = {:.3} is the given number of pixels; every configuration timed in {} interleaved rounds of {} warm-up and {} timed \
         frame(s): median of the {} timed frames. Times are the AO passes alone, in ms; the speed-up is full / the form, the median of \
         the per-round ratios.\n",
        r.width,
        r.height,
        r.scene,
        r.triangles,
        r.pattern,
        r.pattern,
        r.median_depth,
        r.schedule.rounds,
        r.schedule.warmup,
        r.schedule.frames,
        r.schedule.timed_frames()
    );
    let mut table = MarkdownTable::new(["technique".to_string(), "variant".into(), "k".into()].into_iter().chain(options.radius_px.iter().map(|px| format!("{px} px"))));
    let mip_states: &[bool] = if options.depth_mip { &[false, true] } else { &[false] };
    for &t in &options.techniques {
        for &v in options.variants.iter().filter(|v| v.applies_to(t)) {
            for (&k, &mip) in options.sizes.iter().flat_map(|k| mip_states.iter().map(move |m| (k, m))) {
                let times = options.radius_px.iter().map(|&px| {
                    let at = |variant: Variant| find_config(r, TapLayout::World, t, variant, k, Some(px), mip);
                    match (at(v), at(Variant::Full)) {
                        (Some(c), Some(f)) if v != Variant::Full => format!("{:.1} ({:.2}×)", c.ao_ms.median, speedup_per_round(f, c).median),
                        (Some(c), _) => format!("{:.1}", c.ao_ms.median),
                        _ => "–".into(),
                    }
                });
                table.row([t.to_string(), format!("{v}{}", if mip { " + MIP" } else { "" }), k.to_string()].into_iter().chain(times));
            }
        }
    }
    s.push_str(&table.finish());
    s
}

/// The depth MIP's table: each configuration's time without and with it, the cheaper forms'
/// speed-up over the full form when both have it, and what it changes in the image.
fn mip_markdown(r: &Table1Report, options: &Table1Options) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "\n### Depth MIP\n\nEach configuration timed without and with the depth MIP in the same rounds. With it, taps d ≥ 16 px from the centre \
         read level ⌊log2 d⌋ − 3 (at most {}) of a point-sampled copy of the G-buffer; the AO time includes the prefilter that builds it \
         (in parentheses). Speed-up: full / the form, both with the MIP (median of per-round ratios). Error: the final (blurred) AO with \
         the MIP against the same configuration without it, RMSE over covered pixels, and the pixels Yee's model calls visibly \
         different (of {}).\n",
        crate::ao::plan::DEPTH_MIP_LEVELS,
        r.width * r.height
    );
    let sweep = !options.radius_px.is_empty();
    let radii: Vec<Option<f32>> = if sweep { options.radius_px.iter().map(|&p| Some(p)).collect() } else { vec![None] };
    let sweep_column: &[&str] = if sweep { &["R f/z, px"] } else { &[] };
    let mut table = MarkdownTable::new(
        ["layout", "technique", "variant", "k"].iter().chain(sweep_column).chain(&["without, ms", "with, ms (prefilter)", "with / without", "speed-up with MIP", "RMSE", "Yee px"]),
    );
    let layouts: &[TapLayout] = if sweep { &[TapLayout::World] } else { &options.layouts };
    for &layout in layouts {
        for &t in &options.techniques {
            for &v in options.variants.iter().filter(|v| v.applies_to(t)) {
                for &k in &options.sizes {
                    for &px in &radii {
                        let (Some(off), Some(on)) = (find_config(r, layout, t, v, k, px, false), find_config(r, layout, t, v, k, px, true)) else { continue };
                        let prefilter = on.passes.iter().find(|p| p.pass == PassId::DepthMip).map_or(f64::NAN, |p| p.ms.median);
                        let speedup = match find_config(r, layout, t, Variant::Full, k, px, true) {
                            Some(full) if v != Variant::Full => {
                                let x = speedup_per_round(full, on);
                                format!("{:.2}× [{:.2}–{:.2}]", x.median, x.min, x.max)
                            }
                            _ => "–".into(),
                        };
                        // Without a measured error its two columns are one dash.
                        let err = on.mip_error.map_or(vec!["–".to_string()], |e| vec![format!("{:.4}", e.rmse), format!("{}{}", e.yee_failing_pixels, if e.yee_visible { " (visible)" } else { "" })]);
                        let cells = [layout.to_string(), t.to_string(), v.to_string(), k.to_string()].into_iter().chain(px.map(|p| p.to_string()));
                        let times = [format!("{:.1}", off.ao_ms.median), format!("{:.1} ({:.2})", on.ao_ms.median, prefilter), format!("{:.2}", on.ao_ms.median / off.ao_ms.median), speedup];
                        table.row(cells.chain(times).chain(err));
                    }
                }
            }
        }
    }
    s.push_str(&table.finish());
    s
}

/// The tables of what sets configurations apart besides the variant: the taps (G-buffer or a
/// compact depth chain, with each AO pass's floor where timed), the blurs, and the cross in one
/// pass against two — each against the first of its kind, measured in the same rounds.
fn variants_markdown(r: &Table1Report, options: &Table1Options) -> String {
    let mut s = String::new();
    let ms = |c: &ConfigResult| format!("{:.1} (min {:.1})", c.ao_ms.median, c.ao_ms.min);
    let mib = |b: u64| b as f64 / (1 << 20) as f64;
    let rows = || {
        options.layouts.iter().flat_map(move |&layout| {
            options.techniques.iter().flat_map(move |&t| {
                options.variants.iter().filter(move |v| v.applies_to(t)).flat_map(move |&v| options.sizes.iter().map(move |&k| (layout, t, v, k)))
            })
        })
    };
    let (tap0, blur0) = (options.tap_depths[0], options.blurs[0]);
    if options.tap_depths.len() > 1 {
        let _ = writeln!(
            s,
            "\n### What the taps read\n\nEach configuration timed with its taps reading each source in the same rounds: `gbuffer` (16 bytes a tap), or a \
             compact depth chain (`r32f` 4 bytes, `r16f` 2) that the `tap_depth` pass writes from the G-buffer first (its time is part of the AO \
             time, and in parentheses). AO ms: median (minimum); against {tap0}: the ratio of the medians and of the minima. Per AO pass: its \
             median ms, over its floor twin's where `--floors` timed them, and the size of the image its taps read. Memory: the AO passes' images and frame table (the G-buffer, {:.1} MiB, \
             not counted: every form reads its centres).\n",
            mib(r.width as u64 * r.height as u64 * 16)
        );
        let mut table = MarkdownTable::new([
            "layout".to_string(), "technique".into(), "variant".into(), "k".into(), "taps".into(), "AO ms".into(), "prefilter ms".into(), format!("vs {tap0} (median · min)"), "passes (ms, ÷ floor, tap image)".into(), "AO memory".into(),
        ]);
        for (layout, t, v, k) in rows() {
            let Some(base) = find_exact(r, layout, t, v, k, tap0, blur0, false) else { continue };
            for &tap in &options.tap_depths {
                let Some(c) = find_exact(r, layout, t, v, k, tap, blur0, false) else { continue };
                let prefilter = c.passes.iter().find(|p| p.pass == PassId::TapDepth).map_or("–".into(), |p| format!("{:.2}", p.ms.median));
                let passes: Vec<String> = c
                    .passes
                    .iter()
                    .filter(|p| p.pass.is_ao() && p.pass != PassId::TapDepth)
                    .map(|p| {
                        let floor = p.over_floor.map(|x| format!(" ({x:.2}×)")).unwrap_or_default();
                        format!("{} {:.1}{floor} on {:.1} MiB", p.pass, p.ms.median, mib(p.tap_image_bytes))
                    })
                    .collect();
                table.row([
                    layout.to_string(),
                    t.to_string(),
                    v.to_string(),
                    k.to_string(),
                    tap.to_string(),
                    ms(c),
                    prefilter,
                    format!("{:.3} · {:.3}", c.ao_ms.median / base.ao_ms.median, c.ao_ms.min / base.ao_ms.min),
                    passes.join(", "),
                    format!("{:.1} MiB", mib(c.ao_memory_bytes)),
                ]);
            }
        }
        s.push_str(&table.finish());
    }
    if options.blurs.len() > 1 {
        let _ = writeln!(
            s,
            "\n### The blurs\n\nEach configuration timed with each blur in the same rounds (taps: {tap0}): the blur's passes, median ms (minimum), and AO + \
             blur's speed-up over `full` with the same blur (ratio of minima · median of per-round ratios).\n"
        );
        let mut table = MarkdownTable::new(["layout", "technique", "variant", "k", "blur", "blur ms", "AO + blur ms", "speed-up with this blur"]);
        for (layout, t, v, k) in rows() {
            for &blur in &options.blurs {
                let Some(c) = find_exact(r, layout, t, v, k, tap0, blur, false) else { continue };
                let blur_ms: Vec<f64> = c.passes.iter().filter(|p| p.pass.is_blur()).map(|p| p.ms.median).collect();
                let blur_min: f64 = c.passes.iter().filter(|p| p.pass.is_blur()).map(|p| p.ms.min).sum();
                let speedup = match find_exact(r, layout, t, Variant::Full, k, tap0, blur, false) {
                    Some(f) if v != Variant::Full => {
                        let x = speed_up(f, c, true);
                        format!("{:.2}× · {:.2}×", x.of_minima, x.per_round.median)
                    }
                    _ => "–".into(),
                };
                table.row([
                    layout.to_string(),
                    t.to_string(),
                    v.to_string(),
                    k.to_string(),
                    blur.to_string(),
                    format!("{:.2} (min {blur_min:.2})", blur_ms.iter().sum::<f64>()),
                    format!("{:.1} (min {:.1})", c.ao_blur_ms.median, c.ao_blur_ms.min),
                    speedup,
                ]);
            }
        }
        s.push_str(&table.finish());
    }
    if options.ao_scales.len() > 1 {
        let _ = writeln!(
            s,
            "\n### Half resolution\n\nEach configuration timed with its AO at the G-buffer's resolution and at half its width and height (`--ao-scale 1/2`) \
             in the same rounds (taps: {tap0}, blur: {blur0}): at half resolution a downsample pass picks one G-buffer texel of each 2 × 2 block, \
             the AO passes and the blur run over a quarter of the pixels, and an upsample pass writes the full-size AO; the downsample and the \
             upsample count as AO passes (without them there is no full-size AO). AO ms and AO + blur ms: median (minimum); full / half: the \
             ratio of the minima · the median of the per-round ratios.\n"
        );
        let mut table = MarkdownTable::new(["layout", "technique", "variant", "k", "AO ms at 1", "AO ms at 1/2", "downsample · upsample ms", "AO 1 / 1/2", "AO + blur ms at 1 · 1/2", "AO + blur 1 / 1/2", "AO memory 1 · 1/2"]);
        let pass_ms = |c: &ConfigResult, id: PassId| c.passes.iter().find(|p| p.pass == id).map_or(f64::NAN, |p| p.ms.median);
        for (layout, t, v, k) in rows() {
            let Some(full) = find_exact(r, layout, t, v, k, tap0, blur0, false) else { continue };
            for &scale in options.ao_scales.iter().filter(|&&s| s != AoScale::Full) {
                let Some(half) = find_at_scale(r, layout, t, v, k, tap0, blur0, false, scale, false) else { continue };
                let (ao, blurred) = (speed_up(full, half, false), speed_up(full, half, true));
                table.row([
                    layout.to_string(),
                    t.to_string(),
                    v.to_string(),
                    k.to_string(),
                    ms(full),
                    ms(half),
                    format!("{:.2} · {:.2}", pass_ms(half, PassId::AoDownsample), pass_ms(half, PassId::AoUpsample)),
                    format!("{:.2}× · {:.2}×", ao.of_minima, ao.per_round.median),
                    format!("{:.1} · {:.1}", full.ao_blur_ms.median, half.ao_blur_ms.median),
                    format!("{:.2}× · {:.2}×", blurred.of_minima, blurred.per_round.median),
                    format!("{:.1} · {:.1} MiB", mib(full.ao_memory_bytes), mib(half.ao_memory_bytes)),
                ]);
            }
        }
        s.push_str(&table.finish());
    }
    if options.deinterleave {
        let _ = writeln!(
            s,
            "\n### Deinterleaved taps\n\nEach configuration timed with its taps interleaved and deinterleaved (`--deinterleave`: each pixel's taps on \
             its own layer of the {m}×{m} pattern, read from the compact depth image split into its layers by the `tap_depth` pass, which counts as an \
             AO pass) in the same rounds (taps: {tap0}, blur: {blur0}). ns/tap: the estimator passes' median time per tap per pixel (the prefilter \
             left out), interleaved → deinterleaved; AO ms: median (minimum); interleaved / deinterleaved: the ratio of the minima · the median \
             of the per-round ratios; speed-up over `full`: AO + blur, `full` interleaved against this form, ratio of minima.\n",
            m = r.pattern
        );
        let mut table = MarkdownTable::new(["layout", "technique", "variant", "k", "ns/tap", "AO ms", "interleaved / deinterleaved", "AO + blur over `full`: interleaved · deinterleaved"]);
        let ns = |c: &ConfigResult| {
            let passes: Vec<_> = c.passes.iter().filter(|p| p.pass.is_ao() && p.taps_per_pixel > 0 && p.pass != PassId::TapDepth).collect();
            passes.iter().map(|p| p.ns_per_tap * p.taps_per_pixel as f64).sum::<f64>() / passes.iter().map(|p| p.taps_per_pixel as f64).sum::<f64>()
        };
        for (layout, t, v, k) in rows() {
            let (Some(il), Some(di)) = (find_exact(r, layout, t, v, k, tap0, blur0, false), find_at_scale(r, layout, t, v, k, tap0, blur0, false, AoScale::Full, true)) else { continue };
            let x = speed_up(il, di, false);
            let over_full = match find_exact(r, layout, t, Variant::Full, k, tap0, blur0, false) {
                Some(f) if v != Variant::Full => format!("{:.2}× · {:.2}×", speed_up(f, il, true).of_minima, speed_up(f, di, true).of_minima),
                _ => "–".into(),
            };
            table.row([
                layout.to_string(),
                t.to_string(),
                v.to_string(),
                k.to_string(),
                format!("{:.3} → {:.3}", ns(il), ns(di)),
                format!("{} → {}", ms(il), ms(di)),
                format!("{:.2}× · {:.2}×", x.of_minima, x.per_round.median),
                over_full,
            ]);
        }
        s.push_str(&table.finish());
    }
    if options.bent_normals {
        let _ = writeln!(
            s,
            "\n### The bent normal's cost\n\nEach configuration of a technique with a bent normal timed computing it and without, in the same \
             rounds (taps: {tap0}, blur: {blur0}): the AO passes write the bent normal beside the AO (glsl/include/bent.glsl) and the blur \
             filters it too. ms: median (minimum), without → with; with / without: the ratio of the minima · the median of the per-round \
             ratios; memory: the AO passes' images, without → with.\n"
        );
        let mut table = MarkdownTable::new(["layout", "technique", "variant", "k", "AO ms", "AO: with / without", "AO + blur ms", "AO + blur: with / without", "memory"]);
        for (layout, t, v, k) in rows().filter(|row| row.1.kind().bent_normal) {
            let Some(plain) = find_exact(r, layout, t, v, k, tap0, blur0, false) else { continue };
            let Some(bent) = r.results.iter().find(|c| {
                c.bent_normals && c.layout == layout && c.technique == t && c.variant == v && c.size == k && c.radius_px.is_none() && !c.depth_mip && c.tap_depth == tap0 && c.blur == blur0 && !c.two_pass_cross && !c.deinterleave
            }) else {
                continue;
            };
            let (ao, blurred) = (speed_up(bent, plain, false), speed_up(bent, plain, true));
            table.row([
                layout.to_string(),
                t.to_string(),
                v.to_string(),
                k.to_string(),
                format!("{} → {}", ms(plain), ms(bent)),
                format!("{:.2}× · {:.2}×", ao.of_minima, ao.per_round.median),
                format!("{:.1} → {:.1} (min {:.1} → {:.1})", plain.ao_blur_ms.median, bent.ao_blur_ms.median, plain.ao_blur_ms.min, bent.ao_blur_ms.min),
                format!("{:.2}× · {:.2}×", blurred.of_minima, blurred.per_round.median),
                format!("{:.1} → {:.1} MiB", mib(plain.ao_memory_bytes), mib(bent.ao_memory_bytes)),
            ]);
        }
        s.push_str(&table.finish());
    }
    if options.two_pass_cross {
        let _ = writeln!(
            s,
            "\n### The cross in one pass against two\n\nThe cross forms as one kernel walking both lines (`ao_cross`) and as the two passes \
             they ran as before (pass 1's line, or its polar sums, through an image), timed in the same rounds (taps: {tap0}). AO ms: median \
             (minimum); one / two: the ratio of the medians and of the minima; memory: the AO passes' images and frame table, `full`'s beside.\n"
        );
        let mut table = MarkdownTable::new(["layout", "technique", "variant", "k", "one pass, ms", "two passes, ms", "one / two (median · min)", "memory one / two", "full's memory"]);
        for (layout, t, v, k) in rows().filter(|row| row.2.is_cross()) {
            let (Some(one), Some(two)) = (find_exact(r, layout, t, v, k, tap0, blur0, false), find_exact(r, layout, t, v, k, tap0, blur0, true)) else { continue };
            let full = find_exact(r, layout, t, Variant::Full, k, tap0, blur0, false).map_or("–".into(), |f| format!("{:.1} MiB", mib(f.ao_memory_bytes)));
            table.row([
                layout.to_string(),
                t.to_string(),
                v.to_string(),
                k.to_string(),
                ms(one),
                ms(two),
                format!("{:.3} · {:.3}", one.ao_ms.median / two.ao_ms.median, one.ao_ms.min / two.ao_ms.min),
                format!("{:.1} / {:.1} MiB", mib(one.ao_memory_bytes), mib(two.ao_memory_bytes)),
                full,
            ]);
        }
        s.push_str(&table.finish());
    }
    s
}

/// The speed-up full / separable in each round, from each configuration's median of that round.
fn speedup_per_round(full: &ConfigResult, separable: &ConfigResult) -> Spread {
    let ratios: Vec<f64> = full.ao_ms_per_round.iter().zip(&separable.ao_ms_per_round).map(|(f, s)| f / s).collect();
    Spread::of(&ratios)
}

/// table1.csv: a [`CsvRow`] per configuration.
pub(super) fn csv(r: &Table1Report) -> Result<String> {
    csv_text(r.results.iter().map(CsvRow::of))
}

/// A row of table1.csv: a configuration and its times, rounded as the columns have them.
#[derive(Serialize)]
pub struct CsvRow {
    pub layout: TapLayout,
    pub technique: Technique,
    pub variant: Variant,
    pub size: u32,
    pub radius: Shown<f32>,
    pub radius_px: Option<Shown<f32>>,
    pub depth_mip: bool,
    pub tap_depth: TapDepth,
    pub blur: BlurKind,
    pub two_pass_cross: bool,
    pub ao_scale: AoScale,
    pub deinterleave: bool,
    pub bent_normals: bool,
    pub ao_ms_median: Fixed<4>,
    pub ao_ms_min: Fixed<4>,
    pub ao_ms_max: Fixed<4>,
    pub ao_blur_ms_median: Fixed<4>,
    pub ao_blur_ms_min: Fixed<4>,
    pub ao_memory_bytes: u64,
}

impl CsvRow {
    fn of(c: &ConfigResult) -> CsvRow {
        CsvRow {
            layout: c.layout,
            technique: c.technique,
            variant: c.variant,
            size: c.size,
            radius: Shown(c.radius),
            radius_px: c.radius_px.map(Shown),
            depth_mip: c.depth_mip,
            tap_depth: c.tap_depth,
            blur: c.blur,
            two_pass_cross: c.two_pass_cross,
            ao_scale: c.ao_scale,
            deinterleave: c.deinterleave,
            bent_normals: c.bent_normals,
            ao_ms_median: Fixed(c.ao_ms.median),
            ao_ms_min: Fixed(c.ao_ms.min),
            ao_ms_max: Fixed(c.ao_ms.max),
            ao_blur_ms_median: Fixed(c.ao_blur_ms.median),
            ao_blur_ms_min: Fixed(c.ao_blur_ms.min),
            ao_memory_bytes: c.ao_memory_bytes,
        }
    }
}
