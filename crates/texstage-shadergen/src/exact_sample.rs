//! How an exact-tier stage samples its texture (docs/tiers.md, "exact",
//! "Coordinates" and "Filtering"), written into the fragment shader by
//! [`crate::exact_gen`]: the coordinate set as interpolated, the texture
//! matrix applied here in `f32` (`precise`, the reference's order: the
//! float tiers apply it in the vertex shader instead), the texel-space
//! position with 8 sub-texel bits, a preceding bump stage's offset, then
//! POINT or LINEAR in fixed point over `texelFetch` taps, or a cube face's
//! integer position and the face filtered with CLAMP. The luminance of a
//! BUMPENVMAPLUMINANCE stage scales the texel last.

use std::fmt::Write as _;

use texstage_model::sampler::{TextureAddress, TextureFilter};

use crate::exact::ExactSampler;
use crate::exact_gen::Writer;
use crate::interface::{UniformSlot, VertexInput};
use crate::key::{KeyStage, StageTexture};

/// The library's name for an address mode.
fn address_constant(a: TextureAddress) -> &'static str {
    match a {
        TextureAddress::Wrap => "TSX_WRAP",
        TextureAddress::Mirror => "TSX_MIRROR",
        TextureAddress::Clamp => "TSX_CLAMP",
        TextureAddress::Border => "TSX_BORDER",
        TextureAddress::MirrorOnce => "TSX_MIRRORONCE",
    }
}

fn filter_function(f: TextureFilter) -> &'static str {
    match f {
        TextureFilter::Point => "tsx_point",
        TextureFilter::Linear => "tsx_linear",
    }
}

impl Writer<'_> {
    /// Writes `ivec4 t<n>`, stage `st`'s filtered texel as integers;
    /// `bump` is the preceding bump stage and whether it is
    /// BUMPENVMAPLUMINANCE.
    pub(crate) fn sample(&mut self, st: &KeyStage, bump: Option<(u8, bool)>) {
        let n = st.index;
        let texcoord = match st.texture {
            StageTexture::None => return,
            StageTexture::Unbound => {
                let _ = writeln!(self.body, "    ivec4 t{n} = TSX_UNBOUND; // unbound texture");
                return;
            }
            StageTexture::Bound { texcoord } => texcoord,
        };
        self.needs.samplers.insert(n);
        // Set by the key for every exact-tier stage that samples a bound
        // texture; a key built for another tier and relabelled reads as
        // Direct3D's default sampler state.
        let sampler = st
            .exact_sampler
            .unwrap_or_else(|| ExactSampler::new(&Default::default(), st.cube));
        let tc = self.coordinate_set(st, texcoord);
        let filter = filter_function(sampler.mag);
        if st.cube {
            let dir = match st.transform.map_or(3, |t| t.count) {
                1 => format!("vec3({tc}.x, 0.0, 0.0)"),
                2 => format!("vec3({tc}.xy, 0.0)"),
                _ => format!("{tc}.xyz"),
            };
            let _ = writeln!(self.body, "    ivec2 size{n} = textureSize(ts_tex{n}, 0).xy;");
            let _ = writeln!(
                self.body,
                "    ivec3 pos{n} = tsx_cube_position({dir}, size{n}.x); // face, Xs, Ys"
            );
            // A cube stage keeps its direction: a preceding bump stage's 2D
            // offset does not apply (as the float tiers and the reference).
            let _ = writeln!(
                self.body,
                "    ivec4 t{n} = {filter}(ts_tex{n}, pos{n}.x, pos{n}.yz, size{n}); // {sampler}"
            );
        } else {
            let uv = match st.transform.map(|t| t.count) {
                Some(1) => format!("vec2({tc}.x, 0.0)"),
                _ => format!("{tc}.xy"),
            };
            let _ = writeln!(self.body, "    ivec2 size{n} = textureSize(ts_tex{n}, 0);");
            let _ = writeln!(self.body, "    ivec2 xs{n} = tsx_position({uv}, size{n});");
            if let Some((prev, _)) = bump {
                let m = self.uniform(UniformSlot::BumpEnvMat(prev));
                let _ = writeln!(
                    self.body,
                    "    xs{n} += tsx_bump_offset(t{prev}, {m}, size{n}); // stage {prev}'s bump, 1/256 texel"
                );
            }
            let [u, v] = sampler.address.map(address_constant);
            let [r, g, b, a] = sampler.border_bytes();
            let _ = writeln!(
                self.body,
                "    ivec4 t{n} = {filter}(ts_tex{n}, xs{n}, size{n}, ivec2({u}, {v}), ivec4({r}, {g}, {b}, {a})); // {sampler}"
            );
        }
        if let Some((prev, true)) = bump {
            let l = self.uniform(UniformSlot::BumpEnvLuminance(prev));
            let _ = writeln!(
                self.body,
                "    t{n} = tsx_m(t{n}, ivec4(tsx_luminance(t{prev}, {l}))); // stage {prev}'s luminance"
            );
        }
    }

    /// The coordinate set stage `st` reads, after its texture matrix when
    /// it has one (all four columns, in the reference's order; COUNT picks
    /// the components the caller keeps). The key drops an identity matrix
    /// (COUNT2+ on a 2D stage, COUNT3+ on a cube): the set is then read as
    /// it is, which equals the doc's sum of products by 1 and 0 for finite
    /// coordinates. They differ only where a component is infinite (the
    /// doc's sum has inf·0 = NaN there, read as 0) and in the sign of a
    /// zero, which no texel position sees.
    fn coordinate_set(&mut self, st: &KeyStage, set: u8) -> String {
        let n = st.index;
        let raw = self.varying(VertexInput::TexCoord(set));
        if !st.transform.is_some_and(|t| t.matrix) {
            return raw;
        }
        let rows: Vec<String> = (0..4)
            .map(|r| self.uniform(UniformSlot::TexMatrix(n, r)))
            .collect();
        let _ = writeln!(
            self.body,
            "    vec4 tc{n} = tsx_transform({raw}, {}); // D3DTSS_TEXTURETRANSFORMFLAGS",
            rows.join(", ")
        );
        format!("tc{n}")
    }
}
