//! What the reference draws for one pass: the pass's vertices with texgen
//! done per vertex on the CPU by the reference's own formulas
//! ([`crate::texgen`]), so the rasteriser interpolates the generated
//! coordinates exactly as the GPU interpolates the vertex shader's output
//! (Direct3D texgen is per vertex).
//!
//! The rasteriser interpolates coordinate *sets*, but texgen is per
//! *stage*; so when a stage generates, every active stage n gets the
//! coordinate it sees in set slot n (generated, or a copy of its
//! TEXCOORDINDEX set), and the returned setup reads set n at stage n with
//! no texgen. The texture transform then applies to the generated
//! coordinate, as in Direct3D.

use texstage_model::assembly::as_triangle_list;
use texstage_model::scene::PixelCentre;
use texstage_model::texgen::TexGen;
use texstage_model::vertices::Primitive;
use texstage_model::{HostVertex, StageSetup, MAX_STAGES};

use super::raster::{rasterize_rows_with, rasterize_with, sample_at_with, RasterOptions, Sample};

/// The vertices and setup the reference evaluates for `setup` drawn over
/// `vertices`. Unchanged when no active stage generates.
pub fn reference_vertices(setup: &StageSetup, vertices: &[HostVertex]) -> (Vec<HostVertex>, StageSetup) {
    let active = setup.active_stage_count();
    let generates = setup.stages[..active].iter().any(|s| s.texgen.generates());
    if !generates || setup.stages[..active].iter().any(|s| s.texcoord_index > 7) {
        return (vertices.to_vec(), setup.clone());
    }
    let mut out = vertices.to_vec();
    for (v, src) in out.iter_mut().zip(vertices) {
        let three = |[x, y, z, _]: [f32; 4]| [x, y, z];
        let (p, n) = (three(src.camera_position), three(src.camera_normal));
        for (i, stage) in setup.stages.iter().enumerate().take(active) {
            let set = stage.texcoord_index as usize;
            let coord = crate::texgen::generate(stage.texgen, p, n).unwrap_or(src.texcoords[set]);
            v.texcoords[i] = coord;
        }
    }
    let mut remapped = setup.clone();
    for (i, stage) in remapped.stages.iter_mut().enumerate().take(MAX_STAGES) {
        if i < active {
            stage.texcoord_index = i as u32;
            stage.texgen = TexGen::PassThru;
        }
    }
    (out, remapped)
}

/// One pass as the reference draws it.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceDraw {
    /// The vertices with texgen done ([`reference_vertices`]).
    pub vertices: Vec<HostVertex>,
    /// How they form triangles.
    pub primitive: Primitive,
    /// The setup the reference evaluates (a generating stage n reads set n).
    pub setup: StageSetup,
}

impl ReferenceDraw {
    /// `setup` drawn over `vertices` assembled as `primitive`.
    pub fn new(setup: &StageSetup, vertices: &[HostVertex], primitive: Primitive) -> Self {
        let (vertices, setup) = reference_vertices(setup, vertices);
        Self {
            vertices,
            primitive,
            setup,
        }
    }

    /// The coordinate sets the active stages read: what an interpolant
    /// capture must record.
    pub fn sets_read(&self) -> Vec<u8> {
        let setup = &self.setup;
        setup.stages[..setup.active_stage_count()]
            .iter()
            .map(|s| (s.texcoord_index & 7) as u8)
            .collect()
    }

    /// The rasteriser's options for this draw: pixel centres `centre`,
    /// flat shading as the setup's SHADEMODE says.
    pub fn raster_options(&self, centre: PixelCentre) -> RasterOptions {
        RasterOptions {
            centre,
            flat: self.setup.render.shade_mode.is_flat(),
        }
    }

    /// The CPU rasteriser's interpolants for every pixel of a `size` target.
    pub fn rasterize(&self, size: [u32; 2], centre: PixelCentre) -> Vec<Option<Sample>> {
        let list = as_triangle_list(&self.vertices, self.primitive);
        rasterize_with(&list, size, self.raster_options(centre))
    }

    /// The CPU rasteriser's interpolants for the rows `rows` of a `size`
    /// target only ([`rasterize_rows_with`]).
    pub fn rasterize_rows(
        &self,
        size: [u32; 2],
        centre: PixelCentre,
        rows: std::ops::Range<u32>,
    ) -> Vec<Option<Sample>> {
        let list = as_triangle_list(&self.vertices, self.primitive);
        rasterize_rows_with(&list, size, rows, self.raster_options(centre))
    }

    /// The CPU rasteriser's interpolants at pixel (x, y) of a `size`
    /// target alone: one pixel's work, whatever the target's size.
    pub fn sample_at(&self, size: [u32; 2], centre: PixelCentre, x: u32, y: u32) -> Option<Sample> {
        let list = as_triangle_list(&self.vertices, self.primitive);
        sample_at_with(&list, size, x, y, self.raster_options(centre))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use texstage_model::stage::TextureOp;

    #[test]
    fn generating_stages_get_their_coordinate_in_their_own_slot() {
        let mut setup = StageSetup::default();
        setup.stages[0].texcoord_index = 3;
        setup.stages[1].color.op = TextureOp::Modulate;
        setup.stages[1].texgen = TexGen::CameraSpaceNormal;
        let mut v = vec![HostVertex::default()];
        v[0].texcoords[3][0] = 0.25;
        v[0].camera_normal[..3].copy_from_slice(&[0.0, 0.6, -0.8]);
        let (out, s) = reference_vertices(&setup, &v);
        let at = |set: usize| &out[0].texcoords[set][..];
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
