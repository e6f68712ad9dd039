//! The accuracy tooling end to end: `tradeoff` at a tiny size writes its files with a Pareto
//! frontier, and `compare` reports every metric for two image files.

use sepao::{Technique, Variant};
use std::process::Command;

fn sepao(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_sepao")).args(args).output().unwrap()
}

#[test]
fn tradeoff_writes_table_csv_and_plot() {
    let dir = std::env::temp_dir().join(format!("sepao-tradeoff-{}", std::process::id()));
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
        "technique", "variant", "size", "ao_blur_ms", "ao_blur_ms_mad", "rmse_vs_full", "yee_failing_pixels_vs_full", "rmse_vs_own_reference", "rmse_vs_depth_truth",
        "rmse_vs_mesh_truth", "flip_vs_mesh_truth", "pareto_own", "pareto_mesh",
    ] {
        assert!(header.split(',').any(|c| c == column), "missing column {column}: {header}");
    }
    let rows: Vec<&str> = lines.collect();
    let configs: usize = Technique::ALL.iter().map(|&t| Variant::all_for(t).count()).sum();
    assert_eq!(rows.len(), configs);
    // The frontier marks exactly the rows no other row dominates: no worse against the own
    // reference and faster by more than both spreads (over all rows, and within each technique);
    // likewise on the mesh truth. Checked here from the JSON's full-precision figures.
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("tradeoff.json")).unwrap()).unwrap();
    let report_rows = json["rows"].as_array().unwrap();
    assert_eq!(report_rows.len(), configs);
    assert_eq!(json["schedule"]["rounds"], 2);
    let point = |r: &serde_json::Value, error: &str| {
        (r["technique"].as_str().unwrap().to_string(), r["ao_blur_ms"]["median"].as_f64().unwrap(), r["ao_blur_ms"]["mad"].as_f64().unwrap(), r[error].as_f64().unwrap())
    };
    for (error, mark, within) in [("rmse_vs_own_reference", "pareto_own", false), ("rmse_vs_own_reference", "pareto_own_in_technique", true), ("rmse_vs_mesh_truth", "pareto_mesh", false)] {
        let points: Vec<_> = report_rows.iter().map(|r| point(r, error)).collect();
        for (r, (tech, t, spread, e)) in report_rows.iter().zip(&points) {
            let dominated = points.iter().any(|o| (!within || &o.0 == tech) && o.3 <= *e && t - o.1 > spread + o.2);
            assert_eq!(r[mark] == true, !dominated, "{mark} wrong for {tech} {} k {}", r["variant"], r["size"]);
        }
    }
    assert!(image::open(dir.join("tradeoff.png")).is_ok());
    // The references were cached (mesh truth, two depth truths, an own reference per technique): a second
    // run reads them back.
    assert_eq!(std::fs::read_dir(&cache).unwrap().count(), 3 + Technique::ALL.len());
    let o = sepao(&args);
    assert!(o.status.success());
    assert_eq!(std::fs::read_dir(&cache).unwrap().count(), 3 + Technique::ALL.len());
    let _ = std::fs::remove_dir_all(dir);
}

/// `tradeoff --presets` runs every technique and variant at the size its preset maps it to, and
/// says so in its rows.
#[test]
fn tradeoff_runs_at_presets() {
    let dir = std::env::temp_dir().join(format!("sepao-tradeoff-presets-{}", std::process::id()));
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
    for r in rows {
        let technique: Technique = r["technique"].as_str().unwrap().parse().unwrap();
        let variant: Variant = r["variant"].as_str().unwrap().parse().unwrap();
        let preset: sepao::Preset = r["preset"].as_str().unwrap().parse().unwrap();
        assert_eq!(r["size"], preset.size_for(technique, variant), "{technique} {variant} {preset}");
        assert!(r["samples_per_pixel"].as_u64().unwrap() > 0);
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn compare_reports_every_metric_and_writes_the_difference() {
    let dir = std::env::temp_dir().join(format!("sepao-compare-{}", std::process::id()));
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
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn figures_writes_the_three_figures() {
    let dir = std::env::temp_dir().join(format!("sepao-figures-{}", std::process::id()));
    let o = sepao(&["figures", "--width", "48", "--height", "36", "--size", "5", "--validation", "--out", dir.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(!stderr.contains("vulkan:"), "validation messages:\n{stderr}");
    for (name, columns) in [("fig2_frames.png", 3), ("fig3_axes.png", 3), ("fig4_perceptual.png", 6)] {
        let img = image::open(dir.join(name)).unwrap();
        assert_eq!(img.width(), columns * 48, "{name}");
        assert!(img.height() > 3 * 36, "{name}: three rows, one per technique");
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn ablation_writes_its_table_json_and_every_variants_image() {
    let dir = std::env::temp_dir().join(format!("sepao-ablation-{}", std::process::id()));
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
    let _ = std::fs::remove_dir_all(dir);
}
