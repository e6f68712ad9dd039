//! The accuracy tooling end to end: `tradeoff` at a tiny size writes its files with a Pareto
//! frontier, and `compare` reports every metric for two image files.

mod common;

use common::{sepao, Scratch};

use sepao::{Technique, Variant};

#[test]
fn tradeoff_writes_table_csv_and_plot() {
    let dir = Scratch::new("tradeoff");
    let cache = dir.join("cache");
    let args = [
        "tradeoff", "--sizes", "3", "--width", "40", "--height", "30", "--rounds", "2", "--frames", "1", "--warmup", "0", "--rays", "64", "--quiet",
        "--validation", "--cache", cache.to_str().unwrap(), "--out", dir.to_str().unwrap(),
    ];
    let o = sepao(&args);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(!stderr.contains("vulkan:"), "validation messages:\n{stderr}");
    let csv = std::fs::read_to_string(dir.join("tradeoff.csv")).unwrap();
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    for column in [
        "technique", "variant", "size", "ao_blur_ms", "ao_blur_ms_mad", "rmse_vs_full", "yee_failing_pixels_vs_full", "rmse_vs_own_reference", "rmse_vs_own_reference_mad",
        "rmse_vs_depth_truth", "rmse_vs_mesh_truth", "rmse_vs_mesh_truth_mad", "flip_vs_mesh_truth", "pareto_own", "pareto_mesh", "ao_scale",
        "rmse_vs_full_at_edges", "rmse_vs_full_off_edges",
    ] {
        assert!(header.split(',').any(|c| c == column), "missing column {column}: {header}");
    }
    let rows: Vec<&str> = lines.collect();
    let configs: usize = Technique::ALL.iter().map(|&t| Variant::all_for(t).count()).sum();
    assert_eq!(rows.len(), configs);
    // Each frontier is a staircase (the rule itself is tested on known cases beside it, in
    // tradeoff::frontier): sorted by time neighbours are apart by more than their spreads, in
    // time and in error, and the most accurate row is on it or within both errors' spreads of a
    // faster row on it. Checked on the JSON's full precision.
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("tradeoff.json")).unwrap()).unwrap();
    let report_rows = json["rows"].as_array().unwrap();
    assert_eq!(report_rows.len(), configs);
    assert_eq!(json["schedule"]["rounds"], 2);
    let time = |r: &serde_json::Value| r["ao_blur_ms"]["median"].as_f64().unwrap();
    let spread = |r: &serde_json::Value| r["ao_blur_ms"]["mad"].as_f64().unwrap();
    assert_eq!(json["error_frames"], 8);
    for (error, mark) in [("rmse_vs_own_reference", "pareto_own"), ("rmse_vs_mesh_truth", "pareto_mesh")] {
        let error_mad = format!("{error}_mad");
        let (e, d) = (|r: &serde_json::Value| r[error].as_f64().unwrap(), |r: &serde_json::Value| r[error_mad.as_str()].as_f64().unwrap());
        let mut on: Vec<&serde_json::Value> = report_rows.iter().filter(|r| r[mark] == true).collect();
        on.sort_by(|a, b| time(a).total_cmp(&time(b)));
        assert!(!on.is_empty(), "{mark}: empty frontier");
        for w in on.windows(2) {
            let (a, b) = (w[0], w[1]);
            // (an exact tie of time and error keeps both: neither dominates the other)
            if time(a) == time(b) && a[error] == b[error] {
                continue;
            }
            assert!(e(b) < e(a) - d(a) - d(b), "{mark}: errors must fall by more than their spreads along the frontier: {a} then {b}");
            assert!(time(b) > time(a) + spread(a) + spread(b), "{mark}: frontier neighbours within noise: {a} then {b}");
        }
        let best = report_rows.iter().min_by(|a, b| e(a).total_cmp(&e(b)).then(time(a).total_cmp(&time(b)))).unwrap();
        let as_good_and_faster = on.iter().any(|f| time(f) < time(best) && e(best) >= e(f) - d(f) - d(best));
        assert!(best[mark] == true || as_good_and_faster, "{mark}: the most accurate row must be on the frontier or as good within noise as a faster one on it");
    }
    // `--from` measures nothing and derives the frontiers again: a stored report with every mark
    // cleared gets the same marks back.
    let mut cleared = json.clone();
    for r in cleared["rows"].as_array_mut().unwrap() {
        for mark in ["pareto_own", "pareto_own_in_technique", "pareto_mesh"] {
            r[mark] = serde_json::Value::Bool(false);
        }
    }
    let stored = dir.join("cleared.json");
    std::fs::write(&stored, serde_json::to_string(&cleared).unwrap()).unwrap();
    let again = dir.join("again");
    let o = sepao(&["tradeoff", "--from", stored.to_str().unwrap(), "--quiet", "--out", again.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let remarked: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(again.join("tradeoff.json")).unwrap()).unwrap();
    assert_eq!(remarked, json, "the frontiers derived again differ from the run's");
    assert!(image::open(again.join("tradeoff.png")).is_ok());
    // And it refuses measurement options, which it would ignore.
    let o = sepao(&["tradeoff", "--from", stored.to_str().unwrap(), "--sizes", "5"]);
    assert!(!o.status.success());
    assert!(image::open(dir.join("tradeoff.png")).is_ok());
    // The references were cached (mesh truth, two depth truths, an own reference per technique): a second
    // run reads them back.
    assert_eq!(std::fs::read_dir(&cache).unwrap().count(), 3 + Technique::ALL.len());
    let o = sepao(&args);
    assert!(o.status.success());
    assert_eq!(std::fs::read_dir(&cache).unwrap().count(), 3 + Technique::ALL.len());
}

/// `tradeoff --presets` runs every technique and variant at the size its preset maps it to, and
/// says so in its rows.
#[test]
fn tradeoff_runs_at_presets() {
    let dir = Scratch::new("tradeoff-presets");
    let cache = dir.join("cache");
    let args = [
        "tradeoff", "--presets", "low,high", "--width", "24", "--height", "18", "--rounds", "1", "--frames", "1", "--warmup", "0", "--rays", "16", "--quiet",
        "--validation", "--cache", cache.to_str().unwrap(), "--out", dir.to_str().unwrap(),
    ];
    let o = sepao(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("tradeoff.json")).unwrap()).unwrap();
    let rows = json["rows"].as_array().unwrap();
    let configs: usize = Technique::ALL.iter().map(|&t| Variant::all_for(t).count()).sum();
    assert_eq!(rows.len(), 2 * configs);
    // (technique, variant, preset) → (k, samples a pixel), worked out by hand from the taps of
    // each form: Crytek's full grid k², its polar cross 2 (k - 1), one line of 2k taps and the
    // centre 2k + 1; HBAO's full star k (k - 1), its naive cross 2 (k - 1), its 2k line 2k (no
    // centre tap). Low asks for 4 samples, High for 18; the smaller k wins a tie.
    let expected = [
        ("crytek", "full", "low", 3, 9),
        ("crytek", "cross-polar", "low", 3, 4),
        ("crytek", "single-axis-2k", "low", 3, 7),
        ("crytek", "full", "high", 5, 25),
        ("crytek", "cross-polar", "high", 9, 16),
        ("crytek", "single-axis-2k", "high", 9, 19),
        ("hbao", "full", "high", 5, 20),
        ("hbao", "cross-naive", "high", 9, 16),
        ("hbao", "single-axis-2k", "high", 9, 18),
    ];
    for (technique, variant, preset, k, spp) in expected {
        let row = rows.iter().find(|r| r["technique"] == technique && r["variant"] == variant && r["preset"] == preset).unwrap_or_else(|| panic!("no row {technique} {variant} {preset}"));
        assert_eq!((row["size"].as_u64(), row["samples_per_pixel"].as_u64()), (Some(k), Some(spp)), "{technique} {variant} {preset}");
    }
    for r in rows {
        assert!(r["preset"].is_string() && r["samples_per_pixel"].as_u64().unwrap() > 0, "{r}");
    }
}

#[test]
fn compare_reports_every_metric_and_writes_the_difference() {
    let dir = Scratch::new("compare");
    std::fs::create_dir_all(&dir).unwrap();
    let (w, h) = (64u32, 48u32);
    let a = image::GrayImage::from_fn(w, h, |x, _| image::Luma([(x * 3) as u8 + 40]));
    let b = image::GrayImage::from_fn(w, h, |x, y| image::Luma([if x > 40 && y > 20 { 250 } else { (x * 3) as u8 + 40 }]));
    a.save(dir.join("a.png")).unwrap();
    b.save(dir.join("b.png")).unwrap();
    let diff = dir.join("diff.png");
    let o = sepao(&["compare", dir.join("a.png").to_str().unwrap(), dir.join("b.png").to_str().unwrap(), "--diff", diff.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in ["rmse", "psnr_db", "ssim", "flip", "yee_failing_pixels", "yee_visible"] {
        assert!(!report[key].is_null(), "missing {key}");
    }
    // The difference is visible (over the 100-pixel threshold), and only where the images differ:
    // the changed block, give or take the pyramid's reach at its border.
    let failing = report["yee_failing_pixels"].as_u64().unwrap();
    assert_eq!(report["yee_visible"], true);
    let d = image::open(&diff).unwrap().to_luma8();
    let black = |x: u32, y: u32| d.get_pixel(x, y).0[0] == 0;
    let inside = (0..w).flat_map(|x| (0..h).map(move |y| (x, y))).filter(|&(x, y)| x > 40 && y > 20 && black(x, y)).count() as u64;
    let far_outside = (0..w).flat_map(|x| (0..h).map(move |y| (x, y))).filter(|&(x, y)| (x < 30 || y < 10) && black(x, y)).count();
    assert_eq!(inside, failing, "every failing pixel lies in the changed block");
    assert!(failing > 100);
    assert_eq!(far_outside, 0, "unchanged pixels are white");
    // Different sizes are a clear error.
    image::GrayImage::new(8, 8).save(dir.join("small.png")).unwrap();
    let o = sepao(&["compare", dir.join("a.png").to_str().unwrap(), dir.join("small.png").to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("same size"));
}

#[test]
fn figures_writes_the_three_figures() {
    let dir = Scratch::new("figures");
    let o = sepao(&["figures", "--width", "48", "--height", "36", "--size", "5", "--validation", "--out", dir.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(!stderr.contains("vulkan:"), "validation messages:\n{stderr}");
    for (name, columns) in [("fig2_frames.png", 3), ("fig3_axes.png", 3), ("fig4_perceptual.png", 6)] {
        let img = image::open(dir.join(name)).unwrap();
        assert_eq!(img.width(), columns * 48, "{name}");
        assert!(img.height() > 3 * 36, "{name}: three rows, one per technique");
    }
}

#[test]
fn ablation_writes_its_table_json_and_every_variants_image() {
    let dir = Scratch::new("ablation");
    let o = sepao(&["ablation", "--width", "48", "--height", "36", "--size", "5", "--out", dir.to_str().unwrap(), "--validation"]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "ablation failed:\n{stderr}");
    assert!(!stderr.contains("vulkan:"), "validation messages:\n{stderr}");
    let md = std::fs::read_to_string(dir.join("ablation.md")).unwrap();
    let rows: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("ablation.json")).unwrap()).unwrap();
    let expected: Vec<(Technique, Variant)> = Technique::ALL.iter().flat_map(|&t| Variant::all_for(t).map(move |v| (t, v))).collect();
    assert_eq!(rows.as_array().unwrap().len(), expected.len());
    for (t, v) in expected {
        assert!(md.contains(&format!("| {t} | {v} |")), "{t} {v} missing from the table:\n{md}");
        let png = image::open(dir.join(format!("{t}_{v}.png"))).unwrap_or_else(|e| panic!("{t}_{v}.png: {e}"));
        assert_eq!((png.width(), png.height()), (48, 36));
    }
}

/// `--ao-scales 1,1/2 --deinterleave` runs every configuration at both resolutions, each also
/// deinterleaved, the errors against full-resolution interleaved `full`: its own row reads 0, at
/// 1/2 or deinterleaved more than 0, and every row has its error at and off the edges.
#[test]
fn tradeoff_sweeps_the_ao_scale_against_full_resolution_full() {
    let dir = Scratch::new("tradeoff-scales");
    let cache = dir.join("cache");
    let args = [
        "tradeoff", "--sizes", "3", "--techniques", "crytek", "--ao-scales", "1,1/2", "--deinterleave", "--width", "40", "--height", "30", "--rounds", "1", "--frames", "1", "--warmup", "0",
        "--rays", "16", "--error-frames", "1", "--quiet", "--validation", "--cache", cache.to_str().unwrap(), "--out", dir.to_str().unwrap(),
    ];
    let o = sepao(&args);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("tradeoff.json")).unwrap()).unwrap();
    let rows = json["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 4 * Variant::all_for(Technique::Crytek).count());
    let full = |scale: &str, deinterleave: bool| {
        rows.iter().find(|r| r["variant"] == "full" && r["ao_scale"] == scale && r["deinterleave"] == deinterleave).unwrap_or_else(|| panic!("full at {scale}"))
    };
    assert_eq!(full("1", false)["rmse_vs_full"].as_f64(), Some(0.0));
    for (scale, deinterleave) in [("1/2", false), ("1", true), ("1/2", true)] {
        assert!(full(scale, deinterleave)["rmse_vs_full"].as_f64().unwrap() > 0.0, "equals interleaved full resolution: {}", full(scale, deinterleave));
    }
    for r in rows {
        assert!(r["rmse_vs_full_at_edges"].is_f64() && r["rmse_vs_full_off_edges"].is_f64(), "{r}");
    }
    let markdown = std::fs::read_to_string(dir.join("tradeoff.md")).unwrap();
    assert!(markdown.contains("| full at 1/2 |") && markdown.contains("| full at 1/2 deinterleaved |"), "the rows are not named so:\n{markdown}");
}
