//! The one host vertex layout: what texstage uploads for every draw, what
//! the generated vertex shader reads (its attribute locations are the
//! slots here), and what the CPU rasteriser, per-vertex texgen and the
//! tests build and read.
//!
//! A vertex is 13 `vec4`s in this order: clip-space position (Direct3D's
//! y-up convention), diffuse, specular, texture-coordinate sets 0–7, and
//! the camera-space position (x, y, z, 1) and normal (x, y, z, 0) that
//! texgen reads. Camera space is Direct3D's: x right, y up, z away from
//! the eye.

use crate::vertices::MAX_TEXCOORD_SETS;

/// One vertex as the host uploads it (`#[repr(C)]`: the field order is the
/// memory layout, [`HostVertex::STRIDE`] bytes per vertex).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HostVertex {
    /// Clip-space position (Direct3D convention: y up, z in 0..1).
    pub position: [f32; 4],
    /// Diffuse colour, unit RGBA.
    pub diffuse: [f32; 4],
    /// Specular colour, unit RGBA.
    pub specular: [f32; 4],
    /// Texture-coordinate sets 0..=7, (u, v, w, q).
    pub texcoords: [[f32; 4]; MAX_TEXCOORD_SETS],
    /// Camera-space position (x, y, z, 1), read by texgen.
    pub camera_position: [f32; 4],
    /// Camera-space normal (x, y, z, 0), read by texgen.
    pub camera_normal: [f32; 4],
}

/// One `vec4` slot of a [`HostVertex`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum VertexSlot {
    /// Clip-space position.
    Position,
    /// Vertex colour 0.
    Diffuse,
    /// Vertex colour 1.
    Specular,
    /// Texture-coordinate set 0..=7.
    TexCoord(u8),
    /// Camera-space position, for texgen.
    CameraPosition,
    /// Camera-space normal, for texgen.
    CameraNormal,
}

impl VertexSlot {
    /// The slot's index: its byte offset in the vertex over 16, and the
    /// attribute location a shader reads it at.
    pub const fn index(self) -> usize {
        HostVertex::offset_of(self) as usize / 16
    }
}

const _: () = assert!(size_of::<HostVertex>() == 16 * HostVertex::SLOTS);

impl HostVertex {
    /// `vec4`s per vertex.
    pub const SLOTS: usize = 3 + MAX_TEXCOORD_SETS + 2;
    /// Floats per vertex.
    pub const FLOATS: usize = 4 * Self::SLOTS;
    /// Bytes per vertex: the vertex buffer's stride.
    pub const STRIDE: u32 = size_of::<Self>() as u32;

    /// The byte offset of `slot` in the vertex, from the struct's own layout.
    pub const fn offset_of(slot: VertexSlot) -> u32 {
        use std::mem::offset_of;
        let bytes = match slot {
            VertexSlot::Position => offset_of!(HostVertex, position),
            VertexSlot::Diffuse => offset_of!(HostVertex, diffuse),
            VertexSlot::Specular => offset_of!(HostVertex, specular),
            VertexSlot::TexCoord(n) => offset_of!(HostVertex, texcoords) + 16 * n as usize,
            VertexSlot::CameraPosition => offset_of!(HostVertex, camera_position),
            VertexSlot::CameraNormal => offset_of!(HostVertex, camera_normal),
        };
        bytes as u32
    }

    /// The value in `slot`.
    pub fn slot(&self, slot: VertexSlot) -> [f32; 4] {
        match slot {
            VertexSlot::Position => self.position,
            VertexSlot::Diffuse => self.diffuse,
            VertexSlot::Specular => self.specular,
            VertexSlot::TexCoord(n) => self.texcoords[usize::from(n)],
            VertexSlot::CameraPosition => self.camera_position,
            VertexSlot::CameraNormal => self.camera_normal,
        }
    }

    /// The vertex's floats in memory order ([`HostVertex::FLOATS`] of them).
    pub fn floats(&self) -> impl Iterator<Item = f32> + '_ {
        [self.position, self.diffuse, self.specular]
            .into_iter()
            .chain(self.texcoords)
            .chain([self.camera_position, self.camera_normal])
            .flatten()
    }

    /// `vertices` as the floats a vertex buffer holds, for upload. (A copy:
    /// a borrowed view would need `unsafe`, which only texstage-vk has.)
    pub fn to_floats(vertices: &[HostVertex]) -> Vec<f32> {
        let mut out = Vec::with_capacity(vertices.len() * Self::FLOATS);
        for v in vertices {
            out.extend(v.floats());
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slots_follow_the_struct_layout_and_the_floats_follow_the_slots() {
        let slots = [VertexSlot::Position, VertexSlot::Diffuse, VertexSlot::Specular]
            .into_iter()
            .chain((0..8).map(VertexSlot::TexCoord))
            .chain([VertexSlot::CameraPosition, VertexSlot::CameraNormal]);
        let mut v = HostVertex::default();
        for (i, slot) in slots.clone().enumerate() {
            assert_eq!(slot.index(), i, "{slot:?}");
            assert_eq!(HostVertex::offset_of(slot), 16 * i as u32, "{slot:?}");
            let value = std::array::from_fn(|k| (4 * i + k) as f32);
            match slot {
                VertexSlot::Position => v.position = value,
                VertexSlot::Diffuse => v.diffuse = value,
                VertexSlot::Specular => v.specular = value,
                VertexSlot::TexCoord(n) => v.texcoords[usize::from(n)] = value,
                VertexSlot::CameraPosition => v.camera_position = value,
                VertexSlot::CameraNormal => v.camera_normal = value,
            }
            assert_eq!(v.slot(slot), value);
        }
        assert_eq!(HostVertex::STRIDE, 208);
        let floats = HostVertex::to_floats(&[v, v]);
        assert_eq!(floats.len(), 2 * HostVertex::FLOATS);
        for (i, f) in floats.iter().enumerate() {
            assert_eq!(*f, (i % HostVertex::FLOATS) as f32);
        }
    }
}
