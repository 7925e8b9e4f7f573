//! Format decoding checked against values worked out by hand from the
//! documented rules (module notes of `format` and `dxt`), never against
//! the decoder itself.

use super::*;
use crate::dxt::{decode_block, decode_blocks};
use crate::half::round as f16;

fn unorm(f: TextureFormat, v: u32) -> [u8; 4] {
    match f.decode_texel(v, &[]) {
        Texel::Unorm(t) => t,
        Texel::Float(t) => panic!("{f} decoded to floats {t:?}"),
    }
}

/// The texel as stored: floats rounded to f16, as the image keeps them.
fn signed(f: TextureFormat, v: u32) -> [f32; 4] {
    let img = f.decode_texels(1, 1, &[v], &[]);
    assert!(img.is_float(), "{f} must be float-stored");
    img.texel_f32(0, 0).unwrap()
}

#[test]
fn names_parse_with_or_without_prefix_in_any_case() {
    assert_eq!(TextureFormat::parse("R5G6B5"), Some(TextureFormat::R5G6B5));
    assert_eq!(TextureFormat::parse("d3dfmt_r5g6b5"), Some(TextureFormat::R5G6B5));
    assert_eq!(TextureFormat::parse("D3DFMT_DXT1"), Some(TextureFormat::Dxt1));
    assert_eq!(TextureFormat::parse("x8l8v8u8"), Some(TextureFormat::X8L8V8U8));
    assert_eq!(TextureFormat::parse("R5G5B5"), None);
    assert_eq!(TextureFormat::parse("D3DFMT_"), None);
    for f in TextureFormat::ALL {
        assert_eq!(TextureFormat::parse(f.name()), Some(f));
    }
}

#[test]
fn codes_and_sizes_are_d3d9types_values() {
    // d3d9types.h: D3DFMT_A8R8G8B8 = 21 … D3DFMT_V16U16 = 64; DXT1 = MAKEFOURCC('D','X','T','1').
    assert_eq!(TextureFormat::A8R8G8B8.code(), 21);
    assert_eq!(TextureFormat::R3G3B2.code(), 27);
    assert_eq!(TextureFormat::P8.code(), 41);
    assert_eq!(TextureFormat::A4L4.code(), 52);
    assert_eq!(TextureFormat::V16U16.code(), 64);
    assert_eq!(TextureFormat::Dxt1.code(), 0x3154_5844);
    assert_eq!(TextureFormat::Dxt5.code(), 0x3554_5844);
    assert_eq!(TextureFormat::R5G6B5.bits_per_texel(), 16);
    assert_eq!(TextureFormat::A4L4.bits_per_texel(), 8);
    assert_eq!(TextureFormat::Q8W8V8U8.bits_per_texel(), 32);
    assert_eq!(TextureFormat::Dxt1.bits_per_texel(), 4);
    assert_eq!(TextureFormat::Dxt3.block_bytes(), Some(16));
    assert_eq!(TextureFormat::L8.max_texel(), Some(0xff));
    assert_eq!(TextureFormat::V16U16.max_texel(), Some(0xffff_ffff));
    assert_eq!(TextureFormat::Dxt1.max_texel(), None);
}

#[test]
fn eight_bit_argb_and_x_formats() {
    assert_eq!(
        unorm(TextureFormat::A8R8G8B8, 0x8011_2233),
        [0x11, 0x22, 0x33, 0x80]
    );
    assert_eq!(
        unorm(TextureFormat::X8R8G8B8, 0x0011_2233),
        [0x11, 0x22, 0x33, 255]
    );
}

#[test]
fn five_and_six_bit_channels_expand_to_nearest() {
    // 5 bits: 1·255/31 = 8.23 → 8, 15 → 123.39 → 123, 16 → 131.61 → 132, 31 → 255.
    let r = |x: u32| unorm(TextureFormat::R5G6B5, x << 11)[0];
    assert_eq!([r(0), r(1), r(15), r(16), r(31)], [0, 8, 123, 132, 255]);
    // 6 bits: 1·255/63 = 4.05 → 4, 31 → 125.48 → 125, 32 → 129.52 → 130.
    let g = |x: u32| unorm(TextureFormat::R5G6B5, x << 5)[1];
    assert_eq!([g(1), g(31), g(32), g(63)], [4, 125, 130, 255]);
    assert_eq!(unorm(TextureFormat::R5G6B5, 0x0010), [0, 0, 132, 255]);
    // X1R5G5B5 ignores the top bit; A1R5G5B5 reads it as alpha 0 or 255.
    assert_eq!(unorm(TextureFormat::X1R5G5B5, 0x8000), [0, 0, 0, 255]);
    assert_eq!(unorm(TextureFormat::X1R5G5B5, 0x7c00), [255, 0, 0, 255]);
    assert_eq!(unorm(TextureFormat::A1R5G5B5, 0x8000), [0, 0, 0, 255]);
    assert_eq!(unorm(TextureFormat::A1R5G5B5, 0x7fff), [255, 255, 255, 0]);
    assert_eq!(unorm(TextureFormat::A1R5G5B5, 0x0021), [0, 8, 8, 0]);
}

#[test]
fn four_three_and_two_bit_channels() {
    // 4 bits: x·17.
    assert_eq!(unorm(TextureFormat::A4R4G4B4, 0x1234), [34, 51, 68, 17]);
    // R3G3B2: 3 bits 1 → 36.43 → 36, 3 → 109.29 → 109; 2 bits 1 → 85.
    assert_eq!(unorm(TextureFormat::R3G3B2, 0x20), [36, 0, 0, 255]);
    assert_eq!(unorm(TextureFormat::R3G3B2, 0x0c), [0, 109, 0, 255]);
    assert_eq!(unorm(TextureFormat::R3G3B2, 0x01), [0, 0, 85, 255]);
    assert_eq!(unorm(TextureFormat::R3G3B2, 0xff), [255, 255, 255, 255]);
}

#[test]
fn alpha_and_luminance_formats() {
    assert_eq!(unorm(TextureFormat::A8, 0x7f), [0, 0, 0, 127]);
    assert_eq!(unorm(TextureFormat::L8, 0x40), [64, 64, 64, 255]);
    assert_eq!(unorm(TextureFormat::A8L8, 0x8040), [64, 64, 64, 128]);
    assert_eq!(unorm(TextureFormat::A4L4, 0x3c), [204, 204, 204, 51]);
}

#[test]
fn p8_reads_peflags_as_alpha() {
    let palette = [0x80ff_0000, 0x0000_ff00];
    let img = TextureFormat::P8.decode_texels(2, 1, &[0, 1], &palette);
    assert_eq!(img.texel(0, 0), [255, 0, 0, 0x80]);
    assert_eq!(img.texel(1, 0), [0, 255, 0, 0]);
}

#[test]
fn v8u8_extremes() {
    // U = 0x7f = 127 → 1, V = 0x80 = −128 → −1; B and A read 1.
    assert_eq!(signed(TextureFormat::V8U8, 0x807f), [1.0, -1.0, 1.0, 1.0]);
    // −127 (0x81) → −1 too; 1 → 1/127.
    assert_eq!(
        signed(TextureFormat::V8U8, 0x0181),
        [-1.0, f16(1.0 / 127.0), 1.0, 1.0]
    );
    assert_eq!(
        signed(TextureFormat::V8U8, 0xff00),
        [0.0, f16(-1.0 / 127.0), 1.0, 1.0]
    );
}

#[test]
fn l6v5u5_extremes() {
    // U5 = 15 → 1; −16 (0x10) and −15 (0x11) → −1; V5 = 15 (bits 5–9); L6 = 63 → 1.
    assert_eq!(signed(TextureFormat::L6V5U5, 0x000f), [1.0, 0.0, 0.0, 1.0]);
    assert_eq!(signed(TextureFormat::L6V5U5, 0x0010)[0], -1.0);
    assert_eq!(signed(TextureFormat::L6V5U5, 0x0011)[0], -1.0);
    assert_eq!(signed(TextureFormat::L6V5U5, 15 << 5)[1], 1.0);
    assert_eq!(signed(TextureFormat::L6V5U5, 16 << 5)[1], -1.0);
    assert_eq!(signed(TextureFormat::L6V5U5, 0xfc00), [0.0, 0.0, 1.0, 1.0]);
    let t = signed(TextureFormat::L6V5U5, (1 << 10) | (0x1f << 5) | 1);
    assert_eq!(t, [f16(1.0 / 15.0), f16(-1.0 / 15.0), f16(1.0 / 63.0), 1.0]);
}

#[test]
fn x8l8v8u8_and_q8w8v8u8_extremes() {
    // U = 0x80 (−128), V = 0x81 (−127), L = 255; the X byte is ignored.
    assert_eq!(
        signed(TextureFormat::X8L8V8U8, 0xabff_8180),
        [-1.0, -1.0, 1.0, 1.0]
    );
    assert_eq!(
        signed(TextureFormat::X8L8V8U8, 0x0040_7f01)[..3],
        [f16(1.0 / 127.0), 1.0, f16(64.0 / 255.0)]
    );
    // Q8W8V8U8: all four signed, R = U … A = Q.
    assert_eq!(
        signed(TextureFormat::Q8W8V8U8, 0x7f80_817f),
        [1.0, -1.0, -1.0, 1.0]
    );
    assert_eq!(
        signed(TextureFormat::Q8W8V8U8, 0x8100_0001),
        [f16(1.0 / 127.0), 0.0, 0.0, -1.0]
    );
}

#[test]
fn v16u16_extremes() {
    // U = 0x7fff → 1, V = −0x8000 → −1; −0x7fff (0x8001) → −1.
    assert_eq!(signed(TextureFormat::V16U16, 0x8000_7fff), [1.0, -1.0, 1.0, 1.0]);
    assert_eq!(signed(TextureFormat::V16U16, 0x0000_8001)[0], -1.0);
    assert_eq!(
        signed(TextureFormat::V16U16, 0x4000_0001)[..2],
        [f16(1.0 / 32767.0), f16(16384.0 / 32767.0)]
    );
}

#[test]
fn png_texels_quantise_as_the_card_stores_them() {
    // R5G6B5: 255 → 31 → 255; 128·63/255 = 31.62 → 32 → 130; alpha dropped.
    let img = TextureImage::solid(1, 1, [255, 128, 0, 7]);
    assert_eq!(
        TextureFormat::R5G6B5.quantise(&img).unwrap().texel(0, 0),
        [255, 130, 0, 255]
    );
    // A4R4G4B4: 0x88 = 136 → 136·15/255 = 8 → 136; 100 → 5.88 → 6 → 102.
    let img = TextureImage::solid(1, 1, [0x88, 100, 0, 255]);
    assert_eq!(
        TextureFormat::A4R4G4B4.quantise(&img).unwrap().texel(0, 0),
        [136, 102, 0, 255]
    );
    // A1R5G5B5 alpha: 127 → 0, 128 → 255.
    let a = |alpha: u8| {
        let img = TextureImage::solid(1, 1, [0, 0, 0, alpha]);
        TextureFormat::A1R5G5B5.quantise(&img).unwrap().texel(0, 0)[3]
    };
    assert_eq!([a(127), a(128)], [0, 255]);
    // L6V5U5 from bytes: R = 0x80 → U5 = 0x10 = −16 → −1; B = 255 → L6 = 63 → 1.
    let img = TextureImage::solid(1, 1, [0x80, 0x78, 255, 0]);
    let t = TextureFormat::L6V5U5
        .quantise(&img)
        .unwrap()
        .texel_f32(0, 0)
        .unwrap();
    assert_eq!(t, [-1.0, 1.0, 1.0, 1.0]);
    assert!(TextureFormat::Dxt1.quantise(&img).is_none());
    assert!(TextureFormat::P8.quantise(&img).is_none());
}

/// A DXT colour block from its endpoints and 4 rows of 2-bit indices.
fn colour_block(c0: u16, c1: u16, rows: [u8; 4]) -> [u8; 8] {
    let [a, b] = c0.to_le_bytes();
    let [c, d] = c1.to_le_bytes();
    [a, b, c, d, rows[0], rows[1], rows[2], rows[3]]
}

#[test]
fn dxt1_four_colour_block() {
    // c0 = red (0xF800) > c1 = blue (0x001F). Row 0 indices 0,1,2,3 (0xE4).
    // c2 = (2c0 + c1)/3: R = 255·62/93 = 170, B = 255·31/93 = 85; c3 mirrors it.
    let t = decode_block(
        TextureFormat::Dxt1,
        &colour_block(0xf800, 0x001f, [0xe4, 0, 0, 0]),
    );
    assert_eq!(t[0], [255, 0, 0, 255]);
    assert_eq!(t[1], [0, 0, 255, 255]);
    assert_eq!(t[2], [170, 0, 85, 255]);
    assert_eq!(t[3], [85, 0, 170, 255]);
    assert_eq!(t[4], [255, 0, 0, 255]);
    // Green, 6 bits: c0 = 63, c1 = 1: (2·63 + 1)/3 / 63 · 255 = 171.35 → 171;
    // (63 + 2)/3 / 63 · 255 = 87.70 → 88.
    let t = decode_block(
        TextureFormat::Dxt1,
        &colour_block(0x07e0, 0x0020, [0xe4, 0, 0, 0]),
    );
    assert_eq!([t[1][1], t[2][1], t[3][1]], [4, 171, 88]);
}

#[test]
fn dxt1_three_colour_block_has_transparent_black() {
    // c0 = blue (0x001F) ≤ c1 = red: c2 = (c0 + c1)/2 = 127.5 → 128 (half up), c3 = (0,0,0,0).
    let t = decode_block(
        TextureFormat::Dxt1,
        &colour_block(0x001f, 0xf800, [0xe4, 0, 0, 0]),
    );
    assert_eq!(t[2], [128, 0, 128, 255]);
    assert_eq!(t[3], [0, 0, 0, 0]);
    // Equal endpoints are three-colour too.
    let t = decode_block(
        TextureFormat::Dxt1,
        &colour_block(0xffff, 0xffff, [0x03, 0, 0, 0]),
    );
    assert_eq!([t[0], t[1]], [[0, 0, 0, 0], [255, 255, 255, 255]]);
}

#[test]
fn dxt3_explicit_alpha_and_four_colour_mode() {
    // Alpha nibbles, texel 0 first: 0xF, 0x0, 0x8, 0x5 → 255, 0, 136, 85.
    let mut block = [0u8; 16];
    block[..2].copy_from_slice(&[0x0f, 0x58]);
    // c0 = blue < c1 = red would be three-colour in DXT1; DXT3 stays
    // four-colour, so index 3 is (c0 + 2c1)/3 = (170, 0, 85), opaque.
    block[8..].copy_from_slice(&colour_block(0x001f, 0xf800, [0xff, 0, 0, 0]));
    for format in [TextureFormat::Dxt3, TextureFormat::Dxt2] {
        let t = decode_block(format, &block);
        assert_eq!(t[0], [170, 0, 85, 255], "{format}");
        assert_eq!(t[1], [170, 0, 85, 0], "{format}");
        assert_eq!(t[2], [170, 0, 85, 136], "{format}");
        assert_eq!(t[3], [170, 0, 85, 85], "{format}");
        assert_eq!(t[4], [0, 0, 255, 0], "{format}");
    }
}

#[test]
fn dxt5_eight_step_alpha() {
    // a0 = 200 > a1 = 100; indices 0, 1, 2, 7 → 200, 100, (6·200 + 100)/7 = 185.71 → 186,
    // (200 + 6·100)/7 = 114.29 → 114. Index bits: 0 | 1<<3 | 2<<6 | 7<<9 = 0x0E88.
    let mut block = [0u8; 16];
    block[..4].copy_from_slice(&[200, 100, 0x88, 0x0e]);
    block[8..].copy_from_slice(&colour_block(0xffff, 0xffff, [0; 4]));
    for format in [TextureFormat::Dxt5, TextureFormat::Dxt4] {
        let t = decode_block(format, &block);
        assert_eq!(t.map(|x| x[3])[..5], [200, 100, 186, 114, 200], "{format}");
        assert_eq!(t[0][..3], [255, 255, 255]);
    }
}

#[test]
fn dxt5_six_step_alpha_with_zero_and_one() {
    // a0 = 100 ≤ a1 = 200; indices 2, 5, 6, 7, 3 → (4·100 + 200)/5 = 120,
    // (100 + 4·200)/5 = 180, 0, 255, (3·100 + 2·200)/5 = 140.
    // Bits: 2 | 5<<3 | 6<<6 | 7<<9 | 3<<12 = 0x3FAA.
    let mut block = [0u8; 16];
    block[..4].copy_from_slice(&[100, 200, 0xaa, 0x3f]);
    let t = decode_block(TextureFormat::Dxt5, &block);
    assert_eq!(t.map(|x| x[3])[..6], [120, 180, 0, 255, 140, 100]);
}

#[test]
fn dxt_images_tile_blocks_and_crop_edges() {
    // 6×5 from 2×2 DXT1 blocks: red, green / blue, white, all index 0.
    let blocks: Vec<u8> = [0xf800u16, 0x07e0, 0x001f, 0xffff]
        .iter()
        .flat_map(|&c| colour_block(c, 0, [0; 4]))
        .collect();
    let img = decode_blocks(TextureFormat::Dxt1, 6, 5, &blocks).unwrap();
    assert_eq!((img.width, img.height, img.rgba8.len()), (6, 5, 6 * 5 * 4));
    assert_eq!(img.texel(3, 3), [255, 0, 0, 255]);
    assert_eq!(img.texel(4, 0), [0, 255, 0, 255]);
    assert_eq!(img.texel(0, 4), [0, 0, 255, 255]);
    assert_eq!(img.texel(5, 4), [255, 255, 255, 255]);
    assert!(decode_blocks(TextureFormat::Dxt1, 8, 8, &blocks[..24]).is_none());
    assert!(decode_blocks(TextureFormat::L8, 4, 4, &blocks).is_none());
}
