//! `texstage view` end to end on an X server of the test's own (Xvfb,
//! which ci/env.sh installs with the Vulkan packages): the window opens on lavapipe with
//! the validation layer required, a screenshot read back from the
//! swapchain image is byte for byte `render`'s PNG, an edit of the setup
//! file shows, a malformed edit keeps the last good image and reports its
//! `file:line:col`, a card switch draws as `render --profile` does, a
//! click prints `trace`, and the window manager's close request ends it
//! with exit 0 and the layer silent.

use std::io::{BufRead as _, BufReader, Write as _};
use std::path::Path;
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{channel, Receiver};
use std::sync::{Arc, Mutex};
use std::time::Duration;

mod common;
use common::*;

/// Long enough for lavapipe's first shader JIT under a loaded machine;
/// each wait ends as soon as its line arrives.
const LINE_TIMEOUT: Duration = Duration::from_secs(60);

/// An X server of the test's own (`Xvfb`, which ci/env.sh installs with
/// the Vulkan packages), on the first free display: the viewer's tests
/// must not pass silently on a machine that cannot run them, so a missing
/// `Xvfb` fails them.
struct XServer {
    child: Child,
    display: String,
}

impl XServer {
    fn start() -> XServer {
        let mut child = Command::new("Xvfb")
            .args(["-displayfd", "1", "-screen", "0", "640x480x24", "-nolisten", "tcp"])
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .unwrap_or_else(|e| {
                panic!("cannot run Xvfb ({e}): install xvfb (apt-get install xvfb; ci/env.sh installs it when missing)")
            });
        // Xvfb writes the display number it chose once it accepts clients.
        let mut line = String::new();
        BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut line)
            .expect("read Xvfb's display number");
        let number = line.trim();
        assert!(
            !number.is_empty() && number.chars().all(|c| c.is_ascii_digit()),
            "Xvfb said {line:?}"
        );
        XServer {
            child,
            display: format!(":{number}"),
        }
    }

    /// Sends every top-level window whose title starts with `title` the
    /// window manager's close request (ICCCM WM_DELETE_WINDOW, what a
    /// window's close button sends); returns how many it sent it to.
    fn close_windows(&self, title: &str) -> usize {
        use x11rb::connection::Connection as _;
        use x11rb::protocol::xproto::{AtomEnum, ClientMessageEvent, ConnectionExt as _, EventMask};
        let (conn, screen) = x11rb::connect(Some(&self.display)).expect("connect to Xvfb");
        let root = conn.setup().roots[screen].root;
        let atom = |name: &[u8]| conn.intern_atom(false, name).unwrap().reply().unwrap().atom;
        let (protocols, delete) = (atom(b"WM_PROTOCOLS"), atom(b"WM_DELETE_WINDOW"));
        let mut sent = 0;
        for window in conn.query_tree(root).unwrap().reply().unwrap().children {
            let name = conn
                .get_property(false, window, AtomEnum::WM_NAME, AtomEnum::ANY, 0, 1024)
                .unwrap()
                .reply()
                .unwrap()
                .value;
            if name.starts_with(title.as_bytes()) {
                let event = ClientMessageEvent::new(32, window, protocols, [delete, 0, 0, 0, 0]);
                conn.send_event(false, window, EventMask::NO_EVENT, event)
                    .unwrap();
                sent += 1;
            }
        }
        conn.flush().unwrap();
        sent
    }
}

impl Drop for XServer {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A running viewer with its script on stdin and its stdout read line by line.
struct Viewer {
    child: Child,
    stdin: Option<ChildStdin>,
    lines: Receiver<String>,
    stderr: Arc<Mutex<String>>,
}

impl Viewer {
    fn start(x: &XServer, scene: &Path) -> Viewer {
        let mut child = Command::new(env!("CARGO_BIN_EXE_texstage"))
            .arg("view")
            .arg(scene)
            .args(["--validation", "required", "--script", "-"])
            .env("RUST_BACKTRACE", "0")
            .env("DISPLAY", &x.display)
            .env_remove("WAYLAND_DISPLAY")
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("run texstage view");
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

    /// The exit status, if the viewer exits within `limit`.
    fn wait_exit_for(&mut self, limit: Duration) -> Option<std::process::ExitStatus> {
        let start = std::time::Instant::now();
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                return Some(status);
            }
            if start.elapsed() >= limit {
                return None;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Waits up to [`LINE_TIMEOUT`] for stderr to contain `text`: stderr
    /// is read on a thread of its own, so it can lag the stdout lines.
    fn stderr_containing(&self, text: &str) -> String {
        let start = std::time::Instant::now();
        loop {
            let err = self.stderr();
            if err.contains(text) || start.elapsed() >= LINE_TIMEOUT {
                return err;
            }
            std::thread::sleep(Duration::from_millis(20));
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

    let x = XServer::start();
    let mut viewer = Viewer::start(&x, &scene_file);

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
    let err = viewer.stderr_containing(&located);
    assert!(err.contains(&located), "{err}");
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

    // 6. The window's close request: exit 0, the validation layer silent.
    // The request is sent again each second until the viewer exits: under
    // Xvfb with no window manager about one close request in four was
    // never seen by winit's X11 loop (the viewer was idle in its event
    // wait; the cause is not found), and a user would click again.
    let closing = std::time::Instant::now();
    let status = loop {
        assert_eq!(
            x.close_windows("texstage view dither_r5g6b5.toml"),
            1,
            "the viewer's window"
        );
        if let Some(status) = viewer.wait_exit_for(Duration::from_secs(1)) {
            break status;
        }
        assert!(
            closing.elapsed() < LINE_TIMEOUT,
            "the viewer did not exit on close requests; stderr:\n{}",
            viewer.stderr()
        );
    };
    drop(viewer.stdin.take());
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
