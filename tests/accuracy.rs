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
        "tradeoff", "--sizes", "3", "--width", "40", "--height", "30", "--frames", "1", "--warmup", "0", "--rays", "64", "--quiet", "--validation",
        "--cache", cache.to_str().unwrap(), "--out", dir.to_str().unwrap(),
    ];
    let o = sepao(&args);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(!stderr.contains("vulkan:"), "validation messages:\n{stderr}");
    let csv = std::fs::read_to_string(dir.join("tradeoff.csv")).unwrap();
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    for column in ["technique", "variant", "size", "ao_ms", "rmse_vs_full", "psnr_vs_full", "yee_fail_pct_vs_full", "rmse_vs_truth", "psnr_vs_truth", "flip_vs_truth"] {
        assert!(header.split(',').any(|c| c == column), "missing column {column}: {header}");
    }
    let rows: Vec<&str> = lines.collect();
    let configs: usize = Technique::ALL.iter().map(|&t| Variant::all_for(t).count()).sum();
    assert_eq!(rows.len(), configs);
    // The frontier marks exactly the rows no other row dominates (no slower and no less accurate
    // against the truth, better in one): over all rows, and within each technique. Checked here
    // from the JSON's full-precision figures.
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("tradeoff.json")).unwrap()).unwrap();
    let points: Vec<(String, f64, f64, bool, bool)> = json["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            let f = |k: &str| r[k].as_f64().unwrap();
            (r["technique"].as_str().unwrap().to_string(), f("ao_ms"), f("rmse_vs_truth"), r["pareto"] == true, r["pareto_in_technique"] == true)
        })
        .collect();
    assert_eq!(points.len(), configs);
    for (tech, t, e, on_all, on_tech) in &points {
        let beats = |o: &(String, f64, f64, bool, bool)| o.1 <= *t && o.2 <= *e && (o.1 < *t || o.2 < *e);
        assert_eq!(*on_all, !points.iter().any(beats), "global frontier mark wrong for {tech} {t} {e}");
        assert_eq!(*on_tech, !points.iter().filter(|o| &o.0 == tech).any(beats), "technique frontier mark wrong for {tech} {t} {e}");
    }
    assert!(image::open(dir.join("tradeoff.png")).is_ok());
    // The truth was cached: a second run reads it back.
    assert_eq!(std::fs::read_dir(&cache).unwrap().count(), 1);
    let o = sepao(&args);
    assert!(o.status.success());
    assert_eq!(std::fs::read_dir(&cache).unwrap().count(), 1);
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
