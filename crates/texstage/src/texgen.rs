//! Texgen for the reference: each vertex's generated coordinates computed on
//! the CPU with the reference's own formulas (`texstage_reference::texgen`)
//! from the host vertex's camera-space position and normal, written into the
//! vertex so the CPU rasteriser interpolates them exactly as the GPU
//! interpolates the vertex shader's output (Direct3D texgen is per vertex).
//!
//! The rasteriser interpolates coordinate *sets*, but texgen is per
//! *stage*; so when a stage generates, every active stage n gets the
//! coordinate it sees in set slot n (generated, or a copy of its
//! TEXCOORDINDEX set), and the returned setup reads set n at stage n with
//! no texgen. The texture transform then applies to the generated
//! coordinate, as in Direct3D.

use texstage_model::{StageSetup, MAX_STAGES};
use texstage_shadergen::{VertexInput, VERTEX_VEC4S};

const FLOATS: usize = VERTEX_VEC4S * 4;

fn slot(input: VertexInput) -> usize {
    4 * input.location() as usize
}

/// The vertices and setup the reference evaluates for `setup` drawn over
/// `vertices` (host layout). Unchanged when no active stage generates.
pub fn reference_vertices(setup: &StageSetup, vertices: &[f32]) -> (Vec<f32>, StageSetup) {
    let active = setup.active_stage_count();
    let generates = setup.stages[..active].iter().any(|s| s.texgen.generates());
    if !generates || setup.stages[..active].iter().any(|s| s.texcoord_index > 7) {
        return (vertices.to_vec(), setup.clone());
    }
    let mut out = vertices.to_vec();
    for (v, src) in out.chunks_exact_mut(FLOATS).zip(vertices.chunks_exact(FLOATS)) {
        let three = |input: VertexInput| {
            let o = slot(input);
            [src[o], src[o + 1], src[o + 2]]
        };
        let (p, n) = (
            three(VertexInput::CameraPosition),
            three(VertexInput::CameraNormal),
        );
        for (i, stage) in setup.stages.iter().enumerate().take(active) {
            let set = stage.texcoord_index as u8;
            let o = slot(VertexInput::TexCoord(set));
            let coord = texstage_reference::texgen::generate(stage.texgen, p, n).unwrap_or([
                src[o],
                src[o + 1],
                src[o + 2],
                src[o + 3],
            ]);
            let d = slot(VertexInput::TexCoord(i as u8));
            v[d..d + 4].copy_from_slice(&coord);
        }
    }
    let mut remapped = setup.clone();
    for (i, stage) in remapped.stages.iter_mut().enumerate().take(MAX_STAGES) {
        if i < active {
            stage.texcoord_index = i as u32;
            stage.texgen = texstage_model::texgen::TexGen::PassThru;
        }
    }
    (out, remapped)
}

#[cfg(test)]
mod tests {
    use super::*;
    use texstage_model::stage::TextureOp;
    use texstage_model::texgen::TexGen;

    #[test]
    fn generating_stages_get_their_coordinate_in_their_own_slot() {
        let mut setup = StageSetup::default();
        setup.stages[0].texcoord_index = 3;
        setup.stages[1].color.op = TextureOp::Modulate;
        setup.stages[1].texgen = TexGen::CameraSpaceNormal;
        let mut v = vec![0.0f32; FLOATS];
        v[slot(VertexInput::TexCoord(3))] = 0.25;
        let n = slot(VertexInput::CameraNormal);
        v[n..n + 3].copy_from_slice(&[0.0, 0.6, -0.8]);
        let (out, s) = reference_vertices(&setup, &v);
        let at = |set: u8| &out[slot(VertexInput::TexCoord(set))..][..4];
        assert_eq!(at(0), &[0.25, 0.0, 0.0, 0.0]);
        assert_eq!(at(1), &[0.0, 0.6, -0.8, 1.0]);
        assert_eq!(
            (s.stages[0].texcoord_index, s.stages[1].texgen),
            (0, TexGen::PassThru)
        );
        // Without texgen nothing changes.
        let (same, s2) = reference_vertices(&StageSetup::default(), &v);
        assert_eq!((same, s2), (v, StageSetup::default()));
    }
}
