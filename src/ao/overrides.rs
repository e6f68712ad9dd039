//! The AO parameters as a user gives them: every one optional, from a scene file's `[ao]` table
//! (serde), from the command line (clap, flattened into each command that takes them) and from
//! the viewer's `set NAME VALUE` (the command line's flag of that name), each layer over the one
//! below and resolved once, against the library's defaults ([`AoParams::default`]) and the
//! scene's suggested radius.
//!
//! Two halves, so that a command takes what it means: [`AoChoice`] chooses the AO (technique,
//! variant, size or preset), which `sepao temporal` sweeps itself; [`AoRun`] says how it runs
//! (radius, pattern, layout, MIP, taps, blur), which every AO command takes. [`AoOverrides`] is
//! both and the display power, for the commands and files that make a picture. A new parameter
//! is one field of one half (its doc comment is its `--help`, its name its flag, its scene-file
//! key and its viewer setting), its line in that half's `over` and `apply` (which the compiler
//! asks for: both build the struct whole), and, where it is a new field of [`AoParams`], that.
//!
//! The precedence, highest first: the command line, the scene file, the defaults
//! (`cli.over(&scene_file).resolve(suggested_radius)`).

use super::technique::{AoParams, AoScale, BlurKind, Downsample, Preset, TapDepth, TapLayout, Technique, Upsample, Variant};
use crate::error::{Error, Result};
use serde::{Deserialize, Deserializer};
use std::fmt::Display;
use std::str::FromStr;

/// What chooses the AO: the estimator, its form, and its size (k, or a preset that picks k).
#[derive(Clone, Copy, Debug, Default, PartialEq, clap::Args, Deserialize)]
pub struct AoChoice {
    /// crytek, vo, hbao, gtao or vb (alias vbao) (default: the scene file's, else crytek).
    #[arg(long)]
    #[serde(default, deserialize_with = "by_name")]
    pub technique: Option<Technique>,
    /// full, separable, separable-global, cross-naive, cross-polar (Crytek and VO),
    /// separable-whole-lines, single-axis or single-axis-2k (default: the scene file's, else
    /// separable). separable-naive and separable-polar are aliases of cross-naive and
    /// cross-polar.
    #[arg(long)]
    #[serde(default, deserialize_with = "by_name")]
    pub variant: Option<Variant>,
    /// Kernel size k: odd, 3 … 63 (default: the scene file's, else 11).
    #[arg(long, group = KERNEL_SIZE)]
    pub size: Option<u32>,
    /// A quality preset instead of --size: low, medium, high or ultra (4, 8, 18, 54 samples
    /// a pixel), mapped to the technique and variant's kernel size.
    #[arg(long, group = KERNEL_SIZE)]
    #[serde(default, deserialize_with = "by_name")]
    pub preset: Option<Preset>,
}

/// The clap group of `--size` and `--preset`: one choice, so at most one of them.
const KERNEL_SIZE: &str = "kernel_size";

/// How the AO runs: where its taps lie and what they read, and what filters it.
#[derive(Clone, Copy, Debug, Default, PartialEq, clap::Args, Deserialize)]
pub struct AoRun {
    /// AO radius in scene units (default: the scene file's, else the scene's suggestion).
    #[arg(long)]
    pub radius: Option<f32>,
    /// Interleaved pattern side m (1, 2, 4 or 8).
    #[arg(long)]
    pub pattern: Option<u32>,
    /// Where the taps lie: world (the window scaled to R's projection) or pixel (one tap a
    /// pixel, the paper's Eq. (1); R only bounds which occluders count). Default: the scene
    /// file's, else world.
    #[arg(long)]
    #[serde(default, deserialize_with = "by_name")]
    pub layout: Option<TapLayout>,
    /// Taps 16 px or more from the centre read a depth MIP (SAO's point-sampled chain, built
    /// by a prefilter pass) instead of the G-buffer (default: the scene file's, else off).
    // On the command line a flag (`--depth-mip`, or `--depth-mip=off` to override a scene
    // file's); a bool in a scene file; on or off in the viewer.
    #[arg(long, num_args = 0..=1, require_equals = true, default_missing_value = "true", value_parser = clap::builder::BoolishValueParser::new())]
    pub depth_mip: Option<bool>,
    /// What the AO taps read: gbuffer (16 bytes a tap), r32f (a 4-byte depth image, the same
    /// AO; the default) or r16f (2 bytes, half-float depths).
    #[arg(long)]
    #[serde(default, deserialize_with = "by_name")]
    pub tap_depth: Option<TapDepth>,
    /// Which blur: separable (the geometric weight x then y; the default), bilateral (the same
    /// weight over the whole window) or box (no geometric weight).
    #[arg(long)]
    #[serde(default, deserialize_with = "by_name")]
    pub blur: Option<BlurKind>,
    /// The bitmask technique's (vb) thickness T in scene units: every surface is taken to be a
    /// slab this thick, and light passes behind it (default: the scene file's, else 0.25, bevy's
    /// constant). The other techniques have none: `render`, `view` and `shaders` refuse it with them.
    #[arg(long, value_parser = positive_finite)]
    pub thickness: Option<f32>,
    /// The AO's resolution against the G-buffer's: 1 (the default) or 1/2 (the AO and its blur
    /// at half width and height from a downsampled G-buffer, then upsampled to full size).
    #[arg(long)]
    #[serde(default, deserialize_with = "by_name")]
    pub ao_scale: Option<AoScale>,
    /// At --ao-scale 1/2, which texel of each 2 × 2 block the AO sees: nearest (the default),
    /// farthest, or checker (the two alternating).
    #[arg(long)]
    #[serde(default, deserialize_with = "by_name")]
    pub downsample: Option<Downsample>,
    /// At --ao-scale 1/2, how the AO returns to full size: joint (bilinear weights times the
    /// geometric weight against the full-size pixel; the default) or bilinear (the control).
    #[arg(long)]
    #[serde(default, deserialize_with = "by_name")]
    pub upsample: Option<Upsample>,
    /// Deinterleaved taps (HBAO+'s interleaved rendering): every pixel's taps on its own layer of
    /// the m × m pattern, read from the compact depth image split into its m² layers, so
    /// neighbouring invocations read neighbouring texels (default: off). Needs --tap-depth r32f
    /// or r16f, and no --depth-mip.
    // A flag on the command line (`--deinterleave`, `--deinterleave=off`), a bool in a scene file.
    #[arg(long, num_args = 0..=1, require_equals = true, default_missing_value = "true", value_parser = clap::builder::BoolishValueParser::new())]
    pub deinterleave: Option<bool>,
}

/// Every AO parameter a user may set; `None` leaves it to the layer below. Its doc comments are
/// `sepao render --help`'s text; its field names are the scene file's `[ao]` keys.
#[derive(Clone, Copy, Debug, Default, PartialEq, clap::Args)]
pub struct AoOverrides {
    #[command(flatten)]
    pub choice: AoChoice,
    #[command(flatten)]
    pub run: AoRun,
    /// The AO's strength in the shading and in ao.png: AO^power (default: the scene file's,
    /// else 2.2, for every scene and model). ao.exr and report.json keep the raw AO.
    #[arg(long, value_parser = positive_finite)]
    pub power: Option<f32>,
}

/// The display power where neither the command line nor a scene file names one, the same for
/// the built-in scenes, OBJ and glTF models: XeGTAO's default `FinalValuePower` (HBAO+'s
/// default power exponent is 2). The raw AO at a scene's suggested radius is faint (the
/// README's "AO strength" has the measurements), so at 1 a model's first image reads almost
/// white; one default for every scene means the same AO reads the same everywhere.
/// Only the picture and the shading are raised: ao.exr, report.json and every metric read the
/// raw AO.
pub const DEFAULT_POWER: f32 = 2.2;

impl AoChoice {
    /// `self` over `base`: each parameter `self`'s where it sets one, else `base`'s. The size and
    /// the preset are one choice: a layer that gives either replaces both of the layer below.
    pub fn over(&self, base: &AoChoice) -> AoChoice {
        let (size, preset) = if self.size.is_some() || self.preset.is_some() { (self.size, self.preset) } else { (base.size, base.preset) };
        AoChoice { technique: self.technique.or(base.technique), variant: self.variant.or(base.variant), size, preset }
    }

    /// Sets in `params` what this layer sets; the size is the preset's (for the technique and
    /// variant it leaves) where one is set.
    pub fn apply(&self, params: &mut AoParams) {
        let AoChoice { technique, variant, size, preset } = *self;
        params.technique = technique.unwrap_or(params.technique);
        params.variant = variant.unwrap_or(params.variant);
        params.size = preset.map(|p| p.size_for(params.technique, params.variant)).or(size).unwrap_or(params.size);
    }
}

impl AoRun {
    /// `self` over `base`: each parameter `self`'s where it sets one, else `base`'s.
    pub fn over(&self, base: &AoRun) -> AoRun {
        AoRun {
            radius: self.radius.or(base.radius),
            pattern: self.pattern.or(base.pattern),
            layout: self.layout.or(base.layout),
            depth_mip: self.depth_mip.or(base.depth_mip),
            tap_depth: self.tap_depth.or(base.tap_depth),
            blur: self.blur.or(base.blur),
            thickness: self.thickness.or(base.thickness),
            ao_scale: self.ao_scale.or(base.ao_scale),
            downsample: self.downsample.or(base.downsample),
            upsample: self.upsample.or(base.upsample),
            deinterleave: self.deinterleave.or(base.deinterleave),
        }
    }

    /// Sets in `params` what this layer sets.
    pub fn apply(&self, params: &mut AoParams) {
        let AoRun { radius, pattern, layout, depth_mip, tap_depth, blur, thickness, ao_scale, downsample, upsample, deinterleave } = *self;
        params.radius = radius.unwrap_or(params.radius);
        params.pattern = pattern.unwrap_or(params.pattern);
        params.layout = layout.unwrap_or(params.layout);
        params.depth_mip = depth_mip.unwrap_or(params.depth_mip);
        params.tap_depth = tap_depth.unwrap_or(params.tap_depth);
        params.blur_kind = blur.unwrap_or(params.blur_kind);
        params.thickness = thickness.unwrap_or(params.thickness);
        params.ao_scale = ao_scale.unwrap_or(params.ao_scale);
        params.downsample = downsample.unwrap_or(params.downsample);
        params.upsample = upsample.unwrap_or(params.upsample);
        params.deinterleave = deinterleave.unwrap_or(params.deinterleave);
    }

    /// The parameters: each one set here, else [`AoParams::default`]'s, the radius else
    /// `suggested_radius`. Not validated (see [`AoOverrides::resolve`]).
    pub fn resolve(&self, suggested_radius: f32) -> AoParams {
        let mut params = AoParams { radius: suggested_radius, ..AoParams::default() };
        self.apply(&mut params);
        params
    }
}

impl AoOverrides {
    /// `self` over `base`, half by half ([`AoChoice::over`], [`AoRun::over`]).
    pub fn over(&self, base: &AoOverrides) -> AoOverrides {
        AoOverrides { choice: self.choice.over(&base.choice), run: self.run.over(&base.run), power: self.power.or(base.power) }
    }

    /// The parameters: each one set here, else [`AoParams::default`]'s, the radius else
    /// `suggested_radius` (the scene's), the size the preset's where one is set. Not validated:
    /// the caller sets what it decides itself (the blur, the frame) and calls
    /// [`AoParams::validate`].
    pub fn resolve(&self, suggested_radius: f32) -> AoParams {
        let mut params = self.run.resolve(suggested_radius);
        self.choice.apply(&mut params);
        params
    }

    /// Refuses a parameter given where it changes nothing (the command line's or a scene file's),
    /// naming where it came from: a thickness with a technique that has none, a downsample rule or
    /// an upsample filter at full resolution. A setting that changes nothing is a mistake.
    pub fn check_applicable(&self, params: &AoParams) -> Result<()> {
        if let Some(t) = self.run.thickness.filter(|_| !params.technique.has_thickness()) {
            return Err(Error::InvalidParameter(format!(
                "thickness {t}: --thickness (a scene file's [ao] thickness) is the bitmask technique's (vb); {} has none",
                params.technique
            )));
        }
        if params.ao_scale == AoScale::Full {
            let resampling = [("--downsample", self.run.downsample.map(|d| d.name())), ("--upsample", self.run.upsample.map(|u| u.name()))];
            if let Some((flag, Some(value))) = resampling.into_iter().find(|(_, v)| v.is_some()) {
                return Err(Error::InvalidParameter(format!(
                    "{flag} {value}: it applies at --ao-scale 1/2 only (a scene file's [ao] {}), and the AO runs at full resolution",
                    &flag[2..]
                )));
            }
        }
        Ok(())
    }

    /// The display power: AO^power in the shading and the AO picture.
    pub fn power(&self) -> f32 {
        self.power.unwrap_or(DEFAULT_POWER)
    }

    /// The scene file's keys, which are the fields' names (clap's argument ids), in order.
    pub fn keys() -> Vec<String> {
        let command = <AoOverrides as clap::Args>::augment_args(clap::Command::new("ao"));
        command.get_arguments().map(|a| a.get_id().to_string()).collect()
    }

    /// One AO setting as the command line reads its flag: `name` is the flag without its
    /// dashes (`radius`, `tap-depth`), `value` its value (`on` or `off` for `depth-mip`). Returns
    /// only that parameter set, or `None` where `name` is no AO flag; a bad value is the
    /// command line's error. (The viewer's `set NAME VALUE`.)
    pub fn parse_one(name: &str, value: &str) -> Result<Option<AoOverrides>> {
        use clap::{Args, FromArgMatches};
        let command = AoOverrides::augment_args(clap::Command::new("set").no_binary_name(true).disable_help_flag(true));
        if !command.get_arguments().any(|a| a.get_long() == Some(name)) {
            return Ok(None);
        }
        let matches = command.try_get_matches_from([format!("--{name}={value}")]).map_err(|e| Error::InvalidParameter(clap_message(&e)))?;
        AoOverrides::from_arg_matches(&matches).map(Some).map_err(|e| Error::InvalidParameter(clap_message(&e)))
    }
}

/// A clap error's first line, without its "error: " (the viewer shows one line).
fn clap_message(error: &clap::Error) -> String {
    let text = error.to_string();
    let line = text.lines().next().unwrap_or_default();
    line.strip_prefix("error: ").unwrap_or(line).to_string()
}

/// The scene file's `[ao]` table: each key read into the half that has it (or the power),
/// straight from the file's own value, so that a bad value's error names its line; any other key
/// refused with the keys that exist. (serde's `flatten` would buffer the values and lose their
/// lines, and does not combine with `deny_unknown_fields`.)
impl<'de> Deserialize<'de> for AoOverrides {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> std::result::Result<AoOverrides, D::Error> {
        deserializer.deserialize_map(TableVisitor)
    }
}

struct TableVisitor;

impl<'de> serde::de::Visitor<'de> for TableVisitor {
    type Value = AoOverrides;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("the [ao] table")
    }

    fn visit_map<M: serde::de::MapAccess<'de>>(self, mut map: M) -> std::result::Result<AoOverrides, M::Error> {
        let field_names = |command: clap::Command| command.get_arguments().map(|a| a.get_id().to_string()).collect::<Vec<_>>();
        let choice_keys = field_names(<AoChoice as clap::Args>::augment_args(clap::Command::new("ao")));
        let run_keys = field_names(<AoRun as clap::Args>::augment_args(clap::Command::new("ao")));
        let mut table = AoOverrides::default();
        while let Some(key) = map.next_key::<String>()? {
            if choice_keys.contains(&key) {
                table.choice = map.next_value_seed(OneField::<AoChoice>::new(&key))?.over(&table.choice);
            } else if run_keys.contains(&key) {
                table.run = map.next_value_seed(OneField::<AoRun>::new(&key))?.over(&table.run);
            } else if key == "power" {
                table.power = map.next_value_seed(PowerValue)?;
            } else {
                return Err(serde::de::Error::custom(format!("unknown field `{key}`, expected one of {}", AoOverrides::keys().join(", "))));
            }
        }
        Ok(table)
    }
}

/// Reads one key's value into a struct of which it is a field: the struct's own derived
/// `Deserialize` is handed a map of that one entry whose value is the file's value itself.
struct OneField<'k, T> {
    key: &'k str,
    of: std::marker::PhantomData<T>,
}

impl<'k, T> OneField<'k, T> {
    fn new(key: &'k str) -> Self {
        OneField { key, of: std::marker::PhantomData }
    }
}

impl<'de, T: Deserialize<'de>> serde::de::DeserializeSeed<'de> for OneField<'_, T> {
    type Value = T;

    fn deserialize<D: Deserializer<'de>>(self, value: D) -> std::result::Result<T, D::Error> {
        T::deserialize(serde::de::value::MapAccessDeserializer::new(OneEntry { key: Some(self.key), value: Some(value) }))
    }
}

struct OneEntry<'k, D> {
    key: Option<&'k str>,
    value: Option<D>,
}

impl<'de, D: Deserializer<'de>> serde::de::MapAccess<'de> for OneEntry<'_, D> {
    type Error = D::Error;

    fn next_key_seed<K: serde::de::DeserializeSeed<'de>>(&mut self, seed: K) -> std::result::Result<Option<K::Value>, D::Error> {
        use serde::de::IntoDeserializer;
        self.key.take().map(|key| seed.deserialize(key.into_deserializer())).transpose()
    }

    fn next_value_seed<V: serde::de::DeserializeSeed<'de>>(&mut self, seed: V) -> std::result::Result<V::Value, D::Error> {
        let value = self.value.take().ok_or_else(|| serde::de::Error::custom("a value read twice"))?;
        seed.deserialize(value)
    }
}

/// The power's value, checked as it is read.
struct PowerValue;

impl<'de> serde::de::DeserializeSeed<'de> for PowerValue {
    type Value = Option<f32>;

    fn deserialize<D: Deserializer<'de>>(self, value: D) -> std::result::Result<Option<f32>, D::Error> {
        positive_power(value)
    }
}

/// Checks a display power: positive and finite. The message says what is wrong with it, for
/// the caller to say where it came from (a scene file's line, `--power`).
pub fn check_power(power: f32) -> std::result::Result<f32, String> {
    if power.is_finite() && power > 0.0 {
        Ok(power)
    } else {
        Err(format!("{power}: must be a positive, finite number"))
    }
}

/// clap's reading of `--power`: [`check_power`]'s rule, as the scene file's.
fn positive_finite(text: &str) -> std::result::Result<f32, String> {
    let value: f32 = text.parse().map_err(|_| format!("{text:?} is not a number"))?;
    check_power(value)
}

/// A name read through the type's `FromStr`, so that a scene file's error is the command line's
/// ("unknown technique …; expected one of: …").
fn by_name<'de, D: Deserializer<'de>, T: FromStr<Err: Display>>(deserializer: D) -> std::result::Result<Option<T>, D::Error> {
    let name = String::deserialize(deserializer)?;
    name.parse().map(Some).map_err(serde::de::Error::custom)
}

fn positive_power<'de, D: Deserializer<'de>>(deserializer: D) -> std::result::Result<Option<f32>, D::Error> {
    let power = f32::deserialize(deserializer)?;
    check_power(power).map(Some).map_err(|e| serde::de::Error::custom(format!("[ao] power {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene_file(toml: &str) -> AoOverrides {
        toml::from_str(toml).expect("a valid [ao] table")
    }

    /// The command line over the scene file over the defaults, parameter by parameter.
    #[test]
    fn the_command_line_wins_over_the_scene_file_which_wins_over_the_defaults() {
        let file = scene_file("technique = \"hbao\"\nsize = 7\nradius = 0.8\npattern = 2\nblur = \"box\"\n");
        let cli = AoOverrides {
            choice: AoChoice { technique: Some(Technique::Vo), ..AoChoice::default() },
            run: AoRun { radius: Some(2.0), depth_mip: Some(true), ..AoRun::default() },
            power: None,
        };
        let params = cli.over(&file).resolve(5.0);
        let defaults = AoParams::default();
        assert_eq!(params.technique, Technique::Vo, "the command line's");
        assert_eq!(params.radius, 2.0, "the command line's");
        assert!(params.depth_mip, "the command line's");
        assert_eq!((params.size, params.pattern, params.blur_kind), (7, 2, BlurKind::Box), "the scene file's");
        assert_eq!((params.variant, params.layout, params.tap_depth), (defaults.variant, defaults.layout, defaults.tap_depth), "the defaults");
        // Nothing given anywhere: the defaults, and the scene's radius.
        assert_eq!(AoOverrides::default().over(&AoOverrides::default()).resolve(5.0), AoParams { radius: 5.0, ..defaults });
        assert_eq!(file.resolve(5.0).radius, 0.8);
    }

    /// A preset and a size are one choice: the layer above replaces both.
    #[test]
    fn a_size_on_the_command_line_replaces_the_scene_files_preset() {
        let file = scene_file("preset = \"ultra\"\n");
        let size = |size| AoOverrides { choice: AoChoice { size: Some(size), ..AoChoice::default() }, ..AoOverrides::default() };
        let cli = size(5);
        assert_eq!(cli.over(&file).resolve(1.0).size, 5);
        assert_eq!(AoOverrides::default().over(&file).resolve(1.0).size, Preset::Ultra.size_for(Technique::Crytek, Variant::Separable));
        let cli = AoOverrides { choice: AoChoice { preset: Some(Preset::Low), ..AoChoice::default() }, ..AoOverrides::default() };
        assert_eq!(cli.over(&scene_file("size = 21\n")).resolve(1.0).size, Preset::Low.size_for(Technique::Crytek, Variant::Separable));
    }

    /// A bad name or power in a scene file says what is wrong as the command line says it.
    #[test]
    fn a_bad_value_in_a_scene_file_is_the_same_clear_error_as_on_the_command_line() {
        for (toml, says) in [
            ("technique = \"ssdo\"", "unknown technique \"ssdo\"; expected one of: crytek, vo, hbao, gtao, vb"),
            ("variant = \"fast\"", "unknown variant \"fast\""),
            ("blur = \"gauss\"", "unknown blur \"gauss\"; expected one of: bilateral, separable, box"),
            ("power = 0.0", "[ao] power 0: must be a positive, finite number"),
            ("radius = \"big\"", "invalid type"),
            ("kernel = 3", "unknown field `kernel`, expected one of technique, variant, size, preset, radius, pattern, layout, depth_mip, tap_depth, blur, thickness, ao_scale, downsample, upsample, deinterleave, power"),
            ("ao_scale = \"1/3\"", "unknown AO scale \"1/3\"; expected one of: 1, 1/2"),
            ("downsample = \"mean\"", "unknown downsample rule \"mean\"; expected one of: nearest, farthest, checker"),
        ] {
            let error = toml::from_str::<AoOverrides>(toml).map(|_| ()).unwrap_err();
            assert!(error.message().contains(says), "{toml}: {}", error.message());
        }
        // a scene file's thickness is checked with the parameters, as the command line's is by clap
        let thin = toml::from_str::<AoOverrides>("technique = \"vb\"\nthickness = -0.5").expect("a number");
        let bad = thin.resolve(1.0).validate().unwrap_err().to_string();
        assert!(bad.contains("thickness -0.5"), "{bad}");
        // the resampling settings at full resolution change nothing, and a scene file's are refused as the flags are
        let stray = toml::from_str::<AoOverrides>("upsample = \"bilinear\"").expect("a filter");
        let bad = stray.check_applicable(&stray.resolve(1.0)).unwrap_err().to_string();
        assert!(bad.contains("--upsample bilinear") && bad.contains("--ao-scale 1/2") && bad.contains("[ao] upsample"), "{bad}");
        let half = toml::from_str::<AoOverrides>("ao_scale = \"1/2\"\ndownsample = \"checker\"").expect("a scale and a rule");
        assert!(half.check_applicable(&half.resolve(1.0)).is_ok());
        let even = AoOverrides { choice: AoChoice { size: Some(4), ..AoChoice::default() }, ..AoOverrides::default() };
        let bad = even.resolve(1.0).validate().unwrap_err().to_string();
        assert!(bad.contains("size 4") && bad.contains("odd"), "{bad}");
    }

    /// clap reads the same type: every flag absent is `None`, and `--depth-mip` is a flag.
    #[test]
    fn the_command_line_reads_into_the_same_type() {
        use clap::Parser;
        #[derive(Parser)]
        struct Cli {
            #[command(flatten)]
            ao: AoOverrides,
        }
        let parse = |args: &[&str]| Cli::try_parse_from(std::iter::once("sepao").chain(args.iter().copied())).map(|c| c.ao);
        assert_eq!(parse(&[]).ok(), Some(AoOverrides::default()));
        let ao = parse(&["--technique", "gtao", "--depth-mip", "--blur", "box", "--preset", "high"]).ok();
        let expected = AoOverrides {
            choice: AoChoice { technique: Some(Technique::Gtao), preset: Some(Preset::High), ..AoChoice::default() },
            run: AoRun { depth_mip: Some(true), blur: Some(BlurKind::Box), ..AoRun::default() },
            power: None,
        };
        assert_eq!(ao, Some(expected));
        // `--depth-mip=off` overrides a scene file's `depth_mip = true`
        assert_eq!(parse(&["--depth-mip=off"]).ok().and_then(|a| a.run.depth_mip), Some(false));
        let error = parse(&["--technique", "ssao"]).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(error.contains("unknown technique") && error.contains("crytek, vo, hbao"), "{error}");
        assert!(parse(&["--size", "5", "--preset", "low"]).is_err(), "--size and --preset conflict");
        assert!(parse(&["--depth-mip", "false"]).is_err(), "--depth-mip takes its value only after =");
        for bad in ["0", "-1", "inf", "NaN"] {
            let error = parse(&[&format!("--power={bad}")]).err().map(|e| e.to_string()).unwrap_or_default();
            assert!(error.contains("must be a positive, finite number"), "--power {bad}: {error}");
        }
    }

    /// The viewer's `set NAME VALUE` is the flag of that name: the same names, the same checks.
    #[test]
    fn one_setting_reads_as_its_flag() {
        let one = |name, value| AoOverrides::parse_one(name, value);
        let run = |name, value| one(name, value).ok().flatten().map(|a| a.run);
        assert_eq!(run("tap-depth", "r16f").and_then(|r| r.tap_depth), Some(TapDepth::R16f));
        assert_eq!(run("blur", "box").and_then(|r| r.blur), Some(BlurKind::Box));
        assert_eq!(run("depth-mip", "on").and_then(|r| r.depth_mip), Some(true));
        assert_eq!(run("depth-mip", "off").and_then(|r| r.depth_mip), Some(false));
        assert_eq!(one("preset", "ultra").ok().flatten().and_then(|a| a.choice.preset), Some(Preset::Ultra));
        assert_eq!(one("power", "2.2").ok().flatten().and_then(|a| a.power), Some(2.2));
        // only the one parameter is set
        assert_eq!(one("radius", "2").ok().flatten(), Some(AoOverrides { run: AoRun { radius: Some(2.0), ..AoRun::default() }, ..AoOverrides::default() }));
        assert!(matches!(one("split", "0.5"), Ok(None)), "not an AO flag");
        for (name, value, says) in [("power", "inf", "positive, finite"), ("technique", "ssdo", "unknown technique"), ("size", "big", "invalid value")] {
            let error = one(name, value).err().map(|e| e.to_string()).unwrap_or_default();
            assert!(error.contains(says) && !error.contains('\n'), "{name} {value}: {error}");
        }
    }
}
