//! The AO parameters as a user gives them: every one optional, from a scene file's `[ao]` table
//! (serde) and from the command line (clap, flattened into each command that takes them), each
//! layer over the one below and resolved once, against the library's defaults
//! ([`AoParams::default`]) and the scene's suggested radius.
//!
//! The precedence, highest first: the command line, the scene file, the defaults
//! (`cli.over(&scene_file).resolve(suggested_radius)`).

use super::technique::{AoParams, BlurKind, Preset, TapDepth, TapLayout, Technique, Variant};
use serde::{Deserialize, Deserializer};
use std::fmt::Display;
use std::str::FromStr;

/// Every AO parameter a user may set; `None` leaves it to the layer below. Its doc comments are
/// `sepao render --help`'s text; its field names are the scene file's `[ao]` keys.
#[derive(Clone, Copy, Debug, Default, PartialEq, clap::Args, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AoOverrides {
    /// crytek, vo, hbao or gtao (default: the scene file's, else crytek).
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
    #[arg(long, conflicts_with = "preset")]
    pub size: Option<u32>,
    /// A quality preset instead of --size: low, medium, high or ultra (4, 8, 18, 54 samples
    /// a pixel), mapped to the technique and variant's kernel size.
    #[arg(long)]
    #[serde(default, deserialize_with = "by_name")]
    pub preset: Option<Preset>,
    /// The AO's strength in the shading and in ao.png: AO^power (default: the scene file's,
    /// else 2.2, for every scene and model). ao.exr and report.json keep the raw AO.
    #[arg(long)]
    #[serde(default, deserialize_with = "positive_power")]
    pub power: Option<f32>,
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
    // A flag on the command line (it can only turn the MIP on), a bool in a scene file.
    #[arg(long, num_args = 0, default_missing_value = "true")]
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
}

/// The display power where neither the command line nor a scene file names one, the same for
/// the built-in scenes, OBJ and glTF models: XeGTAO's default `FinalValuePower` (HBAO+'s
/// default power exponent is 2). The raw AO at a scene's suggested radius is faint (the
/// README's "AO strength" has the measurements), so at 1 a model's first image reads almost
/// white; one default for every scene means the same AO reads the same everywhere.
/// Only the picture and the shading are raised: ao.exr, report.json and every metric read the
/// raw AO.
pub const DEFAULT_POWER: f32 = 2.2;

impl AoOverrides {
    /// `self` over `base`: each parameter `self`'s where it sets one, else `base`'s. The size and
    /// the preset are one choice: a layer that gives either replaces both of the layer below.
    pub fn over(&self, base: &AoOverrides) -> AoOverrides {
        let (size, preset) = if self.size.is_some() || self.preset.is_some() { (self.size, self.preset) } else { (base.size, base.preset) };
        AoOverrides {
            technique: self.technique.or(base.technique),
            variant: self.variant.or(base.variant),
            size,
            preset,
            power: self.power.or(base.power),
            radius: self.radius.or(base.radius),
            pattern: self.pattern.or(base.pattern),
            layout: self.layout.or(base.layout),
            depth_mip: self.depth_mip.or(base.depth_mip),
            tap_depth: self.tap_depth.or(base.tap_depth),
            blur: self.blur.or(base.blur),
        }
    }

    /// The parameters: each one set here, else [`AoParams::default`]'s, the radius else
    /// `suggested_radius` (the scene's), the size the preset's where one is set. Not validated:
    /// the caller sets what it decides itself (the blur, the frame) and calls
    /// [`AoParams::validate`].
    pub fn resolve(&self, suggested_radius: f32) -> AoParams {
        let defaults = AoParams::default();
        let technique = self.technique.unwrap_or(defaults.technique);
        let variant = self.variant.unwrap_or(defaults.variant);
        AoParams {
            technique,
            variant,
            size: self.preset.map(|p| p.size_for(technique, variant)).or(self.size).unwrap_or(defaults.size),
            radius: self.radius.unwrap_or(suggested_radius),
            pattern: self.pattern.unwrap_or(defaults.pattern),
            layout: self.layout.unwrap_or(defaults.layout),
            depth_mip: self.depth_mip.unwrap_or(defaults.depth_mip),
            tap_depth: self.tap_depth.unwrap_or(defaults.tap_depth),
            blur_kind: self.blur.unwrap_or(defaults.blur_kind),
            ..defaults
        }
    }

    /// The display power: AO^power in the shading and the AO picture.
    pub fn power(&self) -> f32 {
        self.power.unwrap_or(DEFAULT_POWER)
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
        let cli = AoOverrides { technique: Some(Technique::Vo), radius: Some(2.0), depth_mip: Some(true), ..AoOverrides::default() };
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
        let cli = AoOverrides { size: Some(5), ..AoOverrides::default() };
        assert_eq!(cli.over(&file).resolve(1.0).size, 5);
        assert_eq!(AoOverrides::default().over(&file).resolve(1.0).size, Preset::Ultra.size_for(Technique::Crytek, Variant::Separable));
        let cli = AoOverrides { preset: Some(Preset::Low), ..AoOverrides::default() };
        assert_eq!(cli.over(&scene_file("size = 21\n")).resolve(1.0).size, Preset::Low.size_for(Technique::Crytek, Variant::Separable));
    }

    /// A bad name or power in a scene file says what is wrong as the command line says it.
    #[test]
    fn a_bad_value_in_a_scene_file_is_the_same_clear_error_as_on_the_command_line() {
        for (toml, says) in [
            ("technique = \"ssdo\"", "unknown technique \"ssdo\"; expected one of: crytek, vo, hbao, gtao"),
            ("variant = \"fast\"", "unknown variant \"fast\""),
            ("blur = \"gauss\"", "unknown blur \"gauss\"; expected one of: bilateral, separable, box"),
            ("power = 0.0", "[ao] power 0: must be a positive, finite number"),
            ("radius = \"big\"", "invalid type"),
            ("kernel = 3", "unknown field `kernel`"),
        ] {
            let error = toml::from_str::<AoOverrides>(toml).map(|_| ()).unwrap_err();
            assert!(error.message().contains(says), "{toml}: {}", error.message());
        }
        let bad = AoOverrides { size: Some(4), ..AoOverrides::default() }.resolve(1.0).validate().unwrap_err().to_string();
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
        assert_eq!(ao, Some(AoOverrides { technique: Some(Technique::Gtao), depth_mip: Some(true), blur: Some(BlurKind::Box), preset: Some(Preset::High), ..AoOverrides::default() }));
        let error = parse(&["--technique", "ssao"]).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(error.contains("unknown technique") && error.contains("crytek, vo, hbao"), "{error}");
        assert!(parse(&["--size", "5", "--preset", "low"]).is_err(), "--size and --preset conflict");
        assert!(parse(&["--depth-mip", "false"]).is_err(), "--depth-mip takes no value");
    }
}
