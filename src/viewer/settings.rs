//! What the viewer shows and how: every setting the panel and a script change, one value, so
//! that both reach the frames the same way ([`Settings::changes`] says what a change asks of
//! them).

use crate::ao::overrides::{check_power, AoChoice, AoOverrides};
use crate::ao::technique::{AoParams, Preset, Variant};
use crate::error::{Error, Result};
use crate::scene::Effect;

/// Which picture a frame gives the screen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Picture {
    /// The final shading (final.png).
    Final,
    /// The AO alone, raised to the display power (ao.png).
    Ao,
    /// The bent normal, as bent.png encodes it (the `bent` effect).
    Bent,
}

/// How the variant's picture is shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Compare {
    /// The variant alone.
    One,
    /// The full form left of a divider, the variant right of it.
    Split,
    /// |variant − full| × gain.
    Difference,
    /// The Yee 2004 map of variant against full (computed on the CPU on demand).
    Yee,
}

impl Compare {
    pub const ALL: [Compare; 4] = [Compare::One, Compare::Split, Compare::Difference, Compare::Yee];

    pub fn name(self) -> &'static str {
        match self {
            Compare::One => "one",
            Compare::Split => "split",
            Compare::Difference => "difference",
            Compare::Yee => "yee",
        }
    }

    /// Whether the full form runs beside the variant.
    pub fn needs_full(self) -> bool {
        self != Compare::One
    }
}

/// The render resolution as a fraction of the window's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RenderScale {
    Full,
    Half,
    Quarter,
}

impl RenderScale {
    pub const ALL: [RenderScale; 3] = [RenderScale::Full, RenderScale::Half, RenderScale::Quarter];

    pub fn name(self) -> &'static str {
        match self {
            RenderScale::Full => "1",
            RenderScale::Half => "1/2",
            RenderScale::Quarter => "1/4",
        }
    }

    pub fn divisor(self) -> u32 {
        match self {
            RenderScale::Full => 1,
            RenderScale::Half => 2,
            RenderScale::Quarter => 4,
        }
    }

    /// The render resolution for a window of `width` × `height` (at least one pixel).
    pub fn of(self, width: u32, height: u32) -> (u32, u32) {
        ((width / self.divisor()).max(1), (height / self.divisor()).max(1))
    }

    pub fn parse(text: &str) -> Result<RenderScale> {
        RenderScale::ALL
            .into_iter()
            .find(|s| s.name() == text || (text == "0.5" && *s == RenderScale::Half) || (text == "0.25" && *s == RenderScale::Quarter))
            .ok_or_else(|| Error::InvalidParameter(format!("render scale {text:?}: one of 1, 1/2, 1/4")))
    }
}

/// Everything the viewer's controls set.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// The variant's AO (the full form's is the same with `variant = full`). Its `blur` is the
    /// blur control: a frame with AO is built able to blur, so it re-plans, not rebuilds.
    pub params: AoParams,
    /// When set, the kernel size follows the preset for the technique and variant.
    pub preset: Option<Preset>,
    /// The AO's strength: ambient × AO^power, and the grey of the AO picture.
    pub power: f32,
    /// The frame's effects other than the blur (ao, shading, direct, shadows, bent).
    pub effects: Vec<Effect>,
    /// The shading's AO through the multi-bounce fit (`--multibounce`).
    pub multibounce: bool,
    pub picture: Picture,
    pub compare: Compare,
    /// The divider, as a fraction of the window's width from its left.
    pub split: f32,
    /// The difference's gain.
    pub gain: f32,
    pub scale: RenderScale,
    /// The panel is drawn.
    pub panel: bool,
}

/// What a change of settings asks of the frames, cheapest last.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Changes {
    /// Effects or render resolution: the frames are built again.
    pub rebuild: bool,
    /// The AO plan: `Frame::set_ao` (pipelines and images the new plan still uses are kept).
    pub replan: bool,
    /// The AO power: `Frame::set_ao_power` and a new recording.
    pub power: bool,
    /// Only the picture the compose pass makes (mode, divider, gain, panel).
    pub compose: bool,
}

impl Changes {
    pub fn any(self) -> bool {
        self.rebuild || self.replan || self.power || self.compose
    }
}

impl Settings {
    /// The settings a `render` of the same options would use: its effects, its AO and its
    /// power, showing the final shading where there is one.
    pub fn new(effects: &[Effect], params: AoParams, preset: Option<Preset>, power: f32) -> Settings {
        let has_shading = effects.contains(&Effect::Shading);
        let mut effects: Vec<Effect> = effects.iter().copied().filter(|&e| e != Effect::Blur).collect();
        effects.sort_by_key(|e| Effect::ALL.iter().position(|a| a == e));
        Settings {
            params,
            preset,
            power,
            effects,
            multibounce: false,
            picture: if has_shading { Picture::Final } else { Picture::Ao },
            compare: Compare::One,
            split: 0.5,
            gain: 4.0,
            scale: RenderScale::Full,
            panel: true,
        }
    }

    pub fn has(&self, effect: Effect) -> bool {
        self.effects.contains(&effect)
    }

    /// The effects a frame is built with: the settings' own, plus the blur wherever there is AO.
    pub fn frame_effects(&self) -> Vec<Effect> {
        let mut effects = self.effects.clone();
        if self.has(Effect::Ao) {
            effects.insert(1, Effect::Blur);
        }
        effects
    }

    /// The variant's AO, its size the preset's where one is set.
    pub fn variant_params(&self) -> AoParams {
        let mut params = AoParams { bent_normals: self.has(Effect::Bent), ..self.params };
        if let Some(preset) = self.preset {
            params.size = preset.size_for(params.technique, params.variant);
        }
        params
    }

    /// The full form's AO: the variant's with `variant = full`, at the same k (the paper's
    /// comparison), not the preset's k for the full form, and at full resolution (what the half
    /// resolution gives up shows against it).
    pub fn full_params(&self) -> AoParams {
        AoParams { variant: Variant::Full, ao_scale: crate::ao::technique::AoScale::Full, ..self.variant_params() }
    }

    /// Whether the frames must have AO for the settings' picture and comparison.
    pub fn picture_available(&self) -> bool {
        match self.picture {
            Picture::Final => self.has(Effect::Shading),
            Picture::Ao => self.has(Effect::Ao),
            Picture::Bent => self.has(Effect::Bent),
        }
    }

    /// Sets one control by name to a value written as text: the script's `set NAME VALUE` and
    /// the names the panel shows. An AO parameter is its command-line flag, read by the same
    /// type ([`AoOverrides::parse_one`]: `set tap-depth r16f` is `--tap-depth r16f`, with its
    /// checks); the rest are the viewer's own. Checks the result ([`Settings::check`]) and leaves
    /// `self` unchanged on an error.
    pub fn set(&mut self, name: &str, value: &str) -> Result<()> {
        let mut next = self.clone();
        let invalid = |what: &str| Error::InvalidParameter(format!("{name} {value:?}: {what}"));
        let on_off = || match value {
            "on" | "true" | "1" => Ok(true),
            "off" | "false" | "0" => Ok(false),
            _ => Err(invalid("on or off")),
        };
        let number = || value.parse::<f32>().ok().filter(|v| v.is_finite()).ok_or_else(|| invalid("a number"));
        if name == "preset" && value == "none" {
            next.preset = None;
        } else if let Some(ao) = AoOverrides::parse_one(name, value)? {
            // the preset stays beside the size (`variant_params` applies it), so that `preset
            // none` goes back to the size the panel had
            AoChoice { preset: None, ..ao.choice }.apply(&mut next.params);
            ao.run.apply(&mut next.params);
            // the size follows the preset while one is set; a size replaces it
            if ao.choice.size.is_some() {
                next.preset = None;
            }
            next.preset = ao.choice.preset.or(next.preset);
            next.power = ao.power.unwrap_or(next.power);
            next.check()?;
            *self = next;
            return Ok(());
        }
        match name {
            "preset" => {}
            "accumulate" => next.params.temporal = if on_off()? { Some(next.params.temporal.unwrap_or_default()) } else { None },
            "history" => {
                let history: u32 = value.parse().map_err(|_| invalid("a whole number of frames"))?;
                let temporal = next.params.temporal.as_mut().ok_or_else(|| invalid("needs `accumulate on` first"))?;
                temporal.history = history;
            }
            "clip" => {
                let clip: crate::ao::temporal::HistoryClip = value.parse()?;
                let temporal = next.params.temporal.as_mut().ok_or_else(|| invalid("needs `accumulate on` first"))?;
                temporal.clip = clip;
            }
            "accumulator" => {
                let choices = match value {
                    "classic" => crate::ao::temporal::Accumulator::CLASSIC,
                    "engine" => crate::ao::temporal::Accumulator::ENGINE,
                    _ => return Err(invalid("classic or engine")),
                };
                let temporal = next.params.temporal.as_mut().ok_or_else(|| invalid("needs `accumulate on` first"))?;
                *temporal = temporal.choosing(choices);
            }
            "picture" => {
                next.picture = match value {
                    "final" => Picture::Final,
                    "ao" => Picture::Ao,
                    "bent" => Picture::Bent,
                    _ => return Err(invalid("final, ao or bent")),
                }
            }
            "compare" => next.compare = Compare::ALL.into_iter().find(|c| c.name() == value).ok_or_else(|| invalid("one, split, difference or yee"))?,
            "split" => next.split = number()?,
            "gain" => next.gain = number()?,
            "scale" => next.scale = RenderScale::parse(value)?,
            "panel" => next.panel = on_off()?,
            "multibounce" => next.multibounce = on_off()?,
            // the blur pass is an effect, as in render's --effects (which blur: the `blur` setting)
            "effect.blur" => next.params.blur = on_off()?,
            _ => {
                let Some(effect) = name.strip_prefix("effect.") else {
                    return Err(Error::InvalidParameter(format!(
                        "no setting {name:?}: {} (as their flags), accumulate, history, clip, accumulator, picture, compare, split, gain, scale, panel, multibounce, \
                         or effect.<ao|blur|shading|direct|shadows|bent>",
                        AoOverrides::keys().iter().map(|k| k.replace('_', "-")).collect::<Vec<_>>().join(", ")
                    )));
                };
                let effect: Effect = effect.parse()?;
                next.effects.retain(|&e| e != effect);
                if on_off()? {
                    next.effects.push(effect);
                    next.effects.sort_by_key(|e| Effect::ALL.iter().position(|a| a == e));
                }
            }
        }
        next.check()?;
        *self = next;
        Ok(())
    }

    /// Whether the settings make a frame: the effects' needs met, the AO's parameters valid
    /// (where there is AO), the picture available, the numbers in range.
    pub fn check(&self) -> Result<()> {
        if self.effects.is_empty() {
            return Err(Error::InvalidParameter("no effects: keep at least one of ao, shading".into()));
        }
        if let Err((e, needed)) = Effect::check_set(&self.frame_effects()) {
            return Err(Error::InvalidParameter(format!("effect {e} needs {needed}")));
        }
        if self.has(Effect::Ao) {
            self.variant_params().validate()?;
        }
        if !self.picture_available() {
            let (picture, effect) = match self.picture {
                Picture::Final => ("final", "shading"),
                Picture::Ao => ("AO", "ao"),
                Picture::Bent => ("bent normal", "bent"),
            };
            return Err(Error::InvalidParameter(format!("the {picture} picture needs the {effect} effect")));
        }
        if self.compare.needs_full() && !self.has(Effect::Ao) {
            return Err(Error::InvalidParameter(format!("comparing ({}) against the full form needs the ao effect", self.compare.name())));
        }
        check_power(self.power).map_err(|e| Error::InvalidParameter(format!("power {e}")))?;
        if self.multibounce && !self.has(Effect::Shading) {
            return Err(Error::InvalidParameter("multibounce: it changes the final shading, and the effects have no shading".into()));
        }
        if !(0.0..=1.0).contains(&self.split) {
            return Err(Error::InvalidParameter(format!("split {}: a fraction of the width, 0 … 1", self.split)));
        }
        if !(self.gain > 0.0) {
            return Err(Error::InvalidParameter(format!("gain {}: must be positive", self.gain)));
        }
        Ok(())
    }

    /// What going from `self` to `next` asks of the frames.
    pub fn changes(&self, next: &Settings) -> Changes {
        Changes {
            rebuild: self.effects != next.effects || self.scale != next.scale || self.multibounce != next.multibounce,
            replan: self.variant_params() != next.variant_params(),
            power: self.power != next.power,
            compose: self.picture != next.picture
                || self.compare != next.compare
                || self.split != next.split
                || self.gain != next.gain
                || self.panel != next.panel,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ao::technique::Technique;

    fn settings() -> Settings {
        Settings::new(&[Effect::Ao, Effect::Blur, Effect::Shading], AoParams::default(), None, 2.2)
    }

    #[test]
    fn each_kind_of_control_asks_for_its_own_change() {
        let base = settings();
        let cases = [
            ("technique", "vo", Changes { replan: true, ..Changes::default() }),
            ("variant", "separable-naive", Changes { replan: true, ..Changes::default() }),
            ("size", "7", Changes { replan: true, ..Changes::default() }),
            ("effect.blur", "off", Changes { replan: true, ..Changes::default() }),
            ("blur", "box", Changes { replan: true, ..Changes::default() }),
            ("tap-depth", "gbuffer", Changes { replan: true, ..Changes::default() }),
            ("effect.shading", "off", Changes { rebuild: true, ..Changes::default() }),
            ("scale", "1/2", Changes { rebuild: true, ..Changes::default() }),
            ("power", "1", Changes { power: true, ..Changes::default() }),
            ("compare", "split", Changes { compose: true, ..Changes::default() }),
            ("gain", "8", Changes { compose: true, ..Changes::default() }),
        ];
        for (name, value, expected) in cases {
            let mut next = base.clone();
            if name == "effect.shading" {
                next.set("picture", "ao").unwrap();
            }
            next.set(name, value).unwrap();
            let mut changes = base.changes(&next);
            if name == "effect.shading" {
                changes.compose = false;
            }
            assert_eq!(changes, expected, "{name} = {value}");
        }
    }

    #[test]
    fn a_bad_value_is_an_error_that_names_it_and_changes_nothing() {
        let mut s = settings();
        for (name, value, says) in [
            ("size", "8", "odd"),
            ("variant", "separable-polar-x", "variant"),
            ("split", "1.5", "split"),
            ("effect.shading", "off", "final"),
            ("picture", "normals", "final, ao or bent"),
            ("picture", "bent", "needs the bent effect"),
            ("multibounce", "maybe", "multibounce"),
            ("wobble", "1", "no setting"),
            ("power", "inf", "positive, finite"),
            ("power", "0", "positive, finite"),
            ("blur", "off", "unknown blur"),
            ("tap-depth", "r8", "unknown tap depth"),
        ] {
            let before = s.clone();
            let error = s.set(name, value).unwrap_err().to_string();
            assert!(error.contains(says), "{name} {value}: {error}");
            assert_eq!(s, before, "{name} {value} changed the settings");
        }
    }

    #[test]
    fn a_variant_alone_leaves_the_full_forms_parameters_as_they_were() {
        let base = settings();
        let mut next = base.clone();
        next.set("variant", "separable-naive").unwrap();
        assert_eq!(base.full_params(), next.full_params());
        next.set("radius", "2").unwrap();
        assert_ne!(base.full_params(), next.full_params());
    }

    #[test]
    fn a_preset_sets_the_size_and_the_full_form_keeps_the_variants_k() {
        let mut s = settings();
        s.set("preset", "high").unwrap();
        let k = Preset::High.size_for(Technique::Crytek, Variant::Separable);
        assert_eq!(s.variant_params().size, k);
        assert_eq!(s.full_params().size, k);
        assert_eq!(s.full_params().variant, Variant::Full);
        s.set("size", "5").unwrap();
        assert_eq!((s.preset, s.variant_params().size), (None, 5));
        // `preset none` goes back to the size set before the preset
        s.set("preset", "ultra").unwrap();
        s.set("preset", "none").unwrap();
        assert_eq!((s.preset, s.variant_params().size), (None, 5));
    }
}
