//! `texstage view` end to end under Xvfb (`xvfb-run -a`, which ci/env.sh
//! installs with the Vulkan packages): the window opens on lavapipe with
//! the validation layer required, a screenshot read back from the
//! swapchain image is byte for byte `render`'s PNG, an edit of the setup
//! file shows, a malformed edit keeps the last good image and reports its
//! `file:line:col`, a card switch draws as `render --profile` does, and
//! `quit` (what a close request does) exits 0 with the layer silent.

use std::io::{BufRead as _, BufReader, Write as _};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{channel, Receiver};
use std::sync::{Arc, Mutex};
use std::time::Duration;

mod common;
use common::*;

/// Long enough for lavapipe's first shader JIT under a loaded machine;
/// each wait ends as soon as its line arrives.
const LINE_TIMEOUT: Duration = Duration::from_secs(60);

/// `xvfb-run`, or a failure that says how to get it: the viewer's tests
/// must not pass silently on a machine that cannot run them.
fn xvfb_run() -> PathBuf {
    let found = std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .map(|d| d.join("xvfb-run"))
            .find(|p| p.is_file())
    });
    found.unwrap_or_else(|| {
        panic!("xvfb-run not found: install xvfb (apt-get install xvfb; ci/env.sh installs it when missing)")
    })
}

/// A running viewer with its script on stdin and its stdout read line by line.
struct Viewer {
    child: Child,
    stdin: Option<ChildStdin>,
    lines: Receiver<String>,
    stderr: Arc<Mutex<String>>,
}

impl Viewer {
    fn start(scene: &Path) -> Viewer {
        let mut child = Command::new(xvfb_run())
            .args(["-a", "-s", "-screen 0 640x480x24"])
            .arg(env!("CARGO_BIN_EXE_texstage"))
            .arg("view")
            .arg(scene)
            .args(["--validation", "required", "--script", "-"])
            .env("RUST_BACKTRACE", "0")
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("run xvfb-run texstage view");
        let (tx, lines) = channel();
        let stdout = child.stdout.take().unwrap();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines().map_while(Result::ok) {
                let _ = tx.send(line);
            }
        });
        let stderr = Arc::new(Mutex::new(String::new()));
        let sink = Arc::clone(&stderr);
        let err = child.stderr.take().unwrap();
        std::thread::spawn(move || {
            for line in BufReader::new(err).lines().map_while(Result::ok) {
                let mut s = sink.lock().unwrap();
                s.push_str(&line);
                s.push('\n');
            }
        });
        let stdin = child.stdin.take();
        Viewer {
            child,
            stdin,
            lines,
            stderr,
        }
    }

    fn stderr(&self) -> String {
        self.stderr.lock().unwrap().clone()
    }

    /// Sends one script line and returns the stdout lines up to its `done`.
    fn run(&mut self, line: &str) -> Vec<String> {
        let stdin = self.stdin.as_mut().expect("stdin open");
        writeln!(stdin, "{line}").expect("write to the viewer");
        stdin.flush().unwrap();
        let mut seen = Vec::new();
        loop {
            match self.lines.recv_timeout(LINE_TIMEOUT) {
                Ok(l) if l == format!("done {line}") => return seen,
                Ok(l) => seen.push(l),
                Err(e) => panic!(
                    "no `done {line}` from the viewer ({e}); stdout so far:\n{}\nstderr:\n{}",
                    seen.join("\n"),
                    self.stderr()
                ),
            }
        }
    }
}

impl Drop for Viewer {
    fn drop(&mut self) {
        if matches!(self.child.try_wait(), Ok(None)) {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

fn render(scene: &Path, out: &Path, extra: &[&str]) -> Vec<u8> {
    let mut args = vec![
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--force",
    ];
    args.extend_from_slice(extra);
    let o = texstage(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::read(out).unwrap()
}

#[test]
fn the_viewer_shows_what_render_draws_follows_edits_and_keeps_the_last_good_image() {
    let tmp = scratch("viewer");
    // The scene in a folder of its own (the viewer watches it); the
    // PNGs beside it, not in it.
    let scenes = tmp.path().join("scene");
    let out = tmp.path().join("out");
    std::fs::create_dir_all(&scenes).unwrap();
    std::fs::create_dir_all(&out).unwrap();
    for f in ["dither_r5g6b5.toml", "dither_r5g6b5.tss"] {
        std::fs::copy(scene(f), scenes.join(f)).unwrap();
    }
    let scene_file = scenes.join("dither_r5g6b5.toml");
    let setup = scenes.join("dither_r5g6b5.tss");
    let original = std::fs::read_to_string(&setup).unwrap();

    let mut viewer = Viewer::start(&scene_file);

    // 1. The first frame, read back from the swapchain image, is render's PNG.
    let shot = out.join("first.png");
    let said = viewer.run(&format!("screenshot {}", shot.display()));
    assert!(
        said.iter()
            .any(|l| l.contains("read back from the swapchain image")),
        "{said:?}\n{}",
        viewer.stderr()
    );
    let rendered = render(&scene_file, &out.join("render-first.png"), &[]);
    let first = std::fs::read(&shot).unwrap();
    assert!(
        first == rendered,
        "the viewer's first frame differs from render's PNG"
    );

    // 2. An edit of the setup file shows: stage 0 adds the vertex colour
    // to itself, twice as bright, and the frame is render's of the edit.
    let edited = original.replace(
        "D3DTSS_COLOROP,   D3DTOP_SELECTARG1);",
        "D3DTSS_COLOROP,   D3DTOP_ADD);\npDevice->SetTextureStageState(0, D3DTSS_COLORARG2, D3DTA_DIFFUSE);",
    );
    assert_ne!(edited, original, "the setup's COLOROP line moved");
    std::fs::write(&setup, &edited).unwrap();
    let said = viewer.run("wait-reload");
    assert!(
        said.contains(&"reload ok".to_owned()),
        "{said:?}\n{}",
        viewer.stderr()
    );
    let shot = out.join("edited.png");
    viewer.run(&format!("screenshot {}", shot.display()));
    let after_edit = std::fs::read(&shot).unwrap();
    assert!(after_edit != first, "the edit did not change the frame");
    let rendered = render(&scene_file, &out.join("render-edited.png"), &[]);
    assert!(
        after_edit == rendered,
        "the edited frame differs from render's PNG"
    );

    // 3. A malformed edit: the error with its file:line:col, the last
    // good image stays, the viewer goes on.
    std::fs::write(&setup, edited.replace("D3DTOP_ADD", "D3DTOP_BOGUS")).unwrap();
    let said = viewer.run("wait-reload");
    let located = format!(
        "{}:7:52: error: unknown texture op `D3DTOP_BOGUS`",
        setup.display()
    );
    assert!(
        said.iter()
            .any(|l| l.starts_with("reload error: ") && l.contains(&located)),
        "{said:?}"
    );
    assert!(viewer.stderr().contains(&located), "{}", viewer.stderr());
    let shot = out.join("malformed.png");
    viewer.run(&format!("screenshot {}", shot.display()));
    assert!(
        std::fs::read(&shot).unwrap() == after_edit,
        "a malformed edit replaced the last good image"
    );

    // 4. Fixed again, and on a card: render --profile's PNG.
    std::fs::write(&setup, &original).unwrap();
    let said = viewer.run("wait-reload");
    assert!(said.contains(&"reload ok".to_owned()), "{said:?}");
    viewer.run("profile voodoo3");
    let shot = out.join("voodoo3.png");
    viewer.run(&format!("screenshot {}", shot.display()));
    let rendered = render(
        &scene_file,
        &out.join("render-voodoo3.png"),
        &["--profile", "voodoo3"],
    );
    let on_card = std::fs::read(&shot).unwrap();
    assert!(
        on_card == rendered,
        "the voodoo3 frame differs from render --profile voodoo3"
    );
    assert!(
        on_card != first,
        "voodoo3's dither draws the gradient as the scene does"
    );

    // 5. A click's trace is `trace`'s.
    let said = viewer.run("click 100 20");
    assert!(
        said.iter().any(|l| l.contains("pixel (100, 20)"))
            && said.iter().any(|l| l.starts_with("reference [")),
        "{said:?}"
    );

    // 6. Quit (the close request's path): exit 0, the validation layer silent.
    let stdin = viewer.stdin.as_mut().unwrap();
    writeln!(stdin, "quit").unwrap();
    drop(viewer.stdin.take());
    let status = viewer.child.wait().unwrap();
    let err = viewer.stderr();
    assert!(status.success(), "viewer exited with {status}:\n{err}");
    assert!(!err.contains("validation:"), "the validation layer spoke:\n{err}");
}

#[test]
fn the_viewer_without_a_display_says_how_to_get_one() {
    let o = Command::new(env!("CARGO_BIN_EXE_texstage"))
        .args(["view", &scene("dither_r5g6b5.toml")])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .env("RUST_BACKTRACE", "0")
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = stderr(&o);
    assert!(err.contains("no display") && err.contains("xvfb-run"), "{err}");
}
