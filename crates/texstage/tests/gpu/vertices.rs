//! Explicit scene vertices on the GPU: pre-transformed (XYZRHW) and clip-
//! space positions, triangle lists and strips, Direct3D 9 versus Vulkan
//! pixel centres, and `SetFVF` dropping and defaulting components. The
//! oracles are the texture's own texels (exact cases) and the CPU
//! reference fed by texstage's CPU rasteriser with the same conventions.

use std::path::Path;

use texstage::render::DrawOptions;
use texstage::{DrawDesc, PreparedSetup, Rendered, Renderer};
use texstage_model::sampler::TextureFilter;
use texstage_model::scene::{PixelCentre, Scene};
use texstage_model::tss::parse_tss;
use texstage_model::{StageSetup, TextureImage, MAX_STAGES};
use texstage_reference::frame::{rasterize_with, RasterOptions};
use texstage_reference::{evaluate_pixel, FloatArith};

use crate::harness::{with_renderer, EXACT, ROUNDING};

/// A scene from TOML text (its setup file is not read: tests prepare their own).
pub fn scene(text: &str) -> Scene {
    Scene::parse(text, Path::new("vertices.toml")).unwrap_or_else(|e| panic!("scene parses: {e}"))
}

/// A setup from `.tss` text.
pub fn setup(text: &str) -> StageSetup {
    parse_tss(text, Path::new("vertices.tss")).unwrap_or_else(|e| panic!("setup parses: {e}"))
}

/// An 8×8 texture whose texels all differ.
pub fn texels_8x8() -> TextureImage {
    let mut t = TextureImage::solid(8, 8, [0; 4]);
    t.rgba8 = (0..64u32)
        .flat_map(|n| {
            [
                (n % 8 * 32 + 7) as u8,
                (n / 8 * 32 + 3) as u8,
                (n * 4) as u8,
                255 - n as u8,
            ]
        })
        .collect();
    t
}

/// `setup` with `textures` on stages 0...
pub fn prepared(setup: StageSetup, textures: Vec<TextureImage>) -> PreparedSetup {
    let mut t: [Option<TextureImage>; MAX_STAGES] = Default::default();
    for (slot, img) in t.iter_mut().zip(textures) {
        *slot = Some(img);
    }
    PreparedSetup::flat(setup, t)
}

/// Draws `scene`'s geometry with `p`, the pixel centres of `centre`.
pub fn draw(r: &mut Renderer, p: &PreparedSetup, scene: &Scene, centre: PixelCentre) -> Rendered {
    let drawn = texstage::render::scene_geometry(scene, &p.setup).expect("geometry builds");
    let options = DrawOptions {
        primitive: drawn.primitive,
        centre,
        initial_rgba8: None,
        initial_levels: None,
        format: scene.format,
        dither: None,
    };
    let clear = scene.clear.to_unit();
    r.draw(&DrawDesc {
        clear,
        options,
        ..DrawDesc::new(p, "vertices.tss", &drawn.data, scene.size)
    })
    .unwrap_or_else(|e| panic!("draw fails: {e}"))
}

/// The largest difference (1/255 steps) between `out` and the reference
/// at every pixel at least `margin` pixels inside a triangle, rasterised
/// with `options`; with the number of pixels compared.
pub fn compare(
    p: &PreparedSetup,
    scene: &Scene,
    out: &Rendered,
    options: RasterOptions,
    margin: f32,
) -> (f32, usize) {
    compare_off_texel_edges(p, scene, out, options, margin, None)
}

/// [`compare`], also skipping pixels whose set-0 (u, v) lies within 1/100
/// texel of a texel edge of a `texels`-wide POINT-sampled texture (either
/// texel is right there, within float error).
pub fn compare_off_texel_edges(
    p: &PreparedSetup,
    scene: &Scene,
    out: &Rendered,
    options: RasterOptions,
    margin: f32,
    texels: Option<f32>,
) -> (f32, usize) {
    let near_edge = |t: [f32; 4]| {
        texels.is_some_and(|n| {
            t[..2].iter().any(|c| {
                let x = c * n;
                (x - x.round()).abs() < 0.01
            })
        })
    };
    let drawn = texstage::render::scene_geometry(scene, &p.setup).expect("geometry builds");
    let list = texstage_model::assembly::as_triangle_list(&drawn.data, drawn.primitive);
    let samples = rasterize_with(&list, scene.size, options);
    let (mut max, mut n, mut over) = (0.0f32, 0, 0);
    for (i, s) in samples.iter().enumerate() {
        let Some(s) = s.filter(|s| s.edge_distance >= margin && !near_edge(s.inputs.texcoords[0])) else {
            continue;
        };
        let want =
            evaluate_pixel::<FloatArith>(&p.setup, &p.bindings, &s.inputs, Some(&s.texcoord_derivatives))
                .expect("reference evaluates")
                .color;
        let err = (0..4)
            .map(|c| (f32::from(out.rgba8[i * 4 + c]) - want[c].clamp(0.0, 1.0) * 255.0).abs())
            .fold(0.0f32, f32::max);
        if err > 1.0 {
            over += 1;
            if over <= 3 {
                println!(
                    "  pixel {i}: GPU {:?}, reference {want:?}, coords {:?}",
                    &out.rgba8[i * 4..i * 4 + 4],
                    s.inputs.texcoords[0]
                );
            }
        }
        max = max.max(err);
        n += 1;
    }
    if over > 0 {
        println!("  {over} of {n} pixels over 1/255");
    }
    (max, n)
}

const SELECT_TEXTURE: &str = "SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG1);
SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_TEXTURE);
SetTextureStageState(0, D3DTSS_ALPHAOP, D3DTOP_SELECTARG1);
SetTextureStageState(0, D3DTSS_ALPHAARG1, D3DTA_TEXTURE);
SetSamplerState(0, D3DSAMP_MAGFILTER, D3DTEXF_POINT);
SetSamplerState(0, D3DSAMP_MINFILTER, D3DTEXF_POINT);";

const SELECT_DIFFUSE: &str = "SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG1);
SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_DIFFUSE);
SetTextureStageState(0, D3DTSS_ALPHAOP, D3DTOP_SELECTARG1);
SetTextureStageState(0, D3DTSS_ALPHAARG1, D3DTA_DIFFUSE);";

/// An XYZRHW strip quad from (x0, y0) to (x1, y1), uv 0..1, on an 8×8 target.
fn screen_quad(api: &str, x0: f32, x1: f32, extra: &str) -> Scene {
    let v = |x: f32, y: f32, u: f32, t: f32| {
        format!("[[geometry.vertices]]\nxyzrhw = [{x}, {y}, 0.5, 1.0]\ntex = [[{u}, {t}]]\n{extra}")
    };
    scene(&format!(
        "setup = \"x.tss\"\nsize = [8, 8]\napi = \"{api}\"\n[geometry]\nshape = \"strip\"\n{}{}{}{}",
        v(x0, x0, 0.0, 0.0),
        v(x1, x0, 1.0, 0.0),
        v(x0, x1, 0.0, 1.0),
        v(x1, x1, 1.0, 1.0)
    ))
}

fn assert_texels(out: &Rendered, tex: &TextureImage, what: &str) {
    for y in 0..8 {
        for x in 0..8 {
            let i = ((y * 8 + x) * 4) as usize;
            assert_eq!(out.rgba8[i..i + 4], tex.texel(x, y), "{what}: pixel ({x}, {y})");
        }
    }
}

/// Direct3D 9 samples pixel (x, y) at screen (x, y): an XYZRHW quad from
/// (−0.5, −0.5) to (7.5, 7.5) maps texel centres onto pixels, so POINT
/// sampling reproduces the texture exactly ("Directly Mapping Texels to
/// Pixels (Direct3D 9)"). With Vulkan centres the quad from (0, 0) to (8, 8) does.
#[test]
fn gpu_d3d9_pixel_centres_map_texels_to_pixels_exactly() {
    let tex = texels_8x8();
    let p = prepared(setup(SELECT_TEXTURE), vec![tex.clone()]);
    with_renderer(|r| {
        let d3d9 = screen_quad("d3d9", -0.5, 7.5, "");
        assert_eq!(d3d9.api.pixel_centre(), PixelCentre::Integers);
        let out = draw(r, &p, &d3d9, d3d9.api.pixel_centre());
        assert_texels(&out, &tex, "d3d9, quad at -0.5..7.5");
        let vulkan = screen_quad("vulkan", 0.0, 8.0, "");
        let out = draw(r, &p, &vulkan, vulkan.api.pixel_centre());
        assert_texels(&out, &tex, "vulkan, quad at 0..8");
    });
}

/// The same quad under the two conventions is half a pixel apart: a
/// diffuse ramp across it differs by 1/16 (16/255) between them, and each
/// image matches the reference rasterised with its own convention only.
#[test]
fn gpu_pixel_centre_convention_shifts_the_image_half_a_pixel() {
    let p = prepared(setup(SELECT_DIFFUSE), vec![]);
    let ramp = |api: &str| {
        let v = |x: f32, y: f32, d: &str| {
            format!("[[geometry.vertices]]\nxyzrhw = [{x}, {y}, 0.5, 1.0]\ndiffuse = \"{d}\"\n")
        };
        scene(&format!(
            "setup = \"x.tss\"\nsize = [8, 8]\napi = \"{api}\"\n[geometry]\nshape = \"strip\"\n{}{}{}{}",
            v(-0.5, -0.5, "0xff000000"),
            v(7.5, -0.5, "0xffff0000"),
            v(-0.5, 7.5, "0xff000000"),
            v(7.5, 7.5, "0xffff0000")
        ))
    };
    with_renderer(|r| {
        for (api, own, other) in [
            ("d3d9", PixelCentre::Integers, PixelCentre::HalfIntegers),
            ("vulkan", PixelCentre::HalfIntegers, PixelCentre::Integers),
        ] {
            let s = ramp(api);
            let out = draw(r, &p, &s, s.api.pixel_centre());
            let with = |centre| RasterOptions { centre, flat: false };
            // Pixels on the quad's edges (Vulkan: column and row 7) follow fill rules; skip them.
            let (own_err, n) = compare(&p, &s, &out, with(own), 0.25);
            let (other_err, _) = compare(&p, &s, &out, with(other), 0.25);
            println!("{api}: own convention max {own_err:.2}/255 over {n} px, other {other_err:.2}/255");
            // The quad's outer edges and its diagonal are skipped.
            assert!(n >= 40, "{api}: only {n} pixels compared");
            assert!(
                own_err <= ROUNDING,
                "{api}: {own_err}/255 against its own convention"
            );
            assert!(
                other_err >= 15.0,
                "{api}: only {other_err}/255 from the other convention"
            );
        }
        // Direct3D 9's pixel 0 sits on the ramp's 1/16 point, Vulkan's on 1/8.
        let d3d9 = draw(r, &p, &ramp("d3d9"), PixelCentre::Integers);
        let vulkan = draw(r, &p, &ramp("vulkan"), PixelCentre::HalfIntegers);
        assert_eq!((d3d9.rgba8[0], vulkan.rgba8[0]), (16, 32));
    });
}

/// A strip of 6 vertices (4 triangles, windings alternating) with
/// per-vertex colours, and the same triangles as a list, both against the
/// reference; and the list and strip images agree.
#[test]
fn gpu_strips_and_lists_of_coloured_vertices_match_the_reference() {
    let p = prepared(setup(SELECT_DIFFUSE), vec![]);
    let pts = [
        (2.0, 4.0, "0xffff0000"),
        (10.0, 28.0, "0xff00ff00"),
        (20.0, 2.0, "0x800000ff"),
        (28.0, 30.0, "0xffffffff"),
        (44.0, 6.0, "0x40ff8000"),
        (60.0, 26.0, "0xff8080ff"),
    ];
    let v = |i: usize| {
        let (x, y, d) = pts[i];
        format!("[[geometry.vertices]]\nxyzrhw = [{x}, {y}, 0.5, 1.0]\ndiffuse = \"{d}\"\n")
    };
    let head = "setup = \"x.tss\"\nsize = [64, 32]\n[geometry]\n";
    let strip = scene(&format!(
        "{head}shape = \"strip\"\n{}",
        (0..6).map(v).collect::<String>()
    ));
    let order = texstage_model::assembly::triangles(6, texstage_model::vertices::Primitive::TriangleStrip);
    let list_text: String = order.iter().flatten().map(|&i| v(i)).collect();
    let list = scene(&format!("{head}shape = \"triangles\"\n{list_text}"));
    with_renderer(|r| {
        let a = draw(r, &p, &strip, PixelCentre::Integers);
        let b = draw(r, &p, &list, PixelCentre::Integers);
        let opts = RasterOptions {
            centre: PixelCentre::Integers,
            flat: false,
        };
        let (err, n) = compare(&p, &strip, &a, opts, 1.0);
        println!("strip: max {err:.2}/255 over {n} px");
        assert!(n > 300 && err <= ROUNDING, "strip: {err}/255 over {n} px");
        let (err, n) = compare(&p, &list, &b, opts, 1.0);
        assert!(n > 300 && err <= ROUNDING, "list: {err}/255 over {n} px");
        assert_eq!(a.rgba8, b.rgba8, "the strip and its triangles as a list");
    });
}

/// XYZRHW vertices with different rhw interpolate perspective-correctly
/// (w = 1/rhw), and clip-space `position` vertices (one with w = 2) land
/// where the reference puts them: both against the reference.
#[test]
fn gpu_perspective_xyzrhw_and_clip_space_vertices_match_the_reference() {
    let tex = texels_8x8();
    let p = prepared(setup(SELECT_TEXTURE), vec![tex]);
    let rhw = scene(
        "setup = \"x.tss\"\nsize = [48, 48]\n[geometry]\nshape = \"strip\"\n\
         [[geometry.vertices]]\nxyzrhw = [4.0, 4.0, 0.2, 1.0]\ntex = [[0.013, 0.021]]\n\
         [[geometry.vertices]]\nxyzrhw = [44.0, 10.0, 0.4, 0.25]\ntex = [[0.991, 0.017]]\n\
         [[geometry.vertices]]\nxyzrhw = [2.0, 44.0, 0.2, 1.0]\ntex = [[0.007, 0.983]]\n\
         [[geometry.vertices]]\nxyzrhw = [40.0, 38.0, 0.4, 0.25]\ntex = [[0.989, 0.977]]\n",
    );
    let clip = scene(
        "setup = \"x.tss\"\nsize = [48, 48]\n[geometry]\nshape = \"triangles\"\n\
         [[geometry.vertices]]\nposition = [-0.9, 0.9, 0.5]\ntex = [[0.013, 0.021, 0.3]]\n\
         [[geometry.vertices]]\nposition = [1.6, 1.8, 0.5, 2.0]\ntex = [[0.991, 0.017, 0.3]]\n\
         [[geometry.vertices]]\nposition = [-0.8, -0.9, 0.5]\ntex = [[0.007, 0.983, 0.3]]\n",
    );
    with_renderer(|r| {
        for (name, s) in [("xyzrhw", &rhw), ("clip space", &clip)] {
            let out = draw(r, &p, s, PixelCentre::Integers);
            let opts = RasterOptions {
                centre: PixelCentre::Integers,
                flat: false,
            };
            // POINT sampling: a pixel whose coordinate lands within float
            // error of a texel edge may pick either texel; those are skipped,
            // and the rest are the texels themselves (measured 0.00/255).
            let (err, n) = compare_off_texel_edges(&p, s, &out, opts, 1.0, Some(8.0));
            println!("{name}: max {err:.2}/255 over {n} px");
            assert!(n > 400 && err <= EXACT, "{name}: {err}/255 over {n} px");
        }
    });
}

/// `SetFVF(D3DFVF_XYZRHW | D3DFVF_TEX1)`: the vertices' diffuse is
/// dropped (white), set 0 keeps two components (u, v, 1, 0) and set 1
/// disappears, whatever the scene's vertices give.
#[test]
fn gpu_set_fvf_drops_what_it_does_not_declare() {
    let text = "SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_MODULATE);
SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_TEXTURE);
SetTextureStageState(0, D3DTSS_COLORARG2, D3DTA_DIFFUSE);
SetTextureStageState(0, D3DTSS_ALPHAOP, D3DTOP_SELECTARG1);
SetTextureStageState(0, D3DTSS_ALPHAARG1, D3DTA_DIFFUSE);
SetSamplerState(0, D3DSAMP_MAGFILTER, D3DTEXF_POINT);
SetSamplerState(0, D3DSAMP_MINFILTER, D3DTEXF_POINT);
SetFVF(D3DFVF_XYZRHW | D3DFVF_TEX1);";
    let tex = texels_8x8();
    let mut s = setup(text);
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    s.samplers[0].min_filter = TextureFilter::Point;
    let p = prepared(s, vec![tex.clone()]);
    let quad = screen_quad("d3d9", -0.5, 7.5, "diffuse = \"0x80402010\"\n");
    with_renderer(|r| {
        let out = draw(r, &p, &quad, PixelCentre::Integers);
        // Diffuse dropped: MODULATE by white gives the texel, alpha 1.
        for y in 0..8 {
            for x in 0..8 {
                let i = ((y * 8 + x) * 4) as usize;
                let t = tex.texel(x, y);
                assert_eq!(out.rgba8[i..i + 4], [t[0], t[1], t[2], 255], "pixel ({x}, {y})");
            }
        }
    });
}

/// D3DSHADE_FLAT: every triangle of a strip shows its first vertex's
/// diffuse (vertex i for triangle i, windings alternating), against the
/// reference rasterised flat; GOURAUD (and PHONG, shaded as GOURAUD)
/// interpolates and is far from the flat image.
#[test]
fn gpu_flat_shading_takes_each_triangles_first_vertex() {
    let pts = [
        (2.0, 4.0, "0xffff0000"),
        (10.0, 28.0, "0xff00ff00"),
        (20.0, 2.0, "0x800000ff"),
        (28.0, 30.0, "0xffffffff"),
        (44.0, 6.0, "0x40ff8000"),
    ];
    let v: String = pts
        .iter()
        .map(|(x, y, d)| format!("[[geometry.vertices]]\nxyzrhw = [{x}, {y}, 0.5, 1.0]\ndiffuse = \"{d}\"\n"))
        .collect();
    let strip = scene(&format!(
        "setup = \"x.tss\"\nsize = [48, 32]\n[geometry]\nshape = \"strip\"\n{v}"
    ));
    let with_mode = |mode: &str| {
        prepared(
            setup(&format!(
                "{SELECT_DIFFUSE}\nSetRenderState(D3DRS_SHADEMODE, {mode});"
            )),
            vec![],
        )
    };
    let opts = |flat| RasterOptions {
        centre: PixelCentre::Integers,
        flat,
    };
    with_renderer(|r| {
        let flat = with_mode("D3DSHADE_FLAT");
        let out = draw(r, &flat, &strip, PixelCentre::Integers);
        assert!(out.key.flat_colours, "key {}", out.key);
        let (err, n) = compare(&flat, &strip, &out, opts(true), 1.0);
        let (gouraud_err, _) = compare(&flat, &strip, &out, opts(false), 1.0);
        println!("flat: max {err:.2}/255 over {n} px; against Gouraud {gouraud_err:.2}/255");
        assert!(n > 200 && err <= 0.5, "flat: {err}/255 over {n} px");
        assert!(
            gouraud_err > 64.0,
            "flat image is only {gouraud_err}/255 from Gouraud"
        );
        // Triangle 1 is (1, 3, 2): its interior shows vertex 1's green.
        let at = |x: u32, y: u32| &out.rgba8[((y * 48 + x) * 4) as usize..][..4];
        assert_eq!(at(19, 20), [0, 255, 0, 255]);
        for mode in ["D3DSHADE_GOURAUD", "D3DSHADE_PHONG"] {
            let p = with_mode(mode);
            let out = draw(r, &p, &strip, PixelCentre::Integers);
            assert!(!out.key.flat_colours, "key {}", out.key);
            let (err, n) = compare(&p, &strip, &out, opts(false), 1.0);
            assert!(n > 200 && err <= ROUNDING, "{mode}: {err}/255 over {n} px");
        }
    });
}

/// D3DRS_DITHERENABLE without a card's pattern (no profile) has no effect
/// (docs/render-state.md, "Dither"): TRUE draws the same image with the
/// same key as FALSE.
#[test]
fn gpu_ditherenable_changes_nothing() {
    let quad = screen_quad("d3d9", -0.5, 7.5, "diffuse = \"0xff7f3f1f\"\n");
    let off = prepared(setup(SELECT_DIFFUSE), vec![]);
    let on = prepared(
        setup(&format!(
            "{SELECT_DIFFUSE}\nSetRenderState(D3DRS_DITHERENABLE, TRUE);"
        )),
        vec![],
    );
    assert!(on.setup.render.dither_enable && !off.setup.render.dither_enable);
    with_renderer(|r| {
        let a = draw(r, &off, &quad, PixelCentre::Integers);
        let b = draw(r, &on, &quad, PixelCentre::Integers);
        assert_eq!(a.key, b.key);
        assert_eq!(a.rgba8, b.rgba8);
        assert_eq!(&a.rgba8[..4], &[0x7f, 0x3f, 0x1f, 0xff]);
    });
}
