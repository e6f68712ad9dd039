//! The AO techniques and the variants of the paper's experiments, and their parameters.

use crate::error::{Error, Result};
use serde::Serialize;

/// A screen-space AO technique: the per-tap estimator the machinery is parameterised by
/// (`glsl/include/estimator_*.glsl`, and its CPU twin in `cpu::estimators`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, strum::IntoStaticStr, strum::EnumMessage, strum::VariantArray)]
#[strum(serialize_all = "lowercase")]
pub enum Technique {
    /// Crytek SSAO \[Mit07\]: point samples, a depth comparison.
    Crytek,
    /// Volumetric obscurance \[LS10\]: line samples, the occupied fraction of each column.
    Vo,
    /// Horizon-based AO \[BSD08\]: horizon angles marched along screen directions.
    Hbao,
    /// Ground-truth-based AO \[JWPJ16\]: cosine-weighted visibility between two horizons per
    /// slice, integrated in closed form.
    Gtao,
    /// Visibility-bitmask AO \[TLG23\] with GTAO's cosine weights: each tap a slab of thickness
    /// T, its slice's directions kept as 32 sectors of equal weight, so light passes behind thin
    /// objects. `vbao` is its other name.
    #[strum(to_string = "vb", serialize = "vbao")]
    Vb,
}

impl Technique {
    pub const ALL: [Technique; 5] = [Technique::Crytek, Technique::Vo, Technique::Hbao, Technique::Gtao, Technique::Vb];


    /// The name with its reference, for tables.
    pub fn cited(self) -> &'static str {
        match self {
            Technique::Crytek => "Crytek [Mit07]",
            Technique::Vo => "Vol. Obs. [LS10]",
            Technique::Hbao => "HBAO [BSD08]",
            Technique::Gtao => "GTAO [JWPJ16]",
            Technique::Vb => "VB [TLG23]",
        }
    }

    /// The estimator's shape, from build.rs's `TECHNIQUES` table, which also gives the GLSL its
    /// `EST_*` defines.
    pub const fn kind(self) -> EstimatorKind {
        super::layout::estimator_kind(self)
    }

    /// The full form's layout: a star of k lines through P (horizon-based estimators need rays
    /// from P) or the k×k grid of Eq. (1).
    pub fn full_is_star(self) -> bool {
        self.kind().star_layout
    }

    /// Whether the centre pixel is a tap of a line (`EST_CENTER_TAP`): for the column
    /// estimators it is; a horizon starts at P.
    pub fn center_tap(self) -> bool {
        self.kind().center_tap
    }

    /// Whether the estimator reads a thickness ([`AoParams::thickness`]): the bitmask's slabs.
    pub fn has_thickness(self) -> bool {
        self == Technique::Vb
    }

    /// Whether the estimator's OCC is a ratio of sums over its taps (`EST_WEIGHTED_SUMS`): its
    /// taps can carry weights and its lines' sums can be added. Crytek and VO are; HBAO's
    /// horizon is a running maximum, not a sum.
    pub fn weighted_sums(self) -> bool {
        self.kind().weighted_sums
    }
}

/// The shape of a technique's estimator, which the machinery around it follows (build.rs's
/// `TECHNIQUES`; glsl/include/estimator.glsl).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct EstimatorKind {
    /// The centre pixel is a tap of a line (`EST_CENTER_TAP`), else P is the lines' origin.
    pub center_tap: bool,
    /// The full form is a star of k lines through P (`EST_STAR_LAYOUT`), else the k×k grid.
    pub star_layout: bool,
    /// OCC is Σ w num / Σ w den over the taps (`EST_WEIGHTED_SUMS`). Never with a star: the star
    /// combines its lines with `est_line_sums`, the unweighted estimators' (build.rs checks).
    pub weighted_sums: bool,
    /// Each line gives its occluded directions for the bent normal (`EST_BENT_NORMAL`,
    /// `est_line_occluded`): the estimator integrates the cosine-weighted visibility over
    /// directions (GTAO, vb).
    pub bent_normal: bool,
}

/// Which evaluation of the AO integral: the reference, the paper's method, or an ablation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, strum::IntoStaticStr, strum::EnumMessage, strum::VariantArray)]
#[strum(serialize_all = "kebab-case")]
pub enum Variant {
    /// About k² taps in one pass: the reference.
    Full,
    /// Two 1D passes with transport, per-pixel randomised frames: the paper's method.
    Separable,
    /// As `Separable`, with one global x/y frame (Fig. 2).
    SeparableGlobal,
    /// `cross-naive` (alias `separable-naive`): the average of the pixel's own x and y lines, no
    /// transport (§3's "basic form"). A cross of 2k taps around P, not a separable computation:
    /// one kernel walks both lines (ao_cross.comp), unless [`AoParams::two_pass_cross`].
    #[strum(to_string = "cross-naive", serialize = "separable-naive")]
    SeparableNaive,
    /// `cross-polar` (alias `separable-polar`): the pixel's own x and y lines with each tap
    /// weighted by its distance from P (the polar area element), summed as one ratio: the cross
    /// as an unbiased sample of the window, no transport. Weighted-sum estimators (Crytek, VO)
    /// only. One kernel, as `cross-naive`.
    #[strum(to_string = "cross-polar", serialize = "separable-polar")]
    SeparablePolar,
    /// The paper's transport read literally: each neighbour's whole pass-1 line stands for a row
    /// of the window, averaged with the pixel's two lines (an ablation).
    SeparableWholeLines,
    /// One line of k taps (Fig. 3, left).
    SingleAxis,
    /// One line of 2k taps, the separable form's cost (Fig. 3, middle).
    #[strum(to_string = "single-axis-2k")]
    SingleAxis2k,
}

impl Variant {
    pub const ALL: [Variant; 8] = [
        Variant::Full,
        Variant::Separable,
        Variant::SeparableGlobal,
        Variant::SeparableNaive,
        Variant::SeparablePolar,
        Variant::SeparableWholeLines,
        Variant::SingleAxis,
        Variant::SingleAxis2k,
    ];

    /// Whether the variant is a cross of the pixel's own two lines, which no neighbour's pass-1
    /// output enters: one kernel can walk both lines.
    pub fn is_cross(self) -> bool {
        matches!(self, Variant::SeparableNaive | Variant::SeparablePolar)
    }

    /// Whether the variant uses one global frame instead of the per-pixel interleaved ones.
    pub fn global_frame(self) -> bool {
        matches!(self, Variant::SeparableGlobal)
    }

    /// Whether the variant exists for `technique`: the polar weights need a weighted-sum
    /// estimator (HBAO's star is already a set of lines through P).
    pub fn applies_to(self, technique: Technique) -> bool {
        self != Variant::SeparablePolar || technique.weighted_sums()
    }

    /// The variants that exist for `technique`, in [`Variant::ALL`] order.
    pub fn all_for(technique: Technique) -> impl Iterator<Item = Variant> {
        Variant::ALL.into_iter().filter(move |v| v.applies_to(technique))
    }
}

/// A named enum's names, said once by its strum attributes (`serialize_all`, `to_string` for the
/// name and `serialize` for another name it answers to): `name()`, `Display`, `FromStr` (any of
/// its names; the error lists each variant once, by its name) and serde as the same strings, so
/// the command line, scene files and JSON read and write one spelling.
macro_rules! impl_name_traits {
    ($ty:ty, $what:literal) => {
        impl $ty {
            /// The name commands, files and reports use.
            pub fn name(self) -> &'static str {
                self.into()
            }
        }
        impl ::std::fmt::Display for $ty {
            fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                f.write_str(self.name())
            }
        }
        impl ::std::str::FromStr for $ty {
            type Err = $crate::error::Error;
            fn from_str(s: &str) -> $crate::error::Result<Self> {
                use ::strum::{EnumMessage, VariantArray};
                <$ty as VariantArray>::VARIANTS.iter().copied().find(|v| v.name() == s || v.get_serializations().contains(&s)).ok_or_else(|| {
                    let names: Vec<_> = <$ty as VariantArray>::VARIANTS.iter().map(|v| v.name()).collect();
                    $crate::error::Error::InvalidParameter(format!(
                        concat!("unknown ", $what, " {:?}; expected one of: {}"),
                        s,
                        names.join(", ")
                    ))
                })
            }
        }
        impl ::serde::Serialize for $ty {
            fn serialize<S: ::serde::Serializer>(&self, serializer: S) -> ::std::result::Result<S::Ok, S::Error> {
                serializer.serialize_str(self.name())
            }
        }
        impl<'de> ::serde::Deserialize<'de> for $ty {
            fn deserialize<D: ::serde::Deserializer<'de>>(deserializer: D) -> ::std::result::Result<Self, D::Error> {
                let name = <::std::borrow::Cow<'de, str> as ::serde::Deserialize>::deserialize(deserializer)?;
                name.parse().map_err(::serde::de::Error::custom)
            }
        }
    };
}
pub(crate) use impl_name_traits;
/// A quality preset, in depth samples per pixel, the ladder users of XeGTAO and bevy know: XeGTAO
/// counts slices × steps × 2 sides (Low 1 × 2 × 2, Medium 2 × 2 × 2, High 3 × 3 × 2, Ultra
/// 9 × 3 × 2). A preset maps, per technique and variant, to the kernel size whose AO passes take
/// the nearest number of taps per pixel ([`Preset::size_for`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, strum::IntoStaticStr, strum::EnumMessage, strum::VariantArray)]
#[strum(serialize_all = "lowercase")]
pub enum Preset {
    Low,
    Medium,
    High,
    Ultra,
}

impl Preset {
    pub const ALL: [Preset; 4] = [Preset::Low, Preset::Medium, Preset::High, Preset::Ultra];


    /// Depth samples per pixel.
    pub fn samples(self) -> u64 {
        match self {
            Preset::Low => 4,
            Preset::Medium => 8,
            Preset::High => 18,
            Preset::Ultra => 54,
        }
    }

    /// The odd kernel size whose AO passes take the number of taps per pixel nearest this
    /// preset's samples (the smaller on a tie), for `technique` and `variant`.
    pub fn size_for(self, technique: Technique, variant: Variant) -> u32 {
        let target = self.samples() as i64;
        (3..=MAX_KERNEL_SIZE)
            .step_by(2)
            .min_by_key(|&k| ((super::plan::Plan::ao_taps_per_pixel(technique, variant, k) as i64 - target).abs(), k))
            .unwrap_or(3)
    }
}

/// Where the taps of a window lie.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, strum::IntoStaticStr, strum::EnumMessage, strum::VariantArray)]
#[strum(serialize_all = "lowercase")]
pub enum TapLayout {
    /// The k×k window scaled to the sphere of radius R around P: the tap step is (R f / z) / h
    /// pixels, so k is the sampling density of a fixed world-space support.
    World,
    /// The paper's Eq. (1): one tap per pixel of a k×k window around (i, j), so k is the support
    /// in pixels; R only bounds which occluders count.
    Pixel,
}

impl TapLayout {
    pub const ALL: [TapLayout; 2] = [TapLayout::World, TapLayout::Pixel];

}

/// What the AO kernels' taps read (a tap's estimator reads only its depth; its position is
/// depth × view ray). The centre, the transport's geometric weight, the blur and the floor twins'
/// own fetches of a normal read the G-buffer whatever this says.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, strum::IntoStaticStr, strum::EnumMessage, strum::VariantArray)]
#[strum(serialize_all = "lowercase")]
pub enum TapDepth {
    /// The 16-byte G-buffer texel (normal and depth).
    Gbuffer,
    /// A 4-byte depth image derived from the G-buffer by the `tap_depth` pass: the same floats,
    /// so the AO is bit-identical to `gbuffer`'s.
    R32f,
    /// A 2-byte depth image (half float, rounded to nearest even; depths past 65504 scene units
    /// clamp there), as XeGTAO's working depth.
    R16f,
}

impl TapDepth {
    pub const ALL: [TapDepth; 3] = [TapDepth::Gbuffer, TapDepth::R32f, TapDepth::R16f];

}

/// Which blur follows the AO passes (all over the m × m pattern's support, so that every frame
/// direction counts alike; ao_blur.comp).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, strum::IntoStaticStr, strum::EnumMessage, strum::VariantArray)]
#[strum(serialize_all = "lowercase")]
pub enum BlurKind {
    /// The geometry-aware blur over the (2⌊m/2⌋+1)² window: (2⌊m/2⌋+1)² taps a pixel.
    Bilateral,
    /// The same geometric weight as two 1-D passes, x then y (as HBAO+ runs it): 2(2⌊m/2⌋+1)
    /// taps a pixel.
    Separable,
    /// A box over the same window with no geometric weight (Crytek's 4×4 blur matched to its 4×4
    /// noise), background excluded.
    Box,
}

impl BlurKind {
    pub const ALL: [BlurKind; 3] = [BlurKind::Bilateral, BlurKind::Separable, BlurKind::Box];

}

/// The resolution the AO runs at, against the G-buffer's (`--ao-scale`). At 1/2 a downsample
/// pass picks one G-buffer texel of each 2 × 2 block ([`Downsample`]), every AO pass and the blur
/// run on that half-size G-buffer (⌈w/2⌉ × ⌈h/2⌉), and an upsample pass ([`Upsample`]) writes the
/// full-size AO that the shading and every metric read. R keeps its world size, so a tap step
/// counts half as many (half-size) pixels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, strum::IntoStaticStr, strum::EnumMessage, strum::VariantArray)]
pub enum AoScale {
    /// The AO at the G-buffer's resolution.
    #[default]
    #[strum(to_string = "1")]
    Full,
    /// The AO at half the width and height: a quarter of the pixels.
    #[strum(to_string = "1/2", serialize = "0.5")]
    Half,
}

impl AoScale {
    pub const ALL: [AoScale; 2] = [AoScale::Full, AoScale::Half];

    /// The AO's image side for a G-buffer side `n` (odd sides round up: the last half-size
    /// column or row stands for one full-size column or row).
    pub fn side(self, n: u32) -> u32 {
        match self {
            AoScale::Full => n,
            AoScale::Half => n.div_ceil(2),
        }
    }
}

/// Which G-buffer texel of a 2 × 2 block stands for it at half resolution (ao_downsample.comp):
/// one real texel, its depth and normal together, never an average (an averaged depth lies on no
/// surface). Background texels are never picked while the block holds geometry.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, strum::IntoStaticStr, strum::EnumMessage, strum::VariantArray)]
#[strum(serialize_all = "lowercase")]
pub enum Downsample {
    /// The nearest texel (least depth): thin foreground features survive.
    Nearest,
    /// The farthest texel (greatest depth): the background behind a silhouette survives.
    Farthest,
    /// Nearest and farthest alternating in a checkerboard over the half-size pixels, so both
    /// sides of an edge are represented among neighbours.
    Checker,
}

impl Downsample {
    pub const ALL: [Downsample; 3] = [Downsample::Nearest, Downsample::Farthest, Downsample::Checker];
}

/// How the half-size AO becomes full size (ao_upsample.comp).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, strum::IntoStaticStr, strum::EnumMessage, strum::VariantArray)]
#[strum(serialize_all = "lowercase")]
pub enum Upsample {
    /// The four nearest half-size texels, each its bilinear weight times the geometric weight of
    /// its surface against the full-size pixel's (the blur's plane-distance and normal weight),
    /// the nearest depth alone where all four weigh nothing.
    Joint,
    /// The bilinear weights alone: the control, which blends across silhouettes.
    Bilinear,
}

impl Upsample {
    pub const ALL: [Upsample; 2] = [Upsample::Joint, Upsample::Bilinear];
}

impl_name_traits!(TapDepth, "tap depth");
impl_name_traits!(AoScale, "AO scale");
impl_name_traits!(Downsample, "downsample rule");
impl_name_traits!(Upsample, "upsample filter");
impl_name_traits!(BlurKind, "blur");
impl_name_traits!(Technique, "technique");
impl_name_traits!(Variant, "variant");
impl_name_traits!(Preset, "preset");
impl_name_traits!(TapLayout, "layout");

/// Largest kernel size: the full form then takes 63² = 3969 taps per pixel.
pub const MAX_KERNEL_SIZE: u32 = 63;
/// Interleaved pattern sides that are supported (Bayer orderings exist for powers of two).
pub const PATTERN_SIZES: [u32; 4] = [1, 2, 4, 8];

/// Everything that decides an AO image, given a G-buffer.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AoParams {
    pub technique: Technique,
    pub variant: Variant,
    /// k: odd, 3 … 63. The full form has about k² taps, the separable one about 2k.
    pub size: u32,
    /// R: the AO radius, in view-space (scene) units.
    pub radius: f32,
    /// m: the interleaved pattern is m × m pixels (m² frame directions); the blur covers it.
    pub pattern: u32,
    /// Whether the geometry-aware blur runs after the AO pass(es).
    pub blur: bool,
    /// Tolerance of the geometric weights (transport and blur), as a fraction of R.
    pub weight_sigma: f32,
    /// Where the taps lie: scaled to R's projection, or one a pixel.
    pub layout: TapLayout,
    /// Whether taps [`DEPTH_MIP_NEAR_PX`](super::layout::DEPTH_MIP_NEAR_PX) (16) px or more from
    /// the centre read a depth MIP (SAO's, point-sampled; ao_common.glsl) instead of the
    /// full-resolution G-buffer.
    pub depth_mip: bool,
    /// Which frame of a sequence: every frame direction of the table is rotated by the
    /// low-discrepancy fraction [`frame_rotation`](super::temporal::frame_rotation) of its
    /// layout's symmetry period (0: no rotation, the pattern of a single frame).
    pub frame_index: u32,
    /// Accumulate over frames: the plan ends in the accumulation pass (src/ao/temporal.rs).
    pub temporal: Option<super::temporal::Temporal>,
    /// What the taps read: the G-buffer, or a compact depth image.
    pub tap_depth: TapDepth,
    /// Which blur, when `blur` is set.
    pub blur_kind: BlurKind,
    /// Run the cross variants (`cross-naive`, `cross-polar`) as two passes, pass 1's line
    /// through an image: kept to measure the one-pass kernel against.
    pub two_pass_cross: bool,
    /// T: how thick the visibility-bitmask technique ([`Technique::Vb`]) takes every surface to
    /// be, in view-space (scene) units; the other techniques have no thickness.
    pub thickness: f32,
    /// The AO's resolution against the G-buffer's.
    pub ao_scale: AoScale,
    /// At half resolution: which texel of each 2 × 2 block the AO sees.
    pub downsample: Downsample,
    /// At half resolution: how the AO is brought back to full size.
    pub upsample: Upsample,
    /// Deinterleaved taps: each pixel's taps on its own layer of the m × m pattern, read from the
    /// compact depth image's layers (ao_common.glsl).
    pub deinterleave: bool,
    /// The bent normal beside the AO (glsl/include/bent.glsl): the cosine-weighted mean
    /// unoccluded direction, for the techniques whose estimator gives one (GTAO, vb).
    pub bent_normals: bool,
}

impl Default for AoParams {
    fn default() -> Self {
        AoParams {
            technique: Technique::Crytek,
            variant: Variant::Separable,
            size: 11,
            radius: 0.5,
            pattern: 4,
            blur: true,
            weight_sigma: 0.5,
            layout: TapLayout::World,
            depth_mip: false,
            frame_index: 0,
            temporal: None,
            // the same AO as the G-buffer taps', in less time (docs/findings.md, "Taps that read 4 bytes")
            tap_depth: TapDepth::R32f,
            // the bilateral blur's accuracy against `full` in less time (docs/findings.md, "The blurs")
            blur_kind: BlurKind::Separable,
            two_pass_cross: false,
            // bevy's `constant_object_thickness`, the default of its SSAO since bevy 0.15 made it a bitmask
            thickness: 0.25,
            ao_scale: AoScale::Full,
            downsample: Downsample::Nearest,
            upsample: Upsample::Joint,
            deinterleave: false,
            bent_normals: false,
        }
    }
}

impl AoParams {
    /// Checks every parameter, with a message that says what is wrong and what is allowed.
    pub fn validate(&self) -> Result<()> {
        if !self.variant.applies_to(self.technique) {
            return Err(Error::InvalidParameter(format!(
                "variant {} does not apply to {}: its polar weights need a weighted-sum estimator (crytek, vo)",
                self.variant, self.technique
            )));
        }
        let k = self.size;
        if k % 2 == 0 || !(3..=MAX_KERNEL_SIZE).contains(&k) {
            return Err(Error::InvalidParameter(format!(
                "size {k}: the kernel size must be odd and between 3 and {MAX_KERNEL_SIZE}"
            )));
        }
        if !(self.radius.is_finite() && self.radius > 0.0) {
            return Err(Error::InvalidParameter(format!(
                "radius {}: the AO radius must be a positive, finite number (scene units)",
                self.radius
            )));
        }
        if !PATTERN_SIZES.contains(&self.pattern) {
            return Err(Error::InvalidParameter(format!(
                "pattern {}: the interleaved pattern size must be one of {PATTERN_SIZES:?}",
                self.pattern
            )));
        }
        if !(self.thickness.is_finite() && self.thickness > 0.0) {
            return Err(Error::InvalidParameter(format!(
                "thickness {}: the bitmask AO's thickness must be a positive, finite number (scene units)",
                self.thickness
            )));
        }
        if !(self.weight_sigma.is_finite() && self.weight_sigma > 0.0) {
            return Err(Error::InvalidParameter(format!(
                "weight sigma {}: must be a positive, finite number",
                self.weight_sigma
            )));
        }
        if self.deinterleave && self.tap_depth == TapDepth::Gbuffer {
            return Err(Error::InvalidParameter(
                "--deinterleave with --tap-depth gbuffer: the layers are a compact depth image's; take r32f (the same depths) or r16f".into(),
            ));
        }
        if self.deinterleave && self.depth_mip {
            return Err(Error::InvalidParameter("--deinterleave with --depth-mip: a depth MIP of each layer is not built".into()));
        }
        if self.bent_normals {
            let with_bent: Vec<&str> = Technique::ALL.into_iter().filter(|t| t.kind().bent_normal).map(Technique::name).collect();
            if !self.technique.kind().bent_normal {
                return Err(Error::InvalidParameter(format!(
                    "--bent-normals with {}: its estimator keeps no directions to average; the techniques with a bent normal: {}",
                    self.technique,
                    with_bent.join(", ")
                )));
            }
            if self.temporal.is_some() {
                return Err(Error::InvalidParameter("--bent-normals with accumulation over frames: the bent normal is not accumulated (its history is not built)".into()));
            }
            if self.ao_scale != AoScale::Full {
                return Err(Error::InvalidParameter(format!("--bent-normals with --ao-scale {}: the bent normal is not upsampled (it runs at full resolution only)", self.ao_scale)));
            }
        }
        super::temporal::check_frame_index(self.frame_index)?;
        if let Some(t) = &self.temporal {
            t.validate()?;
            if self.ao_scale != AoScale::Full {
                return Err(Error::InvalidParameter(format!(
                    "--ao-scale {}: accumulation over frames runs at full resolution only (the history would be reprojected through the half-size G-buffer, which is not built)",
                    self.ao_scale
                )));
            }
        }
        Ok(())
    }

    /// h = (k - 1) / 2: steps per half-line.
    pub fn half_taps(&self) -> u32 {
        (self.size - 1) / 2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cross forms' other names name them too, from the command line, scene files
    /// and JSON alike; the error for a bad name lists each variant once, by its new name.
    #[test]
    fn the_cross_forms_answer_to_their_old_names() {
        for (old, new, variant) in [("separable-naive", "cross-naive", Variant::SeparableNaive), ("separable-polar", "cross-polar", Variant::SeparablePolar)] {
            assert_eq!(old.parse::<Variant>().ok(), Some(variant));
            assert_eq!(new.parse::<Variant>().ok(), Some(variant));
            assert_eq!(variant.to_string(), new);
            assert_eq!(serde_json::from_str::<Variant>(&format!("{old:?}")).ok(), Some(variant));
            assert_eq!(serde_json::to_string(&variant).ok(), Some(format!("{new:?}")));
        }
        let message = "separable-cross".parse::<Variant>().err().map(|e| e.to_string()).unwrap_or_default();
        assert!(message.contains("cross-polar") && !message.contains("separable-polar"), "{message}");
    }

    /// Each hand-ordered `ALL` holds every variant once, in the declaration's order (what
    /// strum's `VARIANTS` lists), so a variant added to an enum is not left out of the loops.
    #[test]
    fn every_all_lists_every_variant() {
        use strum::VariantArray;
        assert_eq!(Technique::ALL, Technique::VARIANTS);
        assert_eq!(Variant::ALL, Variant::VARIANTS);
        assert_eq!(Preset::ALL, Preset::VARIANTS);
        assert_eq!(TapLayout::ALL, TapLayout::VARIANTS);
        assert_eq!(TapDepth::ALL, TapDepth::VARIANTS);
        assert_eq!(BlurKind::ALL, BlurKind::VARIANTS);
        assert_eq!(AoScale::ALL, AoScale::VARIANTS);
        assert_eq!(Downsample::ALL, Downsample::VARIANTS);
        assert_eq!(Upsample::ALL, Upsample::VARIANTS);
        assert_eq!(crate::ao::temporal::BlurOrder::ALL, crate::ao::temporal::BlurOrder::VARIANTS);
        // the names, as the command line, scene files and reports spell them
        let names = |all: &[Variant]| all.iter().map(|v| v.name()).collect::<Vec<_>>().join(" ");
        assert_eq!(names(&Variant::ALL), "full separable separable-global cross-naive cross-polar separable-whole-lines single-axis single-axis-2k");
        assert_eq!(TapDepth::ALL.map(TapDepth::name), ["gbuffer", "r32f", "r16f"]);
        assert_eq!(Technique::ALL.map(Technique::name), ["crytek", "vo", "hbao", "gtao", "vb"]);
        assert_eq!("vbao".parse::<Technique>().ok(), Some(Technique::Vb), "vb's other name");
    }

    #[test]
    fn presets_map_to_the_nearest_sample_count() {
        // The full grid takes k² taps, the star k(k − 1), a cross about 2k.
        assert_eq!(Preset::Ultra.size_for(Technique::Crytek, Variant::Full), 7); // 49 taps for 54
        assert_eq!(Preset::Ultra.size_for(Technique::Gtao, Variant::Full), 7); // 42 (9: 72)
        assert_eq!(Preset::High.size_for(Technique::Gtao, Variant::Full), 5); // 20 for 18
        assert_eq!(Preset::Low.size_for(Technique::Hbao, Variant::SeparableNaive), 3); // 4 for 4
        assert_eq!(Preset::Ultra.size_for(Technique::Hbao, Variant::SeparableNaive), 27); // 52 for 54
        // vb's star and cross take GTAO's taps: the same k at every preset
        assert_eq!(Preset::High.size_for(Technique::Vb, Variant::Full), 5); // 20 for 18
        assert_eq!(Preset::Medium.size_for(Technique::Vb, Variant::SeparableNaive), 5); // 8 for 8
        assert_eq!(Preset::Ultra.size_for(Technique::Vb, Variant::SeparableNaive), 27); // 52 for 54
        for technique in Technique::ALL {
            for variant in Variant::all_for(technique) {
                let mut last = 0;
                for preset in Preset::ALL {
                    let k = preset.size_for(technique, variant);
                    assert!(k % 2 == 1 && k >= last, "{technique} {variant} {preset}: k = {k}");
                    last = k;
                }
            }
        }
    }
}
