//! The Yee 2004 metric agrees with its reference implementation (perceptualdiff, default
//! options) on the calibration pairs in tests/data/yee (a copy of ../shared/calibration/yee):
//! the same visible/invisible verdict on every pair, and, where either count exceeds 100, a
//! failing-pixel count within 25 % of the reference's.

use sepao::eval::compare::load_image;
use sepao::eval::metrics::{yee, YeeOptions};
use std::path::PathBuf;

#[test]
fn yee_agrees_with_the_reference_tool_on_the_calibration_set() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/yee");
    let expected: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("expected.json")).unwrap()).unwrap();
    let base = load_image(&dir.join("base.png")).unwrap();
    let cases = expected["cases"].as_object().unwrap();
    assert_eq!(cases.len(), 8, "the calibration set has eight pairs");
    let mut failures = Vec::new();
    for (name, case) in cases {
        let other = load_image(&dir.join(format!("{name}.png"))).unwrap();
        let result = yee(&base, &other, &YeeOptions::default());
        let want = case["failing_pixels"].as_u64().unwrap() as f64;
        let want_visible = case["visible"].as_bool().unwrap();
        let got = result.failing_pixels as f64;
        let ratio = if want > 0.0 { got / want } else { f64::NAN };
        eprintln!("{name:>8}: reference {want:>7} ({}), sepao {got:>7} ({}), ratio {ratio:.3}", vis(want_visible), vis(result.visible));
        if result.visible != want_visible {
            failures.push(format!("{name}: verdict {} against the reference's {}", vis(result.visible), vis(want_visible)));
        }
        if (want > 100.0 || got > 100.0) && !(0.75..=1.25).contains(&ratio) {
            failures.push(format!("{name}: {got} failing pixels against the reference's {want} (ratio {ratio:.3})"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

fn vis(visible: bool) -> &'static str {
    if visible { "visible" } else { "invisible" }
}
