//! NaN, ±Inf, denormals and absurd sizes in scene and setup files are
//! refused at load with a located error (issue 13, docs/extremes.md): a
//! driver may flush a denormal to 0 where the CPU reference keeps it, and
//! an f32 that overflows to infinity is no coordinate at all.

use texstage_model::scene::Scene;

/// A three-vertex strip scene with vertex 0 at `xyzrhw` and set 0 `tex`,
/// `size`, and `setup` as its stage-setup file; loaded from a fresh folder.
fn load(size: &str, xyzrhw: &str, tex: &str, setup: &str, extra: &str) -> Result<Scene, String> {
    let dir = tempfile::tempdir().unwrap();
    let scene = format!(
        "setup = \"s.tss\"\nsize = {size}\n[geometry]\nshape = \"strip\"\n\
         [[geometry.vertices]]\nxyzrhw = {xyzrhw}\ntex = [{tex}]\n\
         [[geometry.vertices]]\nxyzrhw = [4.0, 0.0, 0.5, 1.0]\ntex = [[0.0, 0.0]]\n\
         [[geometry.vertices]]\nxyzrhw = [0.0, 4.0, 0.5, 1.0]\ntex = [[0.0, 0.0]]\n{extra}"
    );
    std::fs::write(dir.path().join("scene.toml"), scene).unwrap();
    std::fs::write(dir.path().join("s.tss"), setup).unwrap();
    let path = dir.path().join("scene.toml");
    let local = |e: String| e.replace(&format!("{}", dir.path().display()), "DIR");
    let scene = Scene::load(&path).map_err(|e| local(e.to_string()))?;
    // The setup is read when the scene is prepared: read it here.
    texstage_model::tss::load_tss(&dir.path().join("s.tss")).map_err(|e| local(e.to_string()))?;
    Ok(scene)
}

const OK_SETUP: &str = "stage 0 {\n    color = selectarg1(diffuse)\n}\n";
const V: &str = "[0.0, 0.0, 0.5, 1.0]";
const T: &str = "[0.0, 0.0]";

fn refused(result: Result<Scene, String>, at: &str, message: &str) {
    let e = match result {
        Ok(_) => panic!("loaded; expected {at}: {message}"),
        Err(e) => e,
    };
    assert!(
        e.contains(at) && e.contains(message),
        "expected {at}: …{message}…, got:\n{e}"
    );
    assert!(e.contains("help:"), "no help line:\n{e}");
}

#[test]
fn a_well_formed_scene_loads() {
    load("[4, 4]", V, T, OK_SETUP, "").unwrap();
}

#[test]
fn non_finite_and_denormal_vertex_values_are_refused_at_the_vertex() {
    let cases = [
        ("[nan, 0.0, 0.5, 1.0]", T, "non-finite value (NaN)"),
        ("[0.0, 0.0, 0.5, inf]", T, "non-finite value (inf)"),
        // 1e39 is finite in TOML's f64 and infinite as the f32 drawn.
        (V, "[1e39, 0.0]", "non-finite value (inf)"),
        (V, "[1e-40, 0.0]", "denormal value (1e-40)"),
        ("[1e-40, 0.0, 0.5, 1.0]", T, "denormal value"),
        ("[0.0, 0.0, 0.5, 1e-40]", T, "denormal value"),
    ];
    for (xyzrhw, tex, message) in cases {
        refused(
            load("[4, 4]", xyzrhw, tex, OK_SETUP, ""),
            "DIR/scene.toml:5:1",
            message,
        );
    }
}

#[test]
fn absurd_sizes_are_refused_at_the_size() {
    for size in ["[0, 4]", "[100000, 4]", "[4, 8193]"] {
        refused(
            load(size, V, T, OK_SETUP, ""),
            "DIR/scene.toml:2:8",
            "out of range",
        );
    }
}

#[test]
fn non_finite_and_denormal_lights_are_refused_at_the_light() {
    refused(
        load("[4, 4]", V, T, OK_SETUP, "[light]\nposition = [1e39, 0.0, 0.0]\n"),
        "DIR/scene.toml:15:12",
        "non-finite value (inf)",
    );
    refused(
        load(
            "[4, 4]",
            V,
            T,
            OK_SETUP,
            "[light]\ndirection = [1e-40, 0.0, 1.0]\n",
        ),
        "DIR/scene.toml:15:13",
        "denormal value",
    );
}

#[test]
fn non_finite_and_denormal_setup_floats_are_refused_where_written() {
    let native = |line: &str| format!("stage 0 {{\n    color = selectarg1(diffuse)\n    {line}\n}}\n");
    let cases = [
        (
            native("bumpenvmat00 = 1e39"),
            "DIR/s.tss:3:20",
            "BUMPENVMAT00 must be finite, found inf",
        ),
        (
            native("bumpenvmat00 = 1e-40"),
            "DIR/s.tss:3:20",
            "BUMPENVMAT00 is a denormal float",
        ),
        (
            native("lscale = nan"),
            "DIR/s.tss:3:14",
            "BUMPENVLSCALE must be finite, found NaN",
        ),
        (
            native("loffset = 1e-39"),
            "DIR/s.tss:3:15",
            "BUMPENVLOFFSET is a denormal float",
        ),
        (
            native("lodbias = 1e-40"),
            "DIR/s.tss:3:15",
            "MIPMAPLODBIAS is a denormal float",
        ),
        (
            native("texmatrix = [1e-40,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]"),
            "DIR/s.tss:3:18",
            "a texture matrix entry is a denormal float",
        ),
        (
            "SetTextureStageState(0, D3DTSS_BUMPENVMAT00, F2DW(1e-40f));\n".to_string(),
            "DIR/s.tss:1:46",
            "`F2DW` of 1e-40: a denormal float",
        ),
        (
            "SetTextureStageState(0, D3DTSS_BUMPENVMAT00, F2DW(1e39f));\n".to_string(),
            "DIR/s.tss:1:46",
            "BUMPENVMAT00 must be finite, found inf",
        ),
    ];
    for (setup, at, message) in cases {
        refused(load("[4, 4]", V, T, &setup, ""), at, message);
    }
}

#[test]
fn a_dword_zero_and_normal_floats_still_load() {
    // A small integer DWORD stays the float's bit pattern, with the
    // parser's warning (tss tests_d3d: Direct3D reads it so).
    let setup = "SetTextureStageState(0, D3DTSS_BUMPENVMAT00, 0);\n\
                 SetTextureStageState(0, D3DTSS_BUMPENVMAT10, 1);\n\
                 SetTextureStageState(0, D3DTSS_BUMPENVMAT01, F2DW(1.2e-38f));\n";
    load("[4, 4]", V, "[1.2e-38, -3.0e38]", setup, "").unwrap();
}
