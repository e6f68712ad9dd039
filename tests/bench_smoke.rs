//! The benchmark's code path at a tiny size and one frame, so that it cannot rot. (Timings are
//! measured by the benchmark itself, never asserted here.)

mod common;

use common::{Gpu, Scratch};
use sepao::experiments::report::Report;
use sepao::experiments::table1::{run, Table1Options, Table1Report};
use sepao::ao::PassId;
use sepao::progress::Silent;
use sepao::scene::Scene;
use sepao::{TapLayout, Technique, Variant};

/// Runs Table 1 on the default scene under the validation layer and writes its report to `out`.
fn table1(options: &Table1Options, out: &std::path::Path) -> Table1Report {
    let device = Gpu::new();
    let scene = Scene::load("default").unwrap();
    let report = run(&device, &scene, options, &Silent).expect("table1");
    report.write(out).expect("write the report");
    report
}

#[test]
fn table1_runs_end_to_end_and_writes_its_three_files() {
    let out = Scratch::new("bench-smoke");
    let options = Table1Options {
        width: 40,
        height: 30,
        sizes: vec![3, 5],
        rounds: 2,
        frames: 1,
        warmup: 0,
        plot: true,
        ..Table1Options::default()
    };
    let report = table1(&options, &out);
    assert_eq!(report.results.len(), 2 * Technique::ALL.len() * 2 * TapLayout::ALL.len());
    for r in &report.results {
        assert_eq!(r.ao_ms_per_round.len(), 2, "one median per round");
        assert!(r.ao_ms.median > 0.0 && r.ao_ms.median.is_finite());
        assert!(r.ao_memory_bytes > 0);
        // gbuffer, the compact taps' prefilter, AO pass(es), the separable blur's two
        let expected_passes = if r.variant == Variant::Full { 5 } else { 6 };
        assert_eq!(r.passes.len(), expected_passes, "{:?}", r.passes);
    }
    // The separable form needs the pass-1 image the full form does not.
    let mem = |v| report.results.iter().find(|r| r.variant == v && r.technique == Technique::Crytek && r.size == 3).unwrap().ao_memory_bytes;
    assert!(mem(Variant::Separable) > mem(Variant::Full));

    let csv = std::fs::read_to_string(out.join("table1.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("layout,technique,variant,size,radius,radius_px,depth_mip,tap_depth,blur,two_pass_cross,ao_scale,deinterleave,bent_normals,ao_ms_median,ao_ms_min,ao_ms_max,ao_blur_ms_median,ao_blur_ms_min,ao_memory_bytes"));
    assert_eq!(lines.count(), 2 * Technique::ALL.len() * 2 * TapLayout::ALL.len());
    let md = std::fs::read_to_string(out.join("table1.md")).unwrap();
    assert!(md.contains("| 5 | 5×5 / no |") && md.contains("| 5 | 5×2 / yes |"), "{md}");
    // Both layouts, and the paper's figures only beside the layout it measured (pixel).
    let (world, pixel) = md.split_at(md.find("### Pixel layout").expect("a pixel-layout section"));
    assert!(world.contains("### World layout") && !world.contains("(3.2 ms)"), "{md}");
    assert!(pixel.contains("(3.2 ms)"), "{md}");
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("table1.json")).unwrap()).unwrap();
    assert_eq!(json["results"].as_array().unwrap().len(), 2 * Technique::ALL.len() * 2 * TapLayout::ALL.len());
    assert!(json["device"]["name"].is_string());
    let plot = image::open(out.join("time_vs_size.png")).expect("time_vs_size.png");
    assert!(plot.width() > 100 && plot.height() > 100);
}

/// What Table 1 calls a configuration's AO time is the sum of the passes it names: the compact
/// taps' prefilter and the estimator's passes (not the G-buffer, not the blur); with the blur,
/// those and the blur's two passes; the frame, every pass. With one round of one timed frame
/// each figure is that frame's, so the sums are exact, and the passes are named here by hand,
/// per variant (Crytek: the full grid, the cell transport's two lines).
#[test]
fn the_ao_time_is_the_sum_of_the_passes_it_names() {
    let out = Scratch::new("bench-sums");
    let options = Table1Options {
        width: 40,
        height: 30,
        sizes: vec![5],
        techniques: vec![Technique::Crytek],
        layouts: vec![TapLayout::World],
        rounds: 1,
        frames: 1,
        warmup: 0,
        ..Table1Options::default()
    };
    let report = table1(&options, &out);
    assert_eq!(report.results.len(), 2);
    for r in &report.results {
        let estimator: &[PassId] = match r.variant {
            Variant::Full => &[PassId::AoFull],
            Variant::Separable => &[PassId::AoLineX, PassId::AoTransportY],
            other => panic!("an unexpected variant {other}"),
        };
        let ms = |id: PassId| r.passes.iter().find(|p| p.pass == id).unwrap_or_else(|| panic!("{}: no {id} pass in {:?}", r.variant, r.passes)).ms.median;
        let sum = |ids: &[PassId]| ids.iter().map(|&id| ms(id)).sum::<f64>();
        let ao = ms(PassId::TapDepth) + sum(estimator);
        let blur = sum(&[PassId::AoBlurX, PassId::AoBlurY]);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
        assert!(ao > 0.0 && blur > 0.0, "{r:?}");
        assert!(close(r.ao_ms.median, ao), "{}: AO {} ms, its passes {ao} ms", r.variant, r.ao_ms.median);
        assert!(close(r.ao_blur_ms.median, ao + blur), "{}: AO + blur {} ms, its passes {} ms", r.variant, r.ao_blur_ms.median, ao + blur);
        assert!(close(r.frame_ms.median, ms(PassId::Gbuffer) + ao + blur), "{}: frame {} ms", r.variant, r.frame_ms.median);
        assert_eq!(r.ao_ms_per_round, [r.ao_ms.median], "one round, its one frame");
    }
}

/// `--radius-px` with `--depth-mip`: every configuration at each radius, without and with the
/// MIP, R scaled with the pixels asked for, the MIP's prefilter timed as its own pass and its
/// error measured; the sweep's table, the MIP's table and the plot written.
#[test]
fn the_radius_sweep_with_the_depth_mip_runs_end_to_end() {
    let out = Scratch::new("bench-radius");
    let options = Table1Options {
        width: 48,
        height: 36,
        sizes: vec![5],
        techniques: vec![Technique::Crytek, Technique::Hbao],
        variants: vec![Variant::Full, Variant::Separable],
        radius_px: vec![4.0, 32.0],
        depth_mip: true,
        // the G-buffer taps, whose MIP is the depth_mip pass (a compact chain carries the levels itself)
        tap_depths: vec![sepao::TapDepth::Gbuffer],
        rounds: 2,
        frames: 1,
        warmup: 0,
        plot: true,
        ..Table1Options::default()
    };
    let report = table1(&options, &out);
    assert_eq!(report.results.len(), 2 * 2 * 2 * 2);
    for r in &report.results {
        assert_eq!(r.layout, TapLayout::World, "a radius sweep runs in the world layout");
        let px = r.radius_px.expect("a swept radius");
        let other = report.results.iter().find(|o| o.radius_px != Some(px)).unwrap();
        let ratio = r.radius / other.radius;
        assert!((ratio - px / other.radius_px.unwrap()).abs() < 1e-4, "R does not scale with the pixels asked for: {ratio}");
        let has_prefilter = r.passes.iter().any(|p| p.pass == PassId::DepthMip);
        assert_eq!(has_prefilter, r.depth_mip, "{:?}", r.passes);
        match (r.depth_mip, r.mip_error) {
            (true, Some(e)) => assert!(e.rmse.is_finite() && e.rmse >= 0.0),
            (false, None) => {}
            other => panic!("MIP error {other:?}"),
        }
    }
    let md = std::fs::read_to_string(out.join("table1.md")).unwrap();
    assert!(md.contains("## Cost against radius") && md.contains("| 4 px | 32 px |") && md.contains("separable + MIP"), "{md}");
    assert!(md.contains("### Depth MIP") && md.contains("| world | hbao | separable | 5 | 32 |"), "{md}");
    let plot = image::open(out.join("time_vs_radius.png")).expect("time_vs_radius.png");
    assert!(plot.width() > 100 && plot.height() > 100);
}

#[test]
fn a_radius_that_is_not_a_positive_number_of_pixels_is_refused_before_any_device_opens() {
    let scene = Scene::load("default").unwrap();
    for bad in [0.0, -8.0, f32::NAN, f32::INFINITY] {
        let options = Table1Options { radius_px: vec![16.0, bad], ..Table1Options::default() };
        // what the command line calls before it opens a device
        let err = options.check(&scene).expect_err("a bad radius").to_string();
        assert!(err.contains("--radius-px") && err.contains("positive number of pixels"), "{bad}: {err}");
    }
}

/// `--floors`: every AO pass timed beside its floor twin in the same rounds; the blur and the
/// G-buffer have none; the per-pass table carries the ratio.
#[test]
fn table1_with_floors_times_each_ao_pass_beside_its_floor() {
    let out = Scratch::new("bench-floors");
    let options = Table1Options {
        width: 40,
        height: 30,
        sizes: vec![5],
        layouts: vec![TapLayout::World],
        floors: true,
        rounds: 2,
        frames: 1,
        warmup: 0,
        ..Table1Options::default()
    };
    let report = table1(&options, &out);
    assert_eq!(report.results.len(), Technique::ALL.len() * 2, "the floor twins are not results of their own");
    for r in &report.results {
        for p in &r.passes {
            // the estimator's passes; the prefilters, like the blur, have no floor twin
            let ao_pass = p.pass.is_ao() && p.pass != PassId::TapDepth && p.pass != PassId::DepthMip;
            assert_eq!(p.floor_ms.is_some(), ao_pass, "{}: {p:?}", r.variant);
            assert_eq!(p.over_floor.is_some(), p.floor_ms.is_some(), "{}: {p:?}", r.variant);
            if let (Some(f), Some(x)) = (p.floor_ms, p.over_floor) {
                assert!(f > 0.0 && f.is_finite() && (x - p.ms.median / f).abs() < 1e-9, "{p:?}");
            }
        }
    }
    let md = std::fs::read_to_string(out.join("table1.md")).unwrap();
    assert!(md.contains("| floor ms | ÷ floor |"), "{md}");
}

/// `--bent-normals` times each configuration of a technique with a bent normal twice, without
/// and with it, in the same rounds, the others once; table1.md gains the bent normal's cost, one
/// row per pair, and the bent normal's images add to the AO's memory.
#[test]
fn table1_times_the_bent_normal_beside_each_configuration() {
    let out = Scratch::new("bench-bent");
    let options = Table1Options {
        width: 40,
        height: 30,
        sizes: vec![5],
        techniques: vec![Technique::Hbao, Technique::Gtao],
        variants: vec![Variant::Full, Variant::SeparableNaive],
        layouts: vec![TapLayout::World],
        rounds: 2,
        frames: 1,
        warmup: 0,
        bent_normals: true,
        ..Table1Options::default()
    };
    let report = table1(&options, &out);
    let count = |t: Technique, bent: bool| report.results.iter().filter(|r| r.technique == t && r.bent_normals == bent).count();
    assert_eq!((count(Technique::Hbao, false), count(Technique::Hbao, true)), (2, 0));
    assert_eq!((count(Technique::Gtao, false), count(Technique::Gtao, true)), (2, 2));
    for variant in [Variant::Full, Variant::SeparableNaive] {
        let memory = |bent| report.results.iter().find(|r| r.technique == Technique::Gtao && r.variant == variant && r.bent_normals == bent).unwrap().ao_memory_bytes;
        assert!(memory(true) > memory(false), "{variant}: the bent normal's images");
    }
    let md = std::fs::read_to_string(out.join("table1.md")).unwrap();
    let section = &md[md.find("### The bent normal's cost").expect("the bent normal's section")..];
    let rows = section.lines().filter(|l| l.starts_with("| world | gtao |")).count();
    assert_eq!(rows, 2, "{section}");
    assert!(!section.contains("| hbao |"), "{section}");
}
