//! What a draw with the ubershader (`texstage_shadergen::uber`) hands the
//! device: the setup's canonical key and values packed into the
//! ubershader's uniform block, each stage slot's texture at the slot's 2D
//! or cube binding, and a 1×1 dummy at every binding the key leaves
//! unused (the ubershader declares them all: the price of compiling
//! nothing per setup).

use texstage_model::binding::StageBinding;
use texstage_model::StageSetup;
use texstage_shadergen::interface::SamplerView;
use texstage_shadergen::key::StageTexture;
use texstage_shadergen::uber::layout;
use texstage_shadergen::{GenError, SamplerSlot, ShaderKey, ShaderKind, ShaderSource, UberKey};
use texstage_vk as vk;

use crate::host_data::uniform_bytes;

/// The shader `kind` draws `key` with: its own specialised shader, or its
/// tier's ubershader ([`GenError::Uber`] where there is none).
pub fn shader_source(key: &ShaderKey, kind: ShaderKind) -> Result<ShaderSource, GenError> {
    Ok(match kind {
        ShaderKind::Specialised => ShaderSource::Stages(key.clone()),
        ShaderKind::Uber => ShaderSource::Uber(UberKey::of(key)?),
    })
}

/// The ubershader's uniform block for `key` drawn with `setup`'s values:
/// the floats exactly as a specialised shader's uniforms
/// ([`uniform_bytes`] of [`layout::float_slots`]), then the key
/// ([`layout::state_words`]).
pub fn state_bytes(key: &ShaderKey, setup: &StageSetup) -> Vec<u8> {
    let mut bytes = uniform_bytes(setup, &layout::float_slots(key));
    for word in layout::state_words(key) {
        bytes.extend_from_slice(&word.bytes());
    }
    debug_assert_eq!(bytes.len(), layout::block_bytes());
    bytes
}

/// The sampler binding and setup stage of every stage slot of `key` that
/// samples a bound texture: slot k's 2D or cube binding holds stage
/// `key.stages[k].index`'s texture.
pub fn bound_stages(key: &ShaderKey) -> Vec<(u32, usize)> {
    key.stages
        .iter()
        .enumerate()
        .filter(|(_, st)| matches!(st.texture, StageTexture::Bound { .. }))
        .map(|(k, st)| {
            let binding = if st.cube {
                layout::cube_binding(k as u8)
            } else {
                layout::flat_binding(k as u8)
            };
            (binding, usize::from(st.index))
        })
        .collect()
}

/// [`bound_stages`] as the draw binds them: each slot's sampler in the
/// ubershader's `samplers` (its interface) and its stage's binding from
/// `binding_of`.
// Invariants of the key and the ubershader interface, not of input.
#[allow(clippy::unreachable)]
pub fn bound_bindings<'a, 's>(
    key: &ShaderKey,
    samplers: &'s [SamplerSlot],
    binding_of: impl Fn(usize) -> Option<&'a StageBinding>,
) -> Vec<(&'s SamplerSlot, usize, &'a StageBinding)> {
    bound_stages(key)
        .into_iter()
        .map(|(binding, stage)| {
            let slot = samplers
                .iter()
                .find(|s| s.binding == binding)
                .unwrap_or_else(|| unreachable!("the ubershader declares every slot's bindings"));
            let texture = binding_of(stage)
                .unwrap_or_else(|| unreachable!("the key only samples stages with a texture bound"));
            (slot, stage, texture)
        })
        .collect()
}

/// One opaque white texel; six of them for a cube's faces.
static WHITE: [u8; 24] = [255; 24];

/// A 1×1 dummy (point-sampled, opaque white) for each of `interface`'s
/// sampler bindings not in `used`: a 2D texture, or a cube for a cube
/// binding (viewed as six layers where the exact tier fetches them). The ubershader reads none of them: its key samples only the
/// slots it binds.
pub fn dummy_textures(samplers: &[SamplerSlot], used: &[u32]) -> Vec<vk::TextureData<'static>> {
    samplers
        .iter()
        .filter(|s| !used.contains(&s.binding))
        .map(|s| {
            let cube = matches!(s.view, SamplerView::Cube | SamplerView::CubeLayers);
            vk::TextureData {
                binding: s.binding,
                width: 1,
                height: 1,
                rgba8: if cube { &WHITE[..] } else { &WHITE[..4] },
                cube,
                cube_as_layers: s.view == SamplerView::CubeLayers,
                ..vk::TextureData::default()
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use texstage_model::stage::{Arg, ArgSource, TextureOp};
    use texstage_model::TextureKind;
    use texstage_shadergen::Tier;

    use super::*;

    #[test]
    fn the_block_has_the_layouts_size_and_the_setups_floats() {
        let mut setup = StageSetup::default();
        setup.render.texture_factor = 0xff80_4020;
        let key = ShaderKey::new(&setup, &[Some(TextureKind::Flat); 8], Tier::Fast);
        let bytes = state_bytes(&key, &setup);
        assert_eq!(bytes.len(), layout::block_bytes());
        // TFACTOR is the first vec4, as a specialised shader's uniform reads it.
        let f = |i: usize| f32::from_le_bytes(bytes[4 * i..4 * i + 4].try_into().unwrap());
        assert_eq!(
            [f(0), f(1), f(2), f(3)],
            [128.0 / 255.0, 64.0 / 255.0, 32.0 / 255.0, 1.0]
        );
    }

    #[test]
    fn a_slot_binds_its_stages_texture_by_kind_and_dummies_fill_the_rest() {
        let mut setup = StageSetup::default();
        setup.stages[1].color.op = TextureOp::Modulate;
        setup.stages[1].color.args[1] = Arg::plain(ArgSource::Texture);
        let kinds = [
            Some(TextureKind::Flat),
            Some(TextureKind::Cube),
            None,
            None,
            None,
            None,
            None,
            None,
        ];
        let key = ShaderKey::new(&setup, &kinds, Tier::Fast);
        let bound = bound_stages(&key);
        assert_eq!(
            bound,
            vec![(layout::flat_binding(0), 0), (layout::cube_binding(1), 1)]
        );
        let glsl = texstage_shadergen::uber::generate(&UberKey::of(&key).unwrap()).unwrap();
        let used: Vec<u32> = bound.iter().map(|b| b.0).collect();
        let dummies = dummy_textures(&glsl.interface.samplers, &used);
        assert_eq!(dummies.len(), 2 * layout::SLOTS - 2);
        assert!(dummies.iter().all(|d| d.cube == (d.binding >= 10)));
        assert!(dummies
            .iter()
            .all(|d| d.rgba8.len() == if d.cube { 24 } else { 4 }));
    }
}
