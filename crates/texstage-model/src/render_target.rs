//! What a render target's format does to a frame, for the GPU draw and the
//! reference alike: the clear value it stores and the render state it
//! applies (a format without alpha bits drops written alpha).

use crate::scene::TargetFormat;
use crate::setup::RenderState;

/// `render` as a target of `format` applies it: a format without alpha
/// (X8R8G8B8, X1R5G5B5, R5G6B5) drops written alpha, so its write mask
/// loses ALPHA; with the clear alpha of 1 ([`target_clear`]) the
/// destination alpha blending reads is 1, as Direct3D reads an X channel.
pub fn target_render_state(render: &RenderState, format: TargetFormat) -> RenderState {
    let mut r = *render;
    if format.lacks_alpha() {
        r.color_write_enable &= 0x7;
    }
    r
}

/// The clear colour a target of `format` stores: alpha 1 without alpha bits.
pub fn target_clear(clear: [f32; 4], format: TargetFormat) -> [f32; 4] {
    if format.lacks_alpha() {
        [clear[0], clear[1], clear[2], 1.0]
    } else {
        clear
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_without_alpha_drop_alpha_writes_and_clear_alpha_to_one() {
        let render = RenderState::default();
        let x = target_render_state(&render, TargetFormat::X8R8G8B8);
        assert_eq!(x.color_write_enable, render.color_write_enable & 0x7);
        assert_eq!(target_render_state(&render, TargetFormat::A8R8G8B8), render);
        let clear = [0.25, 0.5, 0.75, 0.0];
        assert_eq!(target_clear(clear, TargetFormat::R5G6B5), [0.25, 0.5, 0.75, 1.0]);
        assert_eq!(target_clear(clear, TargetFormat::A1R5G5B5), clear);
    }
}
