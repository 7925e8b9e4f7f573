//! Primitive assembly: which vertices of a draw form each triangle, as
//! Direct3D and Vulkan assemble a triangle list or strip. The GPU does
//! this itself; the CPU rasteriser and the tests use these.

use crate::host_vertex::HostVertex;
use crate::vertices::Primitive;

/// The triangles of `count` vertices drawn as `primitive`, as vertex
/// indices, provoking (first) vertex first. A strip's triangle i is
/// (i, i+1, i+2) for even i and (i+1, i, i+2) for odd i, the order
/// Vulkan's TRIANGLE_STRIP uses (its first vertex is vertex i, the
/// provoking vertex of Vulkan's default first-vertex convention and the
/// vertex Direct3D's flat shading takes colours from: MSDN "Flat Shading
/// (Direct3D 9)" names the first vertex of the triangle).
pub fn triangles(count: usize, primitive: Primitive) -> Vec<[usize; 3]> {
    match primitive {
        Primitive::TriangleList => (0..count / 3).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect(),
        Primitive::TriangleStrip => (0..count.saturating_sub(2))
            .map(|i| {
                if i % 2 == 0 {
                    [i, i + 1, i + 2]
                } else {
                    [i, i + 2, i + 1]
                }
            })
            .collect(),
    }
}

/// `vertices` drawn as `primitive`, expanded to a triangle list.
pub fn as_triangle_list(vertices: &[HostVertex], primitive: Primitive) -> Vec<HostVertex> {
    triangles(vertices.len(), primitive)
        .into_iter()
        .flatten()
        .map(|i| vertices[i])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strips_alternate_winding_and_keep_the_first_vertex_first() {
        assert_eq!(
            triangles(5, Primitive::TriangleStrip),
            vec![[0, 1, 2], [1, 3, 2], [2, 3, 4]]
        );
        assert_eq!(triangles(6, Primitive::TriangleList), vec![[0, 1, 2], [3, 4, 5]]);
        let data: Vec<HostVertex> = (0..4)
            .map(|i| HostVertex {
                position: [i as f32; 4],
                ..Default::default()
            })
            .collect();
        let list = as_triangle_list(&data, Primitive::TriangleStrip);
        let order: Vec<f32> = list.iter().map(|v| v.position[0]).collect();
        assert_eq!(order, vec![0.0, 1.0, 2.0, 1.0, 3.0, 2.0]);
    }
}
