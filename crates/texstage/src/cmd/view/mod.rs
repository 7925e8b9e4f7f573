//! `texstage view`: a window on a scene (winit), drawn with `render`'s
//! renderer and shown through a swapchain (`texstage_vk::WindowTarget`),
//! re-read when its files change, driven by keys, clicks or a script
//! (docs/viewer.md).
//!
//! `state` is what is shown and how it is drawn, `control` the keys and
//! script commands, `watch` the live reload; this module is the window's
//! event loop tying them together.

mod control;
mod state;
mod watch;

use std::collections::VecDeque;
use std::io::BufRead as _;
use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::{bail, Context as _, Result};
use texstage::output::{write_png, Replace};
use texstage::textures::PngChannels;
use texstage_model::profile::Profile;
use texstage_shadergen::TierKind;
use texstage_vk::{PresentFrame, Presented, WindowTarget};
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{ElementState, MouseButton, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{Key, NamedKey};
use winit::window::{Window, WindowId};

use crate::DeviceArgs;
use control::{Action, Command};
use state::Viewer;
use watch::FileWatch;

/// The window's colour outside the image (RGBA8).
const BACKGROUND: [u8; 4] = [32, 32, 40, 255];

/// How long the files must be quiet after a change before the scene is
/// re-read: an editor's save is a burst of writes, renames and chmods.
const RELOAD_QUIET: Duration = Duration::from_millis(100);

/// What `view` was asked for besides the device.
pub(crate) struct ViewRequest<'a> {
    pub scene: &'a Path,
    /// The render target's size instead of the scene's.
    pub size: Option<[u32; 2]>,
    pub profile: Option<Profile>,
    pub tier: TierKind,
    pub frame: u32,
    pub paused: bool,
    /// Script commands from this file (`-`: standard input).
    pub script: Option<&'a Path>,
}

/// What other threads tell the window.
#[derive(Debug)]
enum UserEvent {
    /// A watched file changed.
    FilesChanged,
    /// A script line (as written) and its command.
    Command(String, Command),
}

pub(crate) fn view(request: ViewRequest<'_>, device: &DeviceArgs) -> Result<()> {
    if let Some(size) = request.size {
        super::render::check_size(size)?;
    }
    let event_loop = EventLoop::<UserEvent>::with_user_event().build().context(
        "cannot open a window: no display (set DISPLAY; without a screen, run under xvfb-run -a, \
         docs/viewer.md)",
    )?;
    let presentation = texstage_vk::Presentation::for_display(&event_loop)?;
    let renderer = device.renderer_presenting(presentation)?;
    let mut viewer = Viewer::new(
        request.scene,
        request.size,
        request.profile,
        request.tier,
        request.frame,
    );
    viewer.paused = request.paused;

    let proxy = event_loop.create_proxy();
    let mut watch = FileWatch::new(move || {
        // The window is gone when this fails: nothing to tell.
        let _ = proxy.send_event(UserEvent::FilesChanged);
    })?;
    watch.watch(&watch::folders(request.scene, viewer.scene.as_ref()));

    if let Some(script) = request.script {
        spawn_script_reader(script, event_loop.create_proxy())?;
    }

    let mut app = App {
        viewer,
        renderer,
        window: None,
        target: None,
        watch,
        reload_at: None,
        reloads: 0,
        reloads_waited: 0,
        commands: VecDeque::new(),
        cursor: None,
        title: String::new(),
        validation_errors: 0,
        failed: None,
    };
    event_loop
        .run_app(&mut app)
        .context("the window's event loop failed")?;
    app.drain_validation();
    if let Some(e) = app.failed.take() {
        return Err(e);
    }
    if app.validation_errors > 0 {
        bail!("the Vulkan validation layer reported errors (above)");
    }
    Ok(())
}

/// Reads script lines on a thread of their own and sends them to the window.
fn spawn_script_reader(script: &Path, proxy: winit::event_loop::EventLoopProxy<UserEvent>) -> Result<()> {
    let reader: Box<dyn std::io::BufRead + Send> = if script == Path::new("-") {
        Box::new(std::io::BufReader::new(std::io::stdin()))
    } else {
        let file = std::fs::File::open(script)
            .with_context(|| format!("{}: cannot read the script", script.display()))?;
        Box::new(std::io::BufReader::new(file))
    };
    let name = script.display().to_string();
    std::thread::spawn(move || {
        for (n, line) in reader.lines().enumerate() {
            let Ok(line) = line else { break };
            match control::parse_command(&line) {
                Ok(Some(command)) => {
                    if proxy
                        .send_event(UserEvent::Command(line.trim().to_owned(), command))
                        .is_err()
                    {
                        break;
                    }
                }
                Ok(None) => {}
                Err(e) => eprintln!("texstage view: {name}:{}: {e}", n + 1),
            }
        }
    });
    Ok(())
}

struct App {
    viewer: Viewer,
    renderer: texstage::Renderer,
    window: Option<Arc<Window>>,
    target: Option<WindowTarget>,
    watch: FileWatch,
    /// When to re-read the scene (files changed and then were quiet).
    reload_at: Option<Instant>,
    /// Reloads made for file changes (and the `r` key) so far.
    reloads: u64,
    /// `reloads` when the last `wait-reload` returned.
    reloads_waited: u64,
    /// Script commands not run yet (the first may be waiting).
    commands: VecDeque<(String, Command)>,
    /// The mouse's position in the window, in pixels.
    cursor: Option<[f64; 2]>,
    title: String,
    validation_errors: usize,
    /// A failure that ended the viewer (a Vulkan error, not bad input).
    failed: Option<anyhow::Error>,
}

impl App {
    /// Prints the validation layer's messages so far, counting the errors.
    fn drain_validation(&mut self) {
        for m in texstage_vk::take_validation_messages() {
            eprintln!("validation: {m}");
            if m.starts_with("error") {
                self.validation_errors += 1;
            }
        }
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, e: anyhow::Error) {
        eprintln!("texstage view: {e:#}");
        self.failed.get_or_insert(e);
        event_loop.exit();
    }

    fn update_title(&mut self) {
        let title = self.viewer.title();
        if title != self.title {
            if let Some(w) = &self.window {
                w.set_title(&title);
            }
            self.title = title;
        }
    }

    /// Draws what changed and shows it; with `read_back`, returns the
    /// pixels read back from the swapchain image.
    fn show(&mut self, read_back: bool) -> Result<Option<Vec<u8>>> {
        self.viewer.draw(&mut self.renderer);
        self.update_title();
        let Some(target) = self.target.as_mut() else {
            return Ok(None);
        };
        let placeholder = [BACKGROUND];
        let frame = match &self.viewer.shown {
            Some(s) => PresentFrame {
                rgba8: &s.rgba8,
                width: s.width,
                height: s.height,
                background: BACKGROUND,
                read_back,
            },
            None => PresentFrame {
                rgba8: placeholder.as_flattened(),
                width: 1,
                height: 1,
                background: BACKGROUND,
                read_back: false,
            },
        };
        let presented = target.present(&frame)?;
        self.drain_validation();
        Ok(match presented {
            Presented::Shown { read_back } => read_back,
            Presented::Hidden => None,
        })
    }

    /// Re-reads the scene and draws it; the watch grows to its new files.
    fn reload(&mut self) {
        self.viewer.reload();
        self.viewer.draw(&mut self.renderer);
        self.watch.watch(&watch::folders(
            &self.viewer.scene_path,
            self.viewer.scene.as_ref(),
        ));
        self.reloads += 1;
        self.update_title();
        if let Some(w) = &self.window {
            w.request_redraw();
        }
    }

    fn screenshot(&mut self, path: &Path, replace: Replace) -> Result<()> {
        let read_back = self.show(true)?;
        let Some(shown) = &self.viewer.shown else {
            bail!("nothing has been drawn yet: no screenshot");
        };
        let (pixels, source) = match read_back {
            Some(p) => (p, "read back from the swapchain image"),
            None => (
                shown.rgba8.clone(),
                "the drawn frame: the window does not show all of it",
            ),
        };
        self.watch.wrote(path);
        // `render`'s PNG: RGB, as a monitor showed it.
        write_png(
            path,
            shown.width,
            shown.height,
            &pixels,
            PngChannels::Rgb,
            replace,
        )?;
        say!(
            "screenshot {} ({}x{}, {source})",
            path.display(),
            shown.width,
            shown.height
        );
        Ok(())
    }

    /// Prints `trace`'s walk for pixel `pixel` of the frame shown.
    fn trace(&mut self, pixel: [u32; 2]) -> Result<()> {
        let Some(scene) = &self.viewer.scene else {
            bail!("the scene did not load: nothing to trace");
        };
        let scene = scene.at_frame(self.viewer.frame);
        let request = crate::cmd::trace::TraceRequest {
            pixel,
            cpu_interpolants: false,
            profile: self.viewer.profile(),
            tier: self.viewer.tier,
        };
        let path = self.viewer.scene_path.clone();
        crate::cmd::trace::trace_scene(&mut std::io::stdout(), &path, scene, &request, &mut self.renderer)
    }

    /// A key's action (from the keyboard or `key NAME`).
    fn act(&mut self, event_loop: &ActiveEventLoop, action: &Action) -> Result<()> {
        if !self.viewer.apply(action) {
            match action {
                Action::Screenshot => {
                    let name = self.viewer.screenshot_name();
                    self.screenshot(&name, Replace::Never)?;
                }
                Action::Reload => self.reload(),
                Action::Quit => event_loop.exit(),
                _ => {}
            }
        }
        self.update_title();
        if let Some(w) = &self.window {
            w.request_redraw();
        }
        Ok(())
    }

    fn command(&mut self, event_loop: &ActiveEventLoop, command: &Command) -> Result<()> {
        match command {
            Command::Key(action) => return self.act(event_loop, action),
            Command::Profile(name) => self.viewer.select_profile(name.as_deref())?,
            Command::Tier(t) => self.viewer.set_tier(*t),
            Command::Frame(k) => self.viewer.set_frame(*k),
            Command::Click(pixel) => self.trace(*pixel)?,
            Command::Screenshot(path) => self.screenshot(path, Replace::Allowed)?,
            Command::WaitReload => {
                let answer = match self.viewer.error() {
                    None => "reload ok".to_owned(),
                    Some(e) => format!("reload error: {}", e.lines().next().unwrap_or_default()),
                };
                say!("{answer}");
            }
            Command::Title => {
                self.show(false)?;
                say!("title: {}", self.title);
            }
            Command::Quit => event_loop.exit(),
        }
        self.update_title();
        if let Some(w) = &self.window {
            w.request_redraw();
        }
        Ok(())
    }

    /// Runs the script's commands in order, as far as the first that must wait.
    fn run_commands(&mut self, event_loop: &ActiveEventLoop) {
        while let Some((line, command)) = self.commands.front().cloned() {
            if self.target.is_none() || event_loop.exiting() {
                return;
            }
            if command == Command::WaitReload {
                if self.reload_at.is_some() || self.reloads <= self.reloads_waited {
                    return;
                }
                self.reloads_waited = self.reloads;
            }
            self.commands.pop_front();
            if let Err(e) = self.command(event_loop, &command) {
                eprintln!("texstage view: {line}: {e:#}");
            }
            // A test reading stdout waits for this line.
            println!("done {line}");
        }
    }

    fn key_pressed(&mut self, event_loop: &ActiveEventLoop, key: &Key) {
        let name = match key {
            Key::Named(NamedKey::Space) => "space".to_owned(),
            Key::Named(NamedKey::ArrowRight) => "right".to_owned(),
            Key::Named(NamedKey::ArrowLeft) => "left".to_owned(),
            Key::Named(NamedKey::Escape) => "escape".to_owned(),
            Key::Character(c) if c.chars().all(char::is_uppercase) => {
                format!("shift+{}", c.to_lowercase())
            }
            Key::Character(c) => c.to_string(),
            _ => return,
        };
        if let Some(action) = control::key_action(&name) {
            if let Err(e) = self.act(event_loop, &action) {
                eprintln!("texstage view: {e:#}");
            }
        }
    }

    fn clicked(&mut self) {
        let (Some([x, y]), Some(shown)) = (self.cursor, &self.viewer.shown) else {
            return;
        };
        if x < 0.0 || y < 0.0 || x >= f64::from(shown.width) || y >= f64::from(shown.height) {
            return;
        }
        if let Err(e) = self.trace([x as u32, y as u32]) {
            eprintln!("texstage view: trace: {e:#}");
        }
    }
}

impl ApplicationHandler<UserEvent> for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.window.is_some() {
            return;
        }
        let [w, h] = self.viewer.scene.as_ref().map_or([256, 256], |s| s.size);
        let attributes = Window::default_attributes()
            .with_title(self.viewer.title())
            .with_inner_size(PhysicalSize::new(w, h));
        let window = match event_loop.create_window(attributes) {
            Ok(w) => Arc::new(w),
            Err(e) => return self.fail(event_loop, anyhow::anyhow!("cannot open a window: {e}")),
        };
        let size = window.inner_size();
        let handles: Arc<dyn texstage_vk::WindowHandles> = window.clone();
        match WindowTarget::new(self.renderer.context(), handles, [size.width, size.height]) {
            Ok(t) => self.target = Some(t),
            Err(e) => {
                return self.fail(
                    event_loop,
                    anyhow::Error::from(e).context("cannot present to the window"),
                )
            }
        }
        window.request_redraw();
        self.window = Some(window);
        self.run_commands(event_loop);
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                if let Some(t) = self.target.as_mut() {
                    t.resize([size.width, size.height]);
                }
                if let Some(w) = &self.window {
                    w.request_redraw();
                }
            }
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.show(false) {
                    return self.fail(event_loop, e);
                }
                self.viewer.advance();
                if self.viewer.animating() {
                    if let Some(w) = &self.window {
                        w.request_redraw();
                    }
                }
            }
            WindowEvent::KeyboardInput { event, .. } if event.state == ElementState::Pressed => {
                self.key_pressed(event_loop, &event.logical_key);
            }
            WindowEvent::CursorMoved { position, .. } => self.cursor = Some([position.x, position.y]),
            WindowEvent::CursorLeft { .. } => self.cursor = None,
            WindowEvent::MouseInput {
                state: ElementState::Pressed,
                button: MouseButton::Left,
                ..
            } => self.clicked(),
            _ => {}
        }
    }

    fn user_event(&mut self, event_loop: &ActiveEventLoop, event: UserEvent) {
        match event {
            UserEvent::FilesChanged => self.reload_at = Some(Instant::now() + RELOAD_QUIET),
            UserEvent::Command(line, command) => {
                self.commands.push_back((line, command));
                self.run_commands(event_loop);
            }
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        if let Some(at) = self.reload_at {
            if Instant::now() >= at {
                self.reload_at = None;
                self.reload();
            }
        }
        self.run_commands(event_loop);
        event_loop.set_control_flow(match self.reload_at {
            Some(at) => ControlFlow::WaitUntil(at),
            None => ControlFlow::Wait,
        });
    }

    fn exiting(&mut self, _event_loop: &ActiveEventLoop) {
        // The swapchain and surface go while the window and the display
        // connection (the event loop's) are still there.
        self.target = None;
        self.window = None;
    }
}
