//! The effects a scene can call for (the frame that renders them is `gpu::Frame`).

/// What a scene can call for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, strum::IntoStaticStr, strum::EnumMessage, strum::VariantArray)]
#[strum(serialize_all = "lowercase")]
pub enum Effect {
    /// Ambient occlusion, with the scene's technique and variant.
    Ao,
    /// The geometry-aware blur of the AO.
    Blur,
    /// The final shading: ambient (× AO), tone mapping, sRGB `final.png`.
    Shading,
    /// Direct light (Lambert + Blinn-Phong) from the scene's lights, in the final shading.
    Direct,
    /// Shadow maps for the lights that ask for them.
    Shadows,
    /// The bent normal beside the AO (GTAO's and vb's estimators give one), `bent.png` and `bent.exr`;
    /// with `shading`, the ambient light is the sky's gradient looked up along it.
    Bent,
}

impl Effect {
    pub const ALL: [Effect; 6] = [Effect::Ao, Effect::Blur, Effect::Shading, Effect::Direct, Effect::Shadows, Effect::Bent];


    /// The effect this one needs, if any.
    pub fn needs(self) -> Option<Effect> {
        match self {
            Effect::Blur | Effect::Bent => Some(Effect::Ao),
            Effect::Direct => Some(Effect::Shading),
            Effect::Shadows => Some(Effect::Direct),
            Effect::Ao | Effect::Shading => None,
        }
    }

    /// Checks that every effect's prerequisite is present; returns the first offender.
    pub fn check_set(effects: &[Effect]) -> std::result::Result<(), (Effect, Effect)> {
        for &e in effects {
            if let Some(needed) = e.needs() {
                if !effects.contains(&needed) {
                    return Err((e, needed));
                }
            }
        }
        Ok(())
    }
}

crate::ao::technique::impl_name_traits!(Effect, "effect");


#[cfg(test)]
mod tests {
    use super::Effect;

    /// `ALL` holds every effect once, in the declaration's order (strum's `VARIANTS`), and the
    /// names are the ones scene files and `--effects` spell.
    #[test]
    fn all_lists_every_effect_by_its_name() {
        use strum::VariantArray;
        assert_eq!(Effect::ALL, Effect::VARIANTS);
        assert_eq!(Effect::ALL.map(Effect::name), ["ao", "blur", "shading", "direct", "shadows", "bent"]);
        assert_eq!("shadows".parse::<Effect>().ok(), Some(Effect::Shadows));
    }
}
