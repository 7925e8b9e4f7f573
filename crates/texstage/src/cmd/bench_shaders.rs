//! `texstage bench`'s shader-kind axis (`--shaders specialised,uber`,
//! docs/shaders.md): parsing the list, and warming an ubershader renderer
//! so that its rows measure what the ubershader is for, a warm process's
//! first frame of a setup it never drew, compiling nothing.

use std::path::Path;

use anyhow::{bail, Result};
use texstage::render::PreparedSetup;
use texstage::Renderer;
use texstage_model::scene::Scene;
use texstage_model::stage::{Arg, ArgSource, TextureOp};
use texstage_model::{StageSetup, TextureImage, MAX_STAGES};
use texstage_shadergen::{ShaderKind, TierKind};

/// The kinds `--shaders` names, comma-separated, or `all`.
pub(crate) fn parse_shader_kinds(s: &str) -> Result<Vec<ShaderKind>> {
    if s.trim().eq_ignore_ascii_case("all") {
        return Ok(ShaderKind::ALL.to_vec());
    }
    let mut kinds = Vec::new();
    for name in s.split(',').map(str::trim) {
        let Some(kind) = ShaderKind::from_name(&name.to_ascii_lowercase()) else {
            let names: Vec<&str> = ShaderKind::ALL.iter().map(|k| k.name()).collect();
            bail!(
                "unknown shader kind {name:?} in --shaders {s:?}\n  help: the kinds are {} (or all)",
                names.join(", ")
            );
        };
        if !kinds.contains(&kind) {
            kinds.push(kind);
        }
    }
    Ok(kinds)
}

/// A setup no bench scene draws (ADDSMOOTH of the texture and TFACTOR, the
/// alpha SELECTARG2 of the diffuse) over a 1×1 texture, with `render`'s
/// blending and the rest of its render state: what warms an ubershader
/// renderer without drawing any row's setup.
fn warm_up_setup(render: &texstage_model::RenderState) -> PreparedSetup {
    let mut setup = StageSetup {
        render: *render,
        ..StageSetup::default()
    };
    setup.render.texture_factor = 0xff33_6699;
    setup.stages[0].color.op = TextureOp::AddSmooth;
    setup.stages[0].color.args[2] = Arg::plain(ArgSource::TFactor);
    setup.stages[0].alpha.op = TextureOp::SelectArg2;
    setup.stages[0].alpha.args[2] = Arg::plain(ArgSource::Diffuse);
    let mut textures: [Option<TextureImage>; MAX_STAGES] = Default::default();
    textures[0] = Some(TextureImage::solid(1, 1, [90, 160, 30, 255]));
    PreparedSetup::flat(setup, textures)
}

/// Compiles `renderer`'s ubershader at `tier` and builds its pipeline for
/// the first pass of `first_scene` (its geometry, target format and
/// blending) by drawing [`warm_up_setup`] there at 8×8: a row's first
/// frame then runs no glslang, and builds a pipeline only for a blend
/// state, topology or target format the warm-up did not have.
pub(crate) fn warm_ubershader(renderer: &mut Renderer, tier: TierKind, first_scene: &Path) -> Result<()> {
    let mut scene = Scene::load(first_scene)?;
    scene.size = [8, 8];
    let passes = texstage::render::prepare_passes(&scene)?;
    let reference = texstage_model::profile::find("reference")?;
    let warm = warm_up_setup(&passes[0].setup.render).at_tier(tier, &reference);
    renderer.render_passes(&scene, std::slice::from_ref(&warm), 1)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_parse_by_name_and_unknown_ones_list_the_kinds() {
        assert_eq!(parse_shader_kinds("uber").unwrap(), vec![ShaderKind::Uber]);
        assert_eq!(
            parse_shader_kinds("specialised, uber,uber").unwrap(),
            vec![ShaderKind::Specialised, ShaderKind::Uber]
        );
        assert_eq!(parse_shader_kinds("all").unwrap(), ShaderKind::ALL.to_vec());
        let e = parse_shader_kinds("specialised,mega").unwrap_err().to_string();
        assert!(
            e.contains("unknown shader kind \"mega\"") && e.contains("specialised, uber"),
            "{e}"
        );
    }
}
