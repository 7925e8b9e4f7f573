//! The `texstage` binary end to end: bad input gets a located error and a
//! non-zero exit (never a panic), pasted Direct3D code renders, and nothing
//! the user wrote is overwritten without `--force`.

use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::*;

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes")
}

fn assert_clean_failure(o: &Output) {
    assert!(!o.status.success(), "expected failure");
    assert_eq!(
        o.status.code(),
        Some(1),
        "exit code 1, not a crash: {}",
        stderr(o)
    );
    assert!(!stderr(o).contains("panicked"), "no panic: {}", stderr(o));
}

/// `texstage render SCENE -o DIR/o.png`.
fn render_to_scratch(scene: &Path, dir: &Path) -> Output {
    texstage(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        dir.join("o.png").to_str().unwrap(),
    ])
}

fn write_scene(dir: &Path, setup: &str, extra: &str) -> PathBuf {
    std::fs::write(dir.join("setup.tss"), setup).unwrap();
    let scene = dir.join("scene.toml");
    std::fs::write(&scene, format!("setup = \"setup.tss\"\nsize = [16, 16]\n{extra}")).unwrap();
    scene
}

#[test]
fn malformed_setup_line_reports_file_line_col_and_fails() {
    let tmp = scratch("malformed");
    let dir = tmp.path().to_path_buf();
    let scene = write_scene(
        &dir,
        "SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_MODULATE);\nSetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_MODULAT);\n",
        "",
    );
    let out = dir.join("out.png");
    let o = texstage(&["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_clean_failure(&o);
    let err = stderr(&o);
    assert!(err.contains("setup.tss:2:41"), "names file:line:col: {err}");
    assert!(!out.exists());
}

#[test]
fn a_colour_key_the_texture_format_cannot_hold_is_located() {
    let tmp = scratch("colorkey");
    let dir = tmp.path().to_path_buf();
    // A1R5G5B5's red is 5 bits: 0x7c00..0x03ff keys red 31 down to 0.
    let texture = "[textures.0]\nformat = \"A1R5G5B5\"\ntexels = [[0x7c00]]\n";
    let scene = write_scene(
        &dir,
        "SetRenderState(D3DRENDERSTATE_COLORKEYENABLE, TRUE);\n\
         SetColorKey(0, DDCKEY_SRCBLT | DDCKEY_COLORSPACE, 0x7c00, 0x7fff);\n\
         SetColorKey(0, DDCKEY_SRCBLT | DDCKEY_COLORSPACE, 0x7c00, 0x83ff);\n",
        texture,
    );
    let o = render_to_scratch(&scene, &dir);
    assert_clean_failure(&o);
    let err = stderr(&o);
    assert!(err.contains("setup.tss:3:51"), "names the SetColorKey: {err}");
    assert!(err.contains("red channel runs from 31 down to 0"), "{err}");
    assert!(err.contains("help:"), "{err}");
}

#[test]
fn malformed_scene_reports_file_line_col_and_fails() {
    let tmp = scratch("bad-scene");
    let dir = tmp.path().to_path_buf();
    let scene = write_scene(&dir, "", "[geometry]\nshape = \"teapot\"\n");
    let o = render_to_scratch(&scene, &dir);
    assert_clean_failure(&o);
    assert!(stderr(&o).contains("scene.toml:4:9"), "{}", stderr(&o));
}

#[test]
fn gpu_pasted_set_texture_stage_state_block_renders() {
    let tmp = scratch("pasted");
    let dir = tmp.path().to_path_buf();
    std::fs::copy(scenes_dir().join("textures/bricks.png"), dir.join("bricks.png")).unwrap();
    let pasted = r#"
        // straight from a DX8 sample
        m_pd3dDevice->SetTexture( 0, "bricks.png" );
        m_pd3dDevice->SetTextureStageState( 0, D3DTSS_COLOROP,   D3DTOP_MODULATE2X );
        m_pd3dDevice->SetTextureStageState( 0, D3DTSS_COLORARG1, D3DTA_TEXTURE );
        m_pd3dDevice->SetTextureStageState( 0, D3DTSS_COLORARG2, D3DTA_DIFFUSE );
        m_pd3dDevice->SetTextureStageState( 1, D3DTSS_COLOROP,   D3DTOP_ADD );
        m_pd3dDevice->SetTextureStageState( 1, D3DTSS_COLORARG1, D3DTA_TFACTOR | D3DTA_ALPHAREPLICATE );
        m_pd3dDevice->SetTextureStageState( 1, D3DTSS_COLORARG2, D3DTA_CURRENT );
        m_pd3dDevice->SetRenderState( D3DRS_TEXTUREFACTOR, 0x20ffffff );
        m_pd3dDevice->SetTextureStageState( 2, D3DTSS_COLOROP,   D3DTOP_DISABLE );
    "#;
    let scene = write_scene(&dir, pasted, "[geometry]\ndiffuse = \"0xff808080\"\n");
    let out = dir.join("out.png");
    let o = texstage(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--validation",
        "required",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let img = image::open(&out).expect("a real PNG").into_rgba8();
    assert_eq!(img.dimensions(), (16, 16));
    // Texel (0,0) of bricks.png is mortar; the corner pixel is 2·t·0.5 + 0x20/255.
    let px = img.get_pixel(0, 0);
    assert!(px[0] > 40, "{px:?}");
}

#[test]
fn existing_output_is_not_overwritten_without_force() {
    let tmp = scratch("no-overwrite");
    let dir = tmp.path().to_path_buf();
    let scene = write_scene(&dir, "", "");
    let out = dir.join("mine.png");
    std::fs::write(&out, b"user data").unwrap();
    let o = texstage(&["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_clean_failure(&o);
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    assert_eq!(std::fs::read(&out).unwrap(), b"user data");
}

/// Issue 12's reproductions: `-o existing.jpg --force` used to fail after
/// rendering and leave the old file at 0 bytes; `-o` a folder or a name
/// without an extension got "The image format could not be determined".
/// Now each is refused before any work, naming what to write, and the old
/// file keeps its bytes.
#[test]
fn unwritable_outputs_are_refused_before_rendering_and_lose_nothing() {
    let tmp = scratch("bad-outputs");
    let dir = tmp.path().to_path_buf();
    let scene = write_scene(&dir, "", "");
    for name in ["old.jpg", "old.bmp", "old.tga", "old.gif", "old.webp", "old.tiff"] {
        let out = dir.join(name);
        std::fs::write(&out, b"user data").unwrap();
        let o = texstage(&[
            "render",
            scene.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--force",
        ]);
        assert_clean_failure(&o);
        assert!(stderr(&o).contains("PNG images only"), "{name}: {}", stderr(&o));
        assert_eq!(std::fs::read(&out).unwrap(), b"user data", "{name} was touched");
    }
    let o = texstage(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        dir.to_str().unwrap(),
        "--force",
    ]);
    assert_clean_failure(&o);
    assert!(stderr(&o).contains("is a directory"), "{}", stderr(&o));
    let o = texstage(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        dir.join("noext").to_str().unwrap(),
    ]);
    assert_clean_failure(&o);
    assert!(stderr(&o).contains("name the output *.png"), "{}", stderr(&o));
    // No temporary file is left behind by any of them.
    let parts: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(Result::ok)
        .filter(|e| e.file_name().to_string_lossy().ends_with(".part"))
        .collect();
    assert!(parts.is_empty(), "{parts:?}");
}

/// Issue 12's reproductions: `explain /dev/zero` read until memory ran
/// out; a setup with invalid UTF-8 had no line:col. Now both are refused
/// with the reason, before reading (the device) or at the byte (the text).
#[test]
fn devices_and_non_utf8_setups_are_refused_with_the_reason() {
    #[cfg(unix)]
    {
        let o = texstage(&["explain", "/dev/zero"]);
        assert_clean_failure(&o);
        assert!(stderr(&o).contains("not a regular file"), "{}", stderr(&o));
    }
    let tmp = scratch("non-utf8");
    let setup = tmp.path().join("bad.tss");
    std::fs::write(
        &setup,
        b"stage 0 {\n    color = texture\n    texture = \"caf\xe9.png\"\n}\n",
    )
    .unwrap();
    let o = texstage(&["explain", setup.to_str().unwrap()]);
    assert_clean_failure(&o);
    assert!(
        stderr(&o).contains("byte 0xe9 at line 3, column 19"),
        "{}",
        stderr(&o)
    );
    // Said once: the cause is part of the message, not repeated under it.
    assert_eq!(stderr(&o).matches("not UTF-8").count(), 1, "{}", stderr(&o));
}

#[test]
fn missing_texture_names_the_file_and_the_setup() {
    let tmp = scratch("missing-texture");
    let dir = tmp.path().to_path_buf();
    let scene = write_scene(&dir, "SetTexture(0, \"nowhere.png\");\n", "");
    let o = render_to_scratch(&scene, &dir);
    assert_clean_failure(&o);
    let err = stderr(&o);
    assert!(
        err.contains("nowhere.png") && err.contains("stage 0") && err.contains("setup.tss"),
        "{err}"
    );
}

fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = 0xffff_ffffu32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xedb8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// A PNG whose header claims 100000×100000 (the body is never decoded).
fn huge_png_header() -> Vec<u8> {
    let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut ihdr = b"IHDR".to_vec();
    ihdr.extend_from_slice(&100_000u32.to_be_bytes());
    ihdr.extend_from_slice(&100_000u32.to_be_bytes());
    ihdr.extend_from_slice(&[8, 6, 0, 0, 0]);
    png.extend_from_slice(&13u32.to_be_bytes());
    png.extend_from_slice(&ihdr);
    png.extend_from_slice(&crc32(&ihdr).to_be_bytes());
    for chunk in [b"IDAT", b"IEND"] {
        png.extend_from_slice(&0u32.to_be_bytes());
        png.extend_from_slice(chunk);
        png.extend_from_slice(&crc32(chunk).to_be_bytes());
    }
    png
}

#[test]
fn huge_texture_is_refused_before_decoding() {
    let tmp = scratch("huge-texture");
    let dir = tmp.path().to_path_buf();
    std::fs::write(dir.join("huge.png"), huge_png_header()).unwrap();
    let scene = write_scene(&dir, "SetTexture(0, \"huge.png\");\n", "");
    let o = render_to_scratch(&scene, &dir);
    assert_clean_failure(&o);
    assert!(stderr(&o).contains("100000x100000"), "{}", stderr(&o));
}

#[test]
fn huge_render_size_is_refused() {
    let tmp = scratch("huge-size");
    let dir = tmp.path().to_path_buf();
    let scene = write_scene(&dir, "", "");
    let o = texstage(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        dir.join("o.png").to_str().unwrap(),
        "--size",
        "100000x100000",
    ]);
    assert_clean_failure(&o);
    assert!(stderr(&o).contains("out of range"), "{}", stderr(&o));
}

#[test]
fn help_is_available_on_every_subcommand() {
    for args in [
        &["--help"][..],
        &["render", "--help"],
        &["info", "--help"],
        &["explain", "--help"],
        &["view", "--help"],
    ] {
        let o = texstage(args);
        assert!(o.status.success());
        assert!(String::from_utf8_lossy(&o.stdout).contains("Usage"));
    }
}

#[test]
fn explain_prints_the_key_and_glsl_of_each_scene() {
    for scene in ["dot3.toml", "emboss.toml"] {
        let o = texstage(&["explain", scenes_dir().join(scene).to_str().unwrap()]);
        assert!(o.status.success(), "{}", stderr(&o));
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(
            text.contains("key: tier=fast") && text.contains("void main()"),
            "{text}"
        );
    }
}

#[test]
fn explain_at_the_quantized_tier_prints_the_cards_precision_in_the_key() {
    let scene = scenes_dir().join("signed_chain.toml");
    let scene = scene.to_str().unwrap();
    let o = texstage(&["explain", scene, "--tier", "quantized", "--profile", "geforce256"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("key: tier=quantized(9 bits [-1, 1] per_stage)")
            && text.contains("#define TS_Q_LO -1.0")
            && text.contains("tsq_addsigned(t0, tsq_in8(v_diffuse))"),
        "{text}"
    );
    // Without a card: the reference profile's float precision.
    let o = texstage(&["explain", scene, "--tier", "quantized"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("key: tier=quantized(32 bits [0, 1] per_stage)"),
        "{text}"
    );
    // The exact tier explains the shader it draws with: the card's integer
    // precision and the scene's framebuffer in the key.
    let o = texstage(&["explain", scene, "--tier", "exact", "--profile", "geforce256"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("key: tier=exact(9 bits [-1, 1] per_stage")
            && text.contains("| target r8g8b8a8 no blend"),
        "{text}"
    );
    // An unknown tier is refused with the tiers there are.
    let o = texstage(&["explain", scene, "--tier", "ideal"]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("quantized") && stderr(&o).contains("exact"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn state_no_shader_can_express_is_a_located_error() {
    // A coordinate set past the eighth: the parser keeps it, the generator
    // refuses it, and the error points at the value in the file.
    let tmp = scratch("texcoord-range");
    let dir = tmp.path().to_path_buf();
    let scene = write_scene(&dir, "\nSetTextureStageState(0, D3DTSS_TEXCOORDINDEX, 9);\n", "");
    let o = render_to_scratch(&scene, &dir);
    assert_clean_failure(&o);
    let err = stderr(&o);
    assert!(
        err.contains("setup.tss:2:") && err.contains("TEXCOORDINDEX 9"),
        "{err}"
    );
}

#[test]
fn gpu_trace_prints_each_stage_next_to_the_gpu_pixel() {
    let o = texstage(&[
        "trace",
        scenes_dir().join("dot3.toml").to_str().unwrap(),
        "--pixel",
        "256,300",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("stage 0:") && text.contains("DOTPRODUCT3") && text.contains("stage 1:"),
        "{text}"
    );
    assert!(text.contains("GPU ["), "{text}");
    // The reference ran on the GPU's captured interpolants, and they agree
    // with the CPU rasteriser's to float rounding at this interior pixel.
    assert!(text.contains("interpolants from the GPU (captured)"), "{text}");
    let d: f32 = text
        .split("differ by at most ")
        .nth(1)
        .and_then(|t| t.split_whitespace().next())
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("no interpolant difference in {text}"));
    assert!(d < 1e-4, "interpolants differ by {d}: {text}");
    let line = text
        .lines()
        .find(|l| l.starts_with("reference ["))
        .expect("reference line");
    assert!(line.ends_with("max difference 0/255"), "{line}");
    let outside = texstage(&[
        "trace",
        scenes_dir().join("dot3.toml").to_str().unwrap(),
        "--pixel",
        "9999,1",
    ]);
    assert_clean_failure(&outside);
}

#[test]
fn gpu_corrupt_disk_cache_entry_is_reported_and_rebuilt() {
    let tmp = scratch("disk-cache");
    let dir = tmp.path().to_path_buf();
    let cache = dir.join("cache");
    let scene = scenes_dir().join("emboss.toml");
    let render = |out: &str| {
        texstage(&[
            "render",
            scene.to_str().unwrap(),
            "-o",
            dir.join(out).to_str().unwrap(),
            "--cache-dir",
            cache.to_str().unwrap(),
        ])
    };
    let first = render("a.png");
    assert!(first.status.success(), "{}", stderr(&first));
    let entry = std::fs::read_dir(&cache)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.extension().is_some_and(|e| e == "tsspv"))
        .expect("a SPIR-V entry was stored");
    let mut bytes = std::fs::read(&entry).unwrap();
    let last = bytes.len() - 1;
    bytes[last] ^= 0x5a;
    std::fs::write(&entry, &bytes).unwrap();
    let second = render("b.png");
    assert!(second.status.success(), "{}", stderr(&second));
    assert!(
        stderr(&second).contains("warning"),
        "the corrupt entry is reported: {}",
        stderr(&second)
    );
    assert_eq!(
        std::fs::read(dir.join("a.png")).unwrap(),
        std::fs::read(dir.join("b.png")).unwrap()
    );
    let third = render("c.png");
    assert!(
        !stderr(&third).contains("warning"),
        "rebuilt entry is good: {}",
        stderr(&third)
    );
}

#[test]
fn gpu_bench_prints_cost_and_error_per_scene() {
    let o = texstage(&[
        "bench",
        scenes_dir().join("bench/tex1.toml").to_str().unwrap(),
        "--frames",
        "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    let row = text
        .lines()
        .find(|l| l.contains("tex1.toml"))
        .unwrap_or_else(|| panic!("{text}"));
    // Columns: scene, profile, tier, draws, size, first frame, glslang, pipeline,
    // ms/frame, Mpix/s, then vs the reference and vs the ideal each max, mean, PSNR,
    // differing (no yardstick columns without --yardstick, no shaders column
    // without --shaders naming the ubershader: bench_cli.rs reads that one).
    let cols: Vec<&str> = row.split('|').map(str::trim).filter(|c| !c.is_empty()).collect();
    assert_eq!(cols.len(), 18, "{row}");
    assert_eq!((cols[2], cols[3]), ("fast", "as written, 1 pass"), "{row}");
    let max_err: f32 = cols[10].parse().unwrap();
    assert!(
        max_err <= 1.0,
        "one-stage MODULATE stays within 1/255 of the reference: {row}"
    );
}

/// The PNG holds what the screen showed (RGB) unless `--alpha` asks for the
/// framebuffer's alpha too: TFACTOR with alpha 0x40 in colour and alpha.
#[test]
fn png_is_rgb_by_default_and_keeps_alpha_on_request() {
    let tmp = scratch("alpha");
    let dir = tmp.path().to_path_buf();
    let setup = "SetRenderState(D3DRS_TEXTUREFACTOR, 0x40c08020);\n\
                 SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG1);\n\
                 SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_TFACTOR);\n\
                 SetTextureStageState(0, D3DTSS_ALPHAOP, D3DTOP_SELECTARG1);\n\
                 SetTextureStageState(0, D3DTSS_ALPHAARG1, D3DTA_TFACTOR);\n";
    let scene = write_scene(&dir, setup, "");
    let (rgb, rgba) = (dir.join("rgb.png"), dir.join("rgba.png"));
    let scene = scene.to_str().unwrap();
    let o = texstage(&["render", scene, "-o", rgb.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = texstage(&["render", scene, "-o", rgba.to_str().unwrap(), "--alpha"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rgb = image::open(&rgb).expect("a real PNG");
    assert_eq!(rgb.color(), image::ColorType::Rgb8);
    assert_eq!(rgb.into_rgb8().get_pixel(3, 3).0, [0xc0, 0x80, 0x20]);
    let rgba = image::open(&rgba).expect("a real PNG");
    assert_eq!(rgba.color(), image::ColorType::Rgba8);
    assert_eq!(rgba.into_rgba8().get_pixel(3, 3).0, [0xc0, 0x80, 0x20, 0x40]);
}

#[test]
fn a_setup_given_where_a_scene_is_read_says_a_scene_toml_is_wanted() {
    // Before: a TOML parse error at 1:4 of the .tss.
    let tss = scenes_dir().join("dot3.tss");
    for args in [
        vec!["trace", tss.to_str().unwrap(), "--pixel", "1,1"],
        vec!["keys", tss.to_str().unwrap()],
    ] {
        let o = texstage(&args);
        assert_clean_failure(&o);
        let e = stderr(&o);
        assert!(
            e.contains("dot3.tss: is a stage setup (.tss), and this command takes a scene .toml")
                && e.contains("setup = \"dot3.tss\""),
            "{args:?}: {e}"
        );
    }
}

#[test]
fn a_cache_dir_naming_a_file_asks_for_a_folder() {
    // Before: "File exists (os error 17)".
    let dir = scratch("cache-file");
    let file = dir.path().join("cache");
    std::fs::write(&file, "x").unwrap();
    let o = texstage(&[
        "render",
        scenes_dir().join("dot3.toml").to_str().unwrap(),
        "-o",
        dir.path().join("o.png").to_str().unwrap(),
        "--cache-dir",
        file.to_str().unwrap(),
    ]);
    assert_clean_failure(&o);
    let e = stderr(&o);
    assert!(
        e.contains("is a file, not a folder") && e.contains("help: give --cache-dir"),
        "{e}"
    );
    assert!(!e.contains("os error 17"), "{e}");
    assert_eq!(std::fs::read(&file).unwrap(), b"x", "the file is untouched");
}

#[test]
fn an_empty_setup_warns_that_it_is_empty() {
    let dir = scratch("empty-setup");
    std::fs::write(dir.path().join("empty.tss"), "").unwrap();
    let o = texstage(&["explain", dir.path().join("empty.tss").to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("empty.tss:1:1: warning: the file is empty"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn gpu_validation_if_present_says_when_the_layer_is_missing_and_required_says_when_disabled() {
    let dir = scratch("no-layer");
    let run = |env: (&str, &str), validation: &str| {
        std::process::Command::new(env!("CARGO_BIN_EXE_texstage"))
            .args([
                "render",
                &scene("dot3.toml"),
                "--size",
                "8x8",
                "--force",
                "-o",
                dir.path().join("o.png").to_str().unwrap(),
                "--validation",
                validation,
            ])
            .env("RUST_BACKTRACE", "0")
            .env(env.0, env.1)
            .output()
            .unwrap()
    };
    // Before: if-present without the layer ran silently.
    let o = run(("VK_LAYER_PATH", "/nonexistent-texstage-layer-dir"), "if-present");
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o)
            .contains("warning: VK_LAYER_KHRONOS_validation is not available; running without validation"),
        "{}",
        stderr(&o)
    );
    // Before: "required but is not installed" although it is installed.
    let o = run(("VK_LOADER_LAYERS_DISABLE", "~all~"), "required");
    assert_clean_failure(&o);
    assert!(
        stderr(&o).contains("the environment disables it (VK_LOADER_LAYERS_DISABLE=~all~)"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn gpu_render_with_the_ubershader_writes_the_specialised_shaders_png() {
    let tmp = scratch("shaders");
    let scene = scenes_dir().join("embm.toml");
    let render = |kind: &str| {
        let out = tmp.path().join(format!("{kind}.png"));
        let o = texstage(&[
            "render",
            scene.to_str().unwrap(),
            "--size",
            "32x32",
            "--shaders",
            kind,
            "-o",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(stdout(&o).contains(&format!(" {kind} on ")), "{}", stdout(&o));
        std::fs::read(out).unwrap()
    };
    assert_eq!(render("uber"), render("specialised"));
    let o = texstage(&[
        "render",
        scene.to_str().unwrap(),
        "--shaders",
        "mega",
        "-o",
        "x.png",
    ]);
    assert!(
        !o.status.success() && stderr(&o).contains("specialised"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn gpu_a_draw_past_the_memory_cap_fails_cleanly_and_keeps_the_old_file() {
    let tmp = scratch("memory_cap");
    let dir = tmp.path().to_path_buf();
    let out = dir.join("o.png");
    std::fs::write(&out, b"the user's file").unwrap();
    let scene = scenes_dir().join("dot3_two_pass.toml");
    let o = texstage(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--force",
        "--max-device-memory",
        "1",
    ]);
    assert_clean_failure(&o);
    let e = stderr(&o);
    assert!(e.contains("would pass the memory budget of 1048576 bytes"), "{e}");
    assert!(e.contains("help: render at a smaller size"), "{e}");
    assert_eq!(std::fs::read(&out).unwrap(), b"the user's file");
}

#[test]
fn every_error_in_a_setup_is_reported_with_a_caret() {
    let tmp = scratch("several_errors");
    let dir = tmp.path().to_path_buf();
    let scene = write_scene(
        &dir,
        "SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_MODULAT);\n\
         SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_TEXTUR);\n",
        "",
    );
    let o = render_to_scratch(&scene, &dir);
    assert_clean_failure(&o);
    let e = stderr(&o);
    assert!(
        e.contains("setup.tss:1:41: error:") && e.contains("setup.tss:2:43: error:"),
        "{e}"
    );
    assert!(
        e.contains(" 2 | SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_TEXTUR);"),
        "{e}"
    );
    assert!(e.contains("2 errors in"), "{e}");
}
