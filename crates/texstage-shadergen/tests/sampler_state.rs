//! Sampler state is Vulkan sampler objects, not shader code: it never
//! changes the key, and `dropped_state` names what cannot change the pixel.

use std::path::Path;

use texstage_model::sampler::{MipFilter, TextureAddress, TextureFilter};
use texstage_model::tss::parse_tss;
use texstage_model::{TextureKind, MAX_STAGES};
use texstage_shadergen::{dropped_state, ShaderKey, Tier};

const SETUP: &str = "SetTexture(0, \"a.png\");
SetSamplerState(0, D3DSAMP_MAGFILTER, D3DTEXF_LINEAR);
SetSamplerState(0, D3DSAMP_ADDRESSW, D3DTADDRESS_CLAMP);
SetSamplerState(0, D3DSAMP_BORDERCOLOR, 0xff00ff00);
SetSamplerState(0, D3DSAMP_MAXMIPLEVEL, 2);
SetSamplerState(0, D3DSAMP_MAXANISOTROPY, 1);
SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG1);
SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_DIFFUSE);
SetTextureStageState(0, D3DTSS_ALPHAARG1, D3DTA_DIFFUSE);
SetSamplerState(0, D3DSAMP_MINFILTER, D3DTEXF_LINEAR);
";

#[test]
fn sampler_state_never_changes_the_key() {
    let bound = [Some(TextureKind::Flat); MAX_STAGES];
    let mut setup = texstage_model::StageSetup::default();
    let plain = ShaderKey::new(&setup, &bound, Tier::Fast);
    for s in &mut setup.samplers {
        s.mag_filter = TextureFilter::Linear;
        s.address_u = TextureAddress::Border;
        s.border_color = 0x1234_5678;
        s.mip_filter = MipFilter::Linear;
        s.mip_lod_bias = -2.0;
    }
    assert_eq!(ShaderKey::new(&setup, &bound, Tier::Fast), plain);
}

#[test]
fn dropped_sampler_state_is_explained() {
    let setup = parse_tss(SETUP, Path::new("s.tss")).expect("parses");
    let dropped = |setup: &texstage_model::StageSetup| {
        let key = ShaderKey::new(setup, &[Some(TextureKind::Flat); MAX_STAGES], Tier::Fast);
        dropped_state(setup, &key)
            .into_iter()
            .map(|d| format!("{}: {}", d.state, d.reason))
            .collect::<Vec<_>>()
    };
    // Stage 0 reads DIFFUSE only: every sampler state of it is dead.
    let all = dropped(&setup);
    assert!(
        all.contains(&"stage 0 MAGFILTER: the stage samples no texture".to_string()),
        "{all:#?}"
    );
    assert!(
        all.contains(&"stage 0 MINFILTER: the stage samples no texture".to_string()),
        "{all:#?}"
    );
    // Sampling the texture, the filters count; the rest still cannot.
    let mut sampled = setup.clone();
    sampled.stages[0].color.args[1].source = texstage_model::ArgSource::Texture;
    let some = dropped(&sampled);
    for want in [
        "stage 0 ADDRESSW: 2D textures have no w coordinate",
        "stage 0 BORDERCOLOR: neither ADDRESSU nor ADDRESSV is BORDER",
        "stage 0 MAXMIPLEVEL: MIPFILTER is NONE: only the full-size image is sampled",
        "stage 0 MAXANISOTROPY: anisotropic filtering is read as LINEAR",
    ] {
        assert!(some.contains(&want.to_string()), "{want}\n{some:#?}");
    }
    assert!(!some.iter().any(|d| d.contains("FILTER: ")), "{some:#?}");
}
