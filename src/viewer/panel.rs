//! The controls panel (egui): every setting of [`Settings`], the camera, the Yee map on demand,
//! and the timings. It edits a copy of the settings; the viewer checks the copy and applies it
//! to the frames, so the panel and a script change the frames the same way. Its sliders clamp
//! only what is dragged or typed in them (`SliderClamping::Edits`): drawing the panel never
//! changes a value given on the command line outside a slider's range.

use super::navigation::Navigation;
use super::settings::{Compare, Picture, RenderScale, Settings};
use crate::ao::technique::{AoScale, BlurKind, Downsample, Preset, TapDepth, TapLayout, Technique, Upsample, Variant, MAX_KERNEL_SIZE, PATTERN_SIZES};
use crate::scene::Effect;

/// What the panel shows besides the settings.
#[derive(Clone, Debug, Default)]
pub struct PanelInfo {
    pub device: String,
    pub present_mode: String,
    pub window: (u32, u32),
    pub render: (u32, u32),
    /// (pass, variant's median ms, full's median ms).
    pub passes: Vec<(String, Option<f64>, Option<f64>)>,
    /// The AO passes' medians summed: (variant, full).
    pub ao_totals: (Option<f64>, Option<f64>),
    pub frame_ms: Option<f64>,
    pub median_frames: usize,
    /// The last Yee map: failing fraction, visible?, CPU ms, still current?
    pub yee: Option<(f64, bool, f64, bool)>,
    pub cameras: usize,
    pub navigation: Option<Navigation>,
    /// The last setting refused, and why.
    pub refused: Option<String>,
    /// The suggested radius, to size the radius slider.
    pub radius_hint: f32,
}

/// What the panel asks for beyond a change of settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Action {
    PrintCamera,
    Yee,
    Camera(usize),
    Navigation(Navigation),
}

/// The panel window's egui id, by which its place and size are kept.
fn window_id() -> egui::Id {
    egui::Id::new("sepao view panel")
}

/// Draws the panel into `ui`'s context; edits `settings` and returns the actions asked for.
/// All open, the panel is taller than a small window (800 × 600): it stays within the window
/// and scrolls, and each section folds, so the timings at the bottom are always in reach.
pub fn draw(ui: &mut egui::Ui, settings: &mut Settings, info: &PanelInfo) -> Vec<Action> {
    let mut actions = Vec::new();
    egui::Window::new("sepao view").id(window_id()).default_pos([8.0, 8.0]).default_height(f32::INFINITY).resizable(false).show(ui.ctx(), |ui| {
        // As tall as its contents, down to the window's bottom edge at most; the rest scrolls.
        let room = ui.ctx().content_rect().bottom() - ui.cursor().top() - BOTTOM_GAP;
        egui::ScrollArea::vertical().max_height(room.max(MIN_HEIGHT)).show(ui, |ui| {
            section(ui, "AO", |ui| ao_controls(ui, settings, info));
            section(ui, "picture", |ui| picture_controls(ui, settings));
            section(ui, "camera", |ui| camera_controls(ui, info, &mut actions));
            if let Some(refused) = &info.refused {
                ui.colored_label(egui::Color32::from_rgb(255, 120, 100), refused);
            }
            section(ui, "timings", |ui| timings(ui, settings, info, &mut actions));
        });
    });
    actions
}

/// Points between the panel's contents and the window's bottom edge: the panel's own margin
/// and a little air.
const BOTTOM_GAP: f32 = 16.0;
/// The least height of the scrolled part, however small the window.
const MIN_HEIGHT: f32 = 64.0;

/// A section that folds under its heading, open at first.
fn section(ui: &mut egui::Ui, heading: &str, contents: impl FnOnce(&mut egui::Ui)) {
    egui::CollapsingHeader::new(heading).default_open(true).show(ui, contents);
}

fn ao_controls(ui: &mut egui::Ui, settings: &mut Settings, info: &PanelInfo) {
    let has_ao = settings.has(Effect::Ao);
    ui.add_enabled_ui(has_ao, |ui| {
        egui::Grid::new("ao").num_columns(2).show(ui, |ui| {
            let params = &mut settings.params;
            ui.label("technique");
            egui::ComboBox::from_id_salt("technique").selected_text(params.technique.name()).show_ui(ui, |ui| {
                for t in Technique::ALL {
                    ui.selectable_value(&mut params.technique, t, t.name());
                }
            });
            // A variant that does not exist for the new technique falls back to `separable`.
            if !params.variant.applies_to(params.technique) {
                params.variant = Variant::Separable;
            }
            ui.end_row();
            ui.label("variant");
            egui::ComboBox::from_id_salt("variant").selected_text(params.variant.name()).show_ui(ui, |ui| {
                for v in Variant::all_for(params.technique) {
                    ui.selectable_value(&mut params.variant, v, v.name());
                }
            });
            ui.end_row();
            ui.label("preset");
            let preset_name = settings.preset.map_or("none (k)", Preset::name);
            egui::ComboBox::from_id_salt("preset").selected_text(preset_name).show_ui(ui, |ui| {
                ui.selectable_value(&mut settings.preset, None, "none (k)");
                for p in Preset::ALL {
                    ui.selectable_value(&mut settings.preset, Some(p), p.name());
                }
            });
            ui.end_row();
            ui.label("k");
            let params = &mut settings.params;
            let mut size = settings.preset.map_or(params.size, |p| p.size_for(params.technique, params.variant));
            let slider = ui.add_enabled(settings.preset.is_none(), egui::Slider::new(&mut size, 3..=MAX_KERNEL_SIZE).step_by(2.0).clamping(egui::SliderClamping::Edits));
            if slider.changed() {
                params.size = size | 1;
            }
            ui.end_row();
            ui.label("R");
            let hint = info.radius_hint.max(1e-3);
            ui.add(egui::Slider::new(&mut params.radius, hint * 0.05..=hint * 10.0).logarithmic(true).clamping(egui::SliderClamping::Edits));
            ui.end_row();
            // the bitmask's slab thickness: only vb reads it, so the slider is live only for vb
            ui.label("thickness T");
            let vb = params.technique.has_thickness();
            ui.add_enabled(vb, egui::Slider::new(&mut params.thickness, hint * 0.01..=hint * 10.0).logarithmic(true).clamping(egui::SliderClamping::Edits));
            ui.end_row();
            ui.label("AO power");
            ui.add(egui::Slider::new(&mut settings.power, 0.5..=4.0).clamping(egui::SliderClamping::Edits));
            ui.end_row();
            let params = &mut settings.params;
            ui.label("layout");
            ui.horizontal(|ui| {
                for l in TapLayout::ALL {
                    ui.radio_value(&mut params.layout, l, l.name());
                }
            });
            ui.end_row();
            ui.label("pattern m");
            ui.horizontal(|ui| {
                for m in PATTERN_SIZES {
                    ui.radio_value(&mut params.pattern, m, m.to_string());
                }
            });
            ui.end_row();
            ui.label("taps read");
            ui.horizontal(|ui| {
                for t in TapDepth::ALL {
                    ui.radio_value(&mut params.tap_depth, t, t.name());
                }
                ui.checkbox(&mut params.depth_mip, "depth MIP");
                // deinterleaved taps read a compact image's layers, and no MIP (AoParams::validate)
                let can_deinterleave = params.tap_depth != TapDepth::Gbuffer && !params.depth_mip;
                params.deinterleave &= can_deinterleave;
                ui.add_enabled(can_deinterleave, egui::Checkbox::new(&mut params.deinterleave, "deinterleave"));
            });
            ui.end_row();
            ui.label("blur");
            ui.horizontal(|ui| {
                ui.checkbox(&mut params.blur, "");
                for b in BlurKind::ALL {
                    ui.add_enabled_ui(params.blur, |ui| ui.radio_value(&mut params.blur_kind, b, b.name()));
                }
            });
            ui.end_row();
            // half resolution and accumulation exclude each other (AoParams::validate)
            ui.label("AO resolution");
            ui.horizontal(|ui| {
                for scale in AoScale::ALL {
                    ui.add_enabled_ui(params.temporal.is_none() || scale == AoScale::Full, |ui| ui.radio_value(&mut params.ao_scale, scale, scale.name()));
                }
                let half = params.ao_scale == AoScale::Half;
                for rule in Downsample::ALL {
                    ui.add_enabled_ui(half, |ui| ui.radio_value(&mut params.downsample, rule, rule.name()));
                }
                ui.separator();
                for filter in Upsample::ALL {
                    ui.add_enabled_ui(half, |ui| ui.radio_value(&mut params.upsample, filter, filter.name()));
                }
            });
            ui.end_row();
            ui.label("over frames");
            ui.horizontal(|ui| {
                let mut on = params.temporal.is_some();
                if ui.add_enabled(params.ao_scale == AoScale::Full, egui::Checkbox::new(&mut on, "accumulate")).changed() {
                    params.temporal = on.then(|| params.temporal.unwrap_or_default());
                }
                if let Some(temporal) = &mut params.temporal {
                    ui.add(egui::Slider::new(&mut temporal.history, 1..=256).logarithmic(true).clamping(egui::SliderClamping::Edits).text("N"));
                    egui::ComboBox::from_id_salt("clip").selected_text(format!("clip {}", temporal.clip)).show_ui(ui, |ui| {
                        for clip in <crate::ao::temporal::HistoryClip as strum::VariantArray>::VARIANTS {
                            ui.selectable_value(&mut temporal.clip, *clip, clip.name());
                        }
                    });
                    let mut classic = temporal.accumulator() == crate::ao::temporal::Accumulator::CLASSIC;
                    if ui.checkbox(&mut classic, "classic").on_hover_text("the first accumulator: bilinear history, no clip, fixed rejection and N").changed() {
                        *temporal = temporal.choosing(if classic { crate::ao::temporal::Accumulator::CLASSIC } else { crate::ao::temporal::Accumulator::ENGINE });
                    }
                }
            });
            ui.end_row();
        });
    });
    ui.horizontal(|ui| {
        ui.label("effects");
        for effect in [Effect::Ao, Effect::Shading, Effect::Direct, Effect::Shadows, Effect::Bent] {
            let mut on = settings.has(effect);
            if ui.checkbox(&mut on, effect.name()).changed() {
                settings.effects.retain(|&e| e != effect);
                if on {
                    settings.effects.push(effect);
                    settings.effects.sort_by_key(|e| Effect::ALL.iter().position(|a| a == e));
                }
            }
        }
        let shading = settings.has(Effect::Shading);
        ui.add_enabled(shading, egui::Checkbox::new(&mut settings.multibounce, "multi-bounce")).on_hover_text("the AO through the multi-bounce fit with the albedo [JWPJ16]");
    });
}

fn picture_controls(ui: &mut egui::Ui, settings: &mut Settings) {
    ui.horizontal(|ui| {
        ui.label("picture");
        ui.radio_value(&mut settings.picture, Picture::Final, "final");
        ui.radio_value(&mut settings.picture, Picture::Ao, "AO");
        if settings.has(Effect::Bent) {
            ui.radio_value(&mut settings.picture, Picture::Bent, "bent normal");
        }
    });
    ui.horizontal(|ui| {
        ui.label("against full");
        for c in Compare::ALL {
            ui.radio_value(&mut settings.compare, c, c.name());
        }
    });
    ui.add_enabled(settings.compare == Compare::Split, egui::Slider::new(&mut settings.split, 0.0..=1.0).text("divider"));
    ui.add_enabled(settings.compare == Compare::Difference, egui::Slider::new(&mut settings.gain, 1.0..=64.0).logarithmic(true).clamping(egui::SliderClamping::Edits).text("gain"));
    ui.horizontal(|ui| {
        ui.label("render scale");
        for s in RenderScale::ALL {
            ui.radio_value(&mut settings.scale, s, s.name());
        }
    });
}

fn camera_controls(ui: &mut egui::Ui, info: &PanelInfo, actions: &mut Vec<Action>) {
    ui.horizontal(|ui| {
        if let Some(mut mode) = info.navigation {
            let before = mode;
            ui.radio_value(&mut mode, Navigation::Fly, "fly");
            ui.radio_value(&mut mode, Navigation::Orbit, "orbit");
            if mode != before {
                actions.push(Action::Navigation(mode));
            }
        }
        if ui.button("print camera (P)").clicked() {
            actions.push(Action::PrintCamera);
        }
    });
    if info.cameras > 1 {
        ui.horizontal(|ui| {
            ui.label("scene camera");
            for i in 1..=info.cameras {
                if ui.button(i.to_string()).clicked() {
                    actions.push(Action::Camera(i));
                }
            }
        });
    }
}

fn timings(ui: &mut egui::Ui, settings: &Settings, info: &PanelInfo, actions: &mut Vec<Action>) {
    let ms = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:.2}"));
    ui.label(format!(
        "{} · {} · window {}×{} · render {}×{}",
        info.device, info.present_mode, info.window.0, info.window.1, info.render.0, info.render.1
    ));
    egui::Grid::new("timings").num_columns(3).striped(true).show(ui, |ui| {
        ui.strong(format!("GPU ms (median of {})", info.median_frames));
        ui.strong("variant");
        ui.strong("full");
        ui.end_row();
        for (pass, variant, full) in &info.passes {
            ui.label(pass);
            ui.label(ms(*variant));
            ui.label(ms(*full));
            ui.end_row();
        }
        ui.strong("AO passes");
        ui.label(ms(info.ao_totals.0));
        ui.label(ms(info.ao_totals.1));
        ui.end_row();
    });
    if let (Some(v), Some(f)) = info.ao_totals {
        if v > 0.0 {
            ui.strong(format!("full / variant: {:.2}×", f / v));
        }
    }
    let fps = info.frame_ms.filter(|&m| m > 0.0).map(|m| 1e3 / m);
    ui.label(format!("frame {} ms · {} frames/s", ms(info.frame_ms), fps.map_or("–".into(), |f| format!("{f:.1}"))));
    ui.horizontal(|ui| {
        let enabled = settings.has(Effect::Ao);
        if ui.add_enabled(enabled, egui::Button::new("Yee map")).clicked() {
            actions.push(Action::Yee);
        }
        if let Some((fraction, visible, cpu_ms, current)) = info.yee {
            ui.label(format!(
                "{:.2} % of pixels differ{} ({cpu_ms:.0} ms on the CPU){}",
                fraction * 100.0,
                if visible { ", visibly" } else { "" },
                if current { "" } else { " — stale" }
            ));
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ao::technique::AoParams;
    use egui::epaint::{ClippedShape, Shape};

    /// The panel as the viewer fills it for the default effects with every pass timed.
    fn info() -> PanelInfo {
        let passes = ["gbuffer", "shadow_map", "depth_copy", "ao_x", "ao_y", "blur_x", "blur_y", "shading", "compose"];
        PanelInfo {
            device: "llvmpipe (LLVM 19.1.7, 256 bits)".into(),
            present_mode: "FIFO".into(),
            window: (800, 600),
            render: (800, 600),
            passes: passes.iter().map(|p| (p.to_string(), Some(1.0), Some(2.0))).collect(),
            ao_totals: (Some(2.0), Some(4.0)),
            frame_ms: Some(16.0),
            median_frames: 60,
            yee: None,
            cameras: 2,
            navigation: Some(Navigation::Fly),
            refused: None,
            radius_hint: 1.0,
        }
    }

    /// Where the first text that `wanted` picks is drawn, and the rectangle it is clipped to.
    /// egui does not paint a label outside its clip rectangle at all: `None`.
    fn text_at(shapes: &[ClippedShape], wanted: impl Fn(&str) -> bool + Copy) -> Option<(egui::Rect, egui::Rect)> {
        fn find(shape: &Shape, wanted: impl Fn(&str) -> bool + Copy) -> Option<egui::Rect> {
            match shape {
                Shape::Text(text) if wanted(text.galley.text()) => Some(text.visual_bounding_rect()),
                Shape::Vec(shapes) => shapes.iter().find_map(|s| find(s, wanted)),
                _ => None,
            }
        }
        shapes.iter().find_map(|c| find(&c.shape, wanted).map(|rect| (rect, c.clip_rect)))
    }

    /// An 800 × 600 window, as a person opens the viewer on a small screen: the panel, every
    /// section open, reaches down to its bottom edge and no further, its timings (the last
    /// section) hidden below the fold until the wheel scrolls the panel, or the sections above
    /// them are folded.
    #[test]
    fn in_an_800_by_600_window_the_panel_fits_and_scrolls_or_folds_to_the_timings() {
        let screen = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(800.0, 600.0));
        let mut settings = Settings::new(&[Effect::Ao, Effect::Blur, Effect::Shading, Effect::Direct, Effect::Shadows], AoParams::default(), None, 2.2);
        let info = info();
        let ctx = egui::Context::default();
        let mut frame = |events: Vec<egui::Event>| ctx.run_ui(egui::RawInput { screen_rect: Some(screen), events, ..Default::default() }, |ui| {
            draw(ui, &mut settings, &info);
        });
        // A window sizes itself over its first frames.
        for _ in 0..3 {
            frame(Vec::new());
        }
        // The timings to their last row, the Yee map button, drawn whole inside the window and
        // its clip rectangle.
        let shown = |shapes: &[ClippedShape]| text_at(shapes, |t| t == "Yee map").is_some_and(|(text, clip)| clip.intersect(screen).contains_rect(text));
        let output = frame(Vec::new());
        let panel = ctx.memory(|m| m.area_rect(window_id())).expect("the panel is drawn");
        assert!(screen.contains_rect(panel), "the panel {panel:?} runs past the 800 × 600 window");
        assert!(panel.bottom() >= screen.bottom() - 2.0 * BOTTOM_GAP, "the panel {panel:?} stops short of the window's bottom while its contents scroll");
        assert!(!shown(&output.shapes), "all open, the timings are below the fold (else this test shows nothing)");

        // The wheel over the panel scrolls it (egui animates a scroll over a few frames).
        let over_panel = panel.center();
        frame(vec![egui::Event::PointerMoved(over_panel)]);
        frame(vec![egui::Event::MouseWheel { unit: egui::MouseWheelUnit::Point, delta: egui::vec2(0.0, -5000.0), modifiers: egui::Modifiers::NONE, phase: egui::TouchPhase::Move }]);
        let scrolled = (0..30).map(|_| frame(Vec::new())).last().unwrap();
        assert!(shown(&scrolled.shapes), "scrolled to the bottom, the timings show");

        // Folding the sections above instead, from the top: a click on each heading.
        let ctx_top = egui::Context::default();
        let mut settings = Settings::new(&[Effect::Ao, Effect::Blur, Effect::Shading, Effect::Direct, Effect::Shadows], AoParams::default(), None, 2.2);
        let mut frame = |events: Vec<egui::Event>| ctx_top.run_ui(egui::RawInput { screen_rect: Some(screen), events, ..Default::default() }, |ui| {
            draw(ui, &mut settings, &info);
        });
        let mut output = (0..3).map(|_| frame(Vec::new())).last().unwrap();
        for section in ["AO", "picture"] {
            let (heading, _) = text_at(&output.shapes, |t| t == section).expect("the section's heading");
            let click = |pressed| egui::Event::PointerButton { pos: heading.center(), button: egui::PointerButton::Primary, pressed, modifiers: egui::Modifiers::NONE };
            frame(vec![egui::Event::PointerMoved(heading.center())]);
            frame(vec![click(true)]);
            frame(vec![click(false)]);
            output = (0..30).map(|_| frame(Vec::new())).last().unwrap();
        }
        assert!(text_at(&output.shapes, |t| t == "technique").is_none(), "the AO section folded");
        assert!(shown(&output.shapes), "with the AO and picture sections folded, the timings show");
    }
}
