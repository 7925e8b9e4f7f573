//! The GPU's own interpolants, read back per pixel: draws the scene's
//! vertices with the capture shaders of [`texstage_shadergen::capture`]
//! (one draw per scalar, exact float bits through the RGBA8 target) and
//! turns them into the same [`Sample`]s the CPU rasteriser produces, so the
//! reference can evaluate exactly the pixels the GPU shaded — every covered
//! pixel, triangle edges included, with the device's derivatives.

use texstage_model::{HostVertex, RenderState, MAX_STAGES};
use texstage_reference::{Derivatives, PixelInputs};
use texstage_shadergen::capture::{self, CaptureLayout, CaptureScalar, COVERED};
use texstage_shadergen::ShaderSource;
use texstage_vk as vk;

use crate::pipeline_state::PipelineState;
use crate::render::{DrawOptions, PipelineKey, RenderError, Renderer};
use texstage_reference::frame::Sample;

/// Per-pixel GPU interpolants of one draw, rows top first.
#[derive(Debug, Clone)]
pub struct CapturedInterpolants {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The coordinate sets captured (others read 0).
    pub sets: Vec<u8>,
    /// One entry per pixel: `None` where no triangle covered it. Captured
    /// samples carry `edge_distance = f32::INFINITY`: coverage is the
    /// GPU's, so no pixel needs skipping.
    pub samples: Vec<Option<Sample>>,
}

impl CapturedInterpolants {
    /// The sample at pixel (x, y), if covered.
    pub fn at(&self, x: u32, y: u32) -> Option<&Sample> {
        if x >= self.width || y >= self.height {
            return None;
        }
        self.samples[(y * self.width + x) as usize].as_ref()
    }
}

impl Renderer {
    /// Draws all of `vertices` (assembled as `options.primitive`,
    /// pixel centres `options.centre`) with the capture shaders and reads
    /// back diffuse, specular (`flat`: the provoking vertex's, as
    /// SHADEMODE FLAT draws them), depth, and the coordinates and coarse
    /// derivatives of `sets`, as the GPU interpolated them.
    pub fn capture_interpolants(
        &mut self,
        vertices: &[HostVertex],
        size: [u32; 2],
        sets: impl IntoIterator<Item = u8>,
        options: DrawOptions<'_>,
        flat: bool,
    ) -> Result<CapturedInterpolants, RenderError> {
        let layout = CaptureLayout::new(sets).with_flat_colors(flat);
        // Through the shader and pipeline caches: compiled once per layout.
        let key = PipelineKey {
            source: ShaderSource::Capture(layout.clone()),
            state: PipelineState::new(&RenderState::default()),
            topology: options.topology(),
            format: vk::TargetFormat::Rgba8Unorm,
        };
        self.ensure_pipeline(&key, |error| RenderError::Shader {
            file: "interpolant capture shader".into(),
            error,
        })?;
        let (ctx, pipeline, _) = self.built(&key);
        let vertex_data = HostVertex::to_floats(vertices);
        let scalars = layout.scalars();
        let pixels = (size[0] * size[1]) as usize;
        let mut planes: Vec<Vec<f32>> = Vec::with_capacity(scalars.len());
        for index in 0..scalars.len() {
            let select = capture::select_bytes(index);
            let out = ctx.draw(
                pipeline,
                &vk::DrawInputs {
                    width: size[0],
                    height: size[1],
                    vertex_data: &vertex_data,
                    vertex_count: vertices.len() as u32,
                    uniform_data: Some(&select),
                    textures: &[],
                    clear_color: vk::ClearColor::Unit([0.0; 4]),
                    frames: 1,
                    viewport_offset: options.viewport_offset(),
                    initial_rgba8: None,
                },
            )?;
            let plane = out
                .rgba8
                .chunks_exact(4)
                .map(|p| capture::unpack([p[0], p[1], p[2], p[3]]))
                .collect::<Vec<f32>>();
            debug_assert_eq!(plane.len(), pixels);
            planes.push(plane);
        }
        let samples = (0..pixels).map(|i| assemble(&scalars, &planes, i)).collect();
        Ok(CapturedInterpolants {
            width: size[0],
            height: size[1],
            sets: layout.sets,
            samples,
        })
    }
}

/// One pixel's [`Sample`] from the captured planes; `None` when uncovered.
fn assemble(scalars: &[CaptureScalar], planes: &[Vec<f32>], pixel: usize) -> Option<Sample> {
    use CaptureScalar as S;
    let mut inputs = PixelInputs {
        diffuse: [0.0; 4],
        specular: [0.0; 4],
        texcoords: [[0.0; 4]; MAX_STAGES],
        depth: 0.0,
    };
    let mut derivatives = [Derivatives::default(); MAX_STAGES];
    for (s, plane) in scalars.iter().zip(planes) {
        let v = plane[pixel];
        match *s {
            // Bit-exact: the shader wrote COVERED's bits, the clear wrote 0.
            S::Coverage if v.to_bits() != COVERED.to_bits() => return None,
            S::Coverage => {}
            S::Depth => inputs.depth = v,
            S::Diffuse(c) => inputs.diffuse[usize::from(c)] = v,
            S::Specular(c) => inputs.specular[usize::from(c)] = v,
            S::TexCoord(set, c) => inputs.texcoords[usize::from(set)][usize::from(c)] = v,
            S::TexCoordDx(set, c) => derivatives[usize::from(set)].dx[usize::from(c)] = v,
            S::TexCoordDy(set, c) => derivatives[usize::from(set)].dy[usize::from(c)] = v,
        }
    }
    Some(Sample {
        inputs,
        edge_distance: f32::INFINITY,
        texcoord_derivatives: derivatives,
    })
}
