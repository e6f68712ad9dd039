//! `tools/gpu-bench.sh --quick` on lavapipe: the smoke test of the script a machine with a GPU
//! runs (#15). It uses the binary cargo built for the tests (SEPAO_BIN) and runs every command
//! under the validation layer (SEPAO_VALIDATION=1), so a validation message fails it.

mod common;

use common::Scratch;

use std::process::Command;

#[test]
fn the_gpu_bench_script_writes_its_results() {
    let out = Scratch::new("gpu-bench");
    let mut script = Command::new("bash");
    script
        .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/tools/gpu-bench.sh"))
        .args(["--quick", "--out", out.to_str().unwrap()])
        .env("SEPAO_BIN", env!("CARGO_BIN_EXE_sepao"))
        .env("SEPAO_VALIDATION", "1");
    // The binary the script runs takes its device from SEPAO_DEVICE, as every CLI test's does.
    if let Ok(device) = std::env::var("SEPAO_TEST_DEVICE") {
        script.env("SEPAO_DEVICE", device);
    }
    let o = script.output().expect("bash");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "gpu-bench.sh failed:\n{stderr}");
    assert!(!stderr.contains("vulkan:"), "validation messages:\n{stderr}");
    for file in ["info.txt", "build.txt", "table1.md", "table1.csv", "table1.json", "time_vs_size.png", "radius/table1.md", "radius/time_vs_radius.png", "render/report.json", "render/final.png"] {
        assert!(out.join(file).is_file(), "{file} missing");
    }
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("table1.json")).unwrap()).unwrap();
    let layouts: std::collections::BTreeSet<&str> = json["results"].as_array().unwrap().iter().map(|r| r["layout"].as_str().unwrap()).collect();
    assert_eq!(layouts.into_iter().collect::<Vec<_>>(), ["pixel", "world"]);
    let sweep = std::fs::read_to_string(out.join("radius/table1.md")).unwrap();
    assert!(sweep.contains("## Cost against radius") && sweep.contains("### Depth MIP"), "{sweep}");
    let info = std::fs::read_to_string(out.join("info.txt")).unwrap();
    assert!(info.contains("Vulkan"), "{info}");
}
