//! `sepao view`: the scene in a window, live. The frames are the offline ones (`gpu::Frame`,
//! only the passes the effects call for), the camera is per-frame data, the panel re-plans the
//! frames with what they already built, and a split screen, a difference or a Yee map puts the
//! chosen variant beside the full form, with every pass's GPU time as a rolling median.
//!
//! | module | what |
//! |---|---|
//! | `settings` | every control's value, and what a change asks of the frames |
//! | `navigation` | fly and orbit |
//! | `compose` | the picture from the frames' images (view_compose.comp) |
//! | `screen` | swapchain, blit, the panel drawn over, present, screenshot |
//! | `panel` | the egui controls and timings |
//! | `timings` | rolling medians |
//! | `script` | `--script`: a fixed sequence of steps, for tests and measurements |

pub mod compose;
pub mod navigation;
pub mod panel;
pub mod screen;
pub mod script;
pub mod settings;
pub mod timings;

use crate::error::{Error, Result};
use crate::eval::metrics::{yee, RgbImage, YeeOptions};
use crate::experiments::render::{Still, StillOptions};
use crate::gpu::Frame;
use crate::scene::{Camera, Scene};
use crate::vk::{Device, Image, Instance, InstanceOptions, Surface, ValidationLog};
use ash::vk;
use compose::Sources;
use navigation::{describe, Navigation, Navigator};
use panel::{Action, PanelInfo};
use raw_window_handle::{HasDisplayHandle, HasWindowHandle};
use screen::{Overlay, Presented, Screen};
use script::{Script, Step};
use settings::{Compare, Picture, Settings};
use std::io::{BufRead, Write};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};
use timings::{PassMedians, PassTime, TimingsReport, Window as Rolling};
use winit::application::ApplicationHandler;
use winit::dpi::{PhysicalPosition, PhysicalSize};
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::keyboard::{KeyCode, PhysicalKey};
use winit::window::{Window, WindowId};

/// Everything `sepao view` is given.
#[derive(Clone, Debug)]
pub struct ViewOptions {
    /// The scene and the AO, as `sepao render` takes them; width and height are the window's.
    pub still: StillOptions,
    /// An index or part of a device's name.
    pub device: Option<String>,
    /// The Khronos validation layer with synchronisation validation.
    pub validation: bool,
    /// FIFO; without it MAILBOX or IMMEDIATE where the surface offers them.
    pub vsync: bool,
    pub scale: settings::RenderScale,
    /// Frames the rolling medians are over.
    pub median_frames: usize,
    pub script: Option<PathBuf>,
}

/// What a viewing session leaves behind.
pub struct ViewOutcome {
    /// The validation layer's log, when validation was on.
    pub validation: Option<ValidationLog>,
    pub frames_presented: u64,
}

/// How long a script's `resize` waits for frames at the new size.
const RESIZE_TIMEOUT: Duration = Duration::from_secs(30);
/// The classic accumulator's history N while the camera moves (when the chosen N is longer): a
/// short history follows a moving view, a long one converges while it stands still
/// (docs/findings.md, "Accuracy across frames": N = 8 kept a moving camera near one frame's
/// error, N = 64 did not). The adaptive blend (the default) shortens it per pixel itself.
const MOVING_HISTORY: u32 = 8;
/// The longest step a held key moves the camera by in one frame: after a stall (a rebuild, a
/// Yee map) the camera does not jump.
const MAX_STEP_SECONDS: f32 = 0.1;

/// Opens the window and runs until it is closed or the script quits.
pub fn run(options: &ViewOptions) -> Result<ViewOutcome> {
    let still = Still::new(&options.still)?;
    let script = options.script.as_deref().map(Script::load).transpose()?;
    if !(options.median_frames >= 1 && options.median_frames <= 10_000) {
        return Err(Error::InvalidParameter(format!("--median-frames {}: 1 … 10000", options.median_frames)));
    }
    let set = |v: &str| std::env::var_os(v).is_some_and(|s| !s.is_empty());
    if !set("DISPLAY") && !set("WAYLAND_DISPLAY") {
        return Err(no_display("neither DISPLAY nor WAYLAND_DISPLAY is set"));
    }
    let event_loop = EventLoop::new().map_err(|e| no_display(&format!("the display refused the connection ({e})")))?;
    let mut app = App { options: options.clone(), still, script: script.map(ScriptRunner::new), viewer: None, failure: None, validation: None, frames: 0 };
    event_loop.run_app(&mut app).map_err(|e| Error::Presentation(format!("the window's event loop failed: {e}")))?;
    // The frames, swapchain and surface go before the window, and everything before the log is read.
    if let Some(viewer) = app.viewer.take() {
        app.frames = viewer.frames_presented;
    }
    if let Some(error) = app.failure {
        return Err(error);
    }
    if let Some(runner) = &app.script {
        if !runner.finished {
            let line = runner.script.steps.get(runner.next).map_or(0, |s| s.0);
            return Err(Error::Presentation(format!("the window was closed before the script finished ({}:{line})", runner.script.path.display())));
        }
    }
    Ok(ViewOutcome { validation: app.validation, frames_presented: app.frames })
}

fn no_display(why: &str) -> Error {
    Error::Presentation(format!(
        "sepao view needs a display: {why}.\n  Set DISPLAY (X11) or WAYLAND_DISPLAY (Wayland) to a running display server (on a machine without one: \
         `Xvfb :99 & DISPLAY=:99 sepao view …`), or render offline with `sepao render`"
    ))
}

struct App {
    options: ViewOptions,
    still: Still,
    script: Option<ScriptRunner>,
    viewer: Option<Viewer>,
    failure: Option<Error>,
    validation: Option<ValidationLog>,
    frames: u64,
}

impl App {
    fn fail(&mut self, event_loop: &ActiveEventLoop, error: Error) {
        if self.failure.is_none() {
            self.failure = Some(error);
        }
        event_loop.exit();
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.viewer.is_some() || self.failure.is_some() {
            return;
        }
        match Viewer::open(event_loop, &self.options, &self.still) {
            Ok(viewer) => {
                self.validation = viewer.validation.clone();
                self.viewer = Some(viewer);
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(viewer) = self.viewer.as_mut() else { return };
        match viewer.on_event(&event, self.script.as_mut()) {
            Ok(true) => {}
            Ok(false) => event_loop.exit(),
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn about_to_wait(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(viewer) = &self.viewer {
            viewer.window.request_redraw();
        }
    }

    /// The frames, swapchain, surface and device go while the event loop (and its display
    /// connection) still stands.
    fn exiting(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(viewer) = self.viewer.take() {
            self.frames = viewer.frames_presented;
        }
    }
}

/// Where a script stands.
struct ScriptRunner {
    script: Script,
    next: usize,
    frames_left: u32,
    resize: Option<((u32, u32), Instant)>,
    finished: bool,
}

impl ScriptRunner {
    fn new(script: Script) -> ScriptRunner {
        ScriptRunner { script, next: 0, frames_left: 0, resize: None, finished: false }
    }

    /// Whether the runner waits for frames (or a resize) before its next step.
    fn waiting(&self) -> bool {
        self.frames_left > 0 || self.resize.is_some()
    }
}

/// A mouse drag: of the camera, or of the split screen's divider.
#[derive(Clone, Copy, PartialEq)]
enum Drag {
    Camera,
    Divider,
}

struct YeeMap {
    image: Image,
    failing_fraction: f64,
    visible: bool,
    cpu_ms: f64,
    /// Made from the frames as they are now (no setting or camera changed since).
    current: bool,
}

struct Viewer {
    // Field order is drop order: frames and the map, then the screen (swapchain, surface),
    // then the window the surface belongs to, the device last.
    yee: Option<YeeMap>,
    full: Option<Frame>,
    variant: Frame,
    screen: Screen,
    egui_state: egui_winit::State,
    egui: egui::Context,
    window: Arc<Window>,
    device: Arc<Device>,
    validation: Option<ValidationLog>,
    scene: Scene,
    /// The scene file's cameras, the first the scene's own.
    cameras: Vec<Camera>,
    /// What the frames were made with.
    settings: Settings,
    /// What the controls asked for: applied at the start of the next frame.
    pending: Settings,
    refused: Option<String>,
    navigator: Navigator,
    /// The camera the frames draw from.
    camera: Camera,
    /// The window size the frames were made for.
    frames_for: (u32, u32),
    variant_times: PassMedians,
    full_times: PassMedians,
    frame_times: Rolling,
    last_present: Option<Instant>,
    last_update: Instant,
    frames_presented: u64,
    cursor: Option<PhysicalPosition<f64>>,
    drag: Option<Drag>,
    screenshot_to: Option<PathBuf>,
    yee_requested: bool,
    /// The window is hidden (minimised, or covered on a compositor that says so).
    occluded: bool,
    /// Frames accumulated so far: the next frame's index in the sequence of frame tables.
    frame_count: u32,
    notes_said: Vec<String>,
}

impl Viewer {
    fn open(event_loop: &ActiveEventLoop, options: &ViewOptions, still: &Still) -> Result<Viewer> {
        let (width, height) = still.resolution();
        let attributes = Window::default_attributes().with_title("sepao view").with_inner_size(PhysicalSize::new(width, height));
        let window = Arc::new(event_loop.create_window(attributes).map_err(|e| Error::Presentation(format!("cannot open a window: {e}")))?);
        let display = event_loop.display_handle().map_err(|e| Error::Presentation(format!("no display handle: {e}")))?.as_raw();
        let window_handle = window.window_handle().map_err(|e| Error::Presentation(format!("no window handle: {e}")))?.as_raw();
        let instance_options = InstanceOptions {
            validation: options.validation,
            sync_validation: options.validation,
            print_messages: true,
            presentation: Some(display),
        };
        let instance = Instance::new(&instance_options)?;
        // SAFETY: the window lives in the viewer, which drops the screen (and the surface) first.
        let surface = Arc::new(unsafe { Surface::new(&instance, display, window_handle) }?);
        let (device, note) = Device::presenting(instance, options.device.as_deref(), &surface)?;
        if let Some(note) = note {
            eprintln!("note: {note}");
        }
        let validation = options.validation.then(|| device.validation_log());
        let size = window.inner_size();
        let screen = Screen::new(&device, surface, (size.width, size.height), options.vsync)?;
        let scene = still.scene().clone();
        let mut settings = Settings::new(still.effects(), still.params(), still.preset(), scene.settings.ao_power());
        settings.multibounce = still.multibounce();
        settings.scale = options.scale;
        settings.check()?;
        let cameras: Vec<Camera> = std::iter::once(scene.camera).chain(scene.extra_cameras.iter().copied()).collect();
        let navigator = Navigator::new(&scene.camera, scene.mesh.bounds());
        let egui = egui::Context::default();
        let egui_state = egui_winit::State::new(egui.clone(), egui::ViewportId::ROOT, &window, Some(window.scale_factor() as f32), None, None);
        let camera = scene.camera;
        let variant = build_frame(&device, &scene, &settings, (size.width, size.height), false)?;
        let mut viewer = Viewer {
            yee: None,
            full: None,
            variant,
            screen,
            egui_state,
            egui,
            window,
            device,
            validation,
            scene,
            cameras,
            pending: settings.clone(),
            settings,
            refused: None,
            navigator,
            camera,
            frames_for: (size.width, size.height),
            variant_times: PassMedians::new(options.median_frames),
            full_times: PassMedians::new(options.median_frames),
            frame_times: Rolling::new(options.median_frames),
            last_present: None,
            last_update: Instant::now(),
            frames_presented: 0,
            cursor: None,
            drag: None,
            screenshot_to: None,
            yee_requested: false,
            occluded: false,
            frame_count: 0,
            notes_said: Vec::new(),
        };
        viewer.sync_full_frame()?;
        Ok(viewer)
    }

    /// Handles one window event; false when the viewer should close.
    fn on_event(&mut self, event: &WindowEvent, script: Option<&mut ScriptRunner>) -> Result<bool> {
        let response = self.egui_state.on_window_event(&self.window, event);
        match event {
            WindowEvent::CloseRequested | WindowEvent::Destroyed => return Ok(false),
            WindowEvent::Resized(size) => self.screen.resize(size.width, size.height),
            WindowEvent::Occluded(hidden) => self.occluded = *hidden,
            WindowEvent::RedrawRequested => return self.redraw(script),
            // A release always counts (a key held when the panel took the focus must not stick).
            WindowEvent::KeyboardInput { event, .. } if !response.consumed || event.state == ElementState::Released => {
                let pressed = event.state == ElementState::Pressed;
                if let PhysicalKey::Code(code) = event.physical_key {
                    let held = &mut self.navigator.held;
                    match code {
                        KeyCode::KeyW | KeyCode::ArrowUp => held.forward = pressed,
                        KeyCode::KeyS | KeyCode::ArrowDown => held.back = pressed,
                        KeyCode::KeyA | KeyCode::ArrowLeft => held.left = pressed,
                        KeyCode::KeyD | KeyCode::ArrowRight => held.right = pressed,
                        KeyCode::KeyE | KeyCode::PageUp => held.up = pressed,
                        KeyCode::KeyQ | KeyCode::PageDown => held.down = pressed,
                        KeyCode::ShiftLeft | KeyCode::ShiftRight => held.fast = pressed,
                        KeyCode::KeyP if pressed && !event.repeat => println!("{}", describe(&self.camera)),
                        KeyCode::F1 if pressed && !event.repeat => self.pending.panel = !self.pending.panel,
                        KeyCode::Escape if pressed => return Ok(false),
                        _ => {}
                    }
                }
            }
            WindowEvent::MouseInput { state, button: MouseButton::Left, .. } => {
                if *state == ElementState::Released {
                    self.drag = None;
                } else if !response.consumed && !self.egui.egui_wants_pointer_input() {
                    let near_divider = self.cursor.is_some_and(|c| {
                        let width = self.window.inner_size().width as f64;
                        self.settings.compare == Compare::Split && (c.x - self.settings.split as f64 * width).abs() < 8.0
                    });
                    self.drag = Some(if near_divider { Drag::Divider } else { Drag::Camera });
                }
            }
            WindowEvent::CursorMoved { position, .. } => {
                if let (Some(drag), Some(before)) = (self.drag, self.cursor) {
                    match drag {
                        Drag::Camera => self.navigator.drag((position.x - before.x) as f32, (position.y - before.y) as f32),
                        Drag::Divider => {
                            let width = self.window.inner_size().width.max(1) as f64;
                            self.pending.split = (position.x / width).clamp(0.0, 1.0) as f32;
                        }
                    }
                }
                self.cursor = Some(*position);
            }
            WindowEvent::MouseWheel { delta, .. } if !response.consumed => {
                let lines = match delta {
                    MouseScrollDelta::LineDelta(_, y) => *y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
                self.navigator.scroll(lines);
            }
            _ => {}
        }
        Ok(true)
    }

    /// One frame: the script's next steps, the controls' changes, the frames, the panel, the
    /// present. False when the script quits.
    fn redraw(&mut self, mut script: Option<&mut ScriptRunner>) -> Result<bool> {
        let size = self.window.inner_size();
        if size.width == 0 || size.height == 0 || self.occluded {
            // Hidden: nothing to present, so nothing is rendered until the window returns.
            std::thread::sleep(Duration::from_millis(50));
            self.last_update = Instant::now();
            return Ok(true);
        }
        if let Some(runner) = script.as_deref_mut() {
            if !self.run_script(runner)? {
                return Ok(false);
            }
        }
        let now = Instant::now();
        let moved = self.navigator.update((now - self.last_update).as_secs_f32().min(MAX_STEP_SECONDS));
        self.last_update = now;
        self.apply_settings()?;
        let camera = self.navigator.camera();
        let moving = moved || camera != self.camera;
        if moving {
            self.set_camera(camera)?;
        }
        self.advance_accumulation(moving)?;
        let variant_timings = run_frame(&mut self.variant)?;
        self.variant_times.push(&variant_timings);
        if let Some(full) = &mut self.full {
            let full_timings = run_frame(full)?;
            self.full_times.push(&full_timings);
        }
        if self.yee_requested {
            self.yee_requested = false;
            self.compute_yee()?;
        }
        let overlay = if self.settings.panel { Some(self.run_panel()) } else { None };
        let sources = Sources { variant: &self.variant, full: self.full.as_ref(), yee: self.yee.as_ref().map(|y| &y.image) };
        let overlay_ref = overlay.as_ref().map(|(primitives, textures, ppp)| Overlay { primitives, textures, pixels_per_point: *ppp });
        let presented = self.screen.present(&sources, &self.settings, overlay_ref, self.screenshot_to.is_some())?;
        for note in &self.screen.notes {
            if !self.notes_said.contains(note) {
                eprintln!("note: {note}");
                self.notes_said.push(note.clone());
            }
        }
        if let Presented::Shown { width, height, screenshot } = presented {
            let now = Instant::now();
            if let Some(last) = self.last_present {
                self.frame_times.push((now - last).as_secs_f64() * 1e3);
            }
            self.last_present = Some(now);
            self.frames_presented += 1;
            if let (Some(path), Some(pixels)) = (self.screenshot_to.take(), screenshot) {
                if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
                    crate::output::create_dir(dir)?;
                }
                crate::output::write_rgba_png(&path, &pixels, width, height)?;
            }
            if let Some(runner) = script.as_deref_mut() {
                runner.frames_left = runner.frames_left.saturating_sub(1);
                if runner.resize.is_some_and(|(size, _)| (width, height) == size) {
                    runner.resize = None;
                }
            }
        }
        if let Some((size, deadline)) = script.and_then(|r| r.resize) {
            if Instant::now() > deadline {
                let now = self.screen.extent().map_or("no frames".into(), |(w, h)| format!("frames still come at {w}×{h}"));
                return Err(Error::Presentation(format!("resize to {}×{}: {now}", size.0, size.1)));
            }
        }
        Ok(true)
    }

    /// Runs the script's steps up to the next that waits for frames; false at `quit`.
    fn run_script(&mut self, runner: &mut ScriptRunner) -> Result<bool> {
        while !runner.waiting() && !runner.finished && self.screenshot_to.is_none() {
            let Some((line, step)) = runner.script.steps.get(runner.next).cloned() else { break };
            runner.next += 1;
            let at = |e: Error| Error::InvalidParameter(format!("{}:{line}: {e}", runner.script.path.display()));
            match step {
                Step::Frames(n) => runner.frames_left = n,
                Step::Set(name, value) => {
                    let mut next = self.pending.clone();
                    next.set(&name, &value).map_err(at)?;
                    if next.compare == Compare::Yee && self.pending.compare != Compare::Yee {
                        self.yee_requested = true;
                    }
                    self.pending = next;
                }
                Step::Resize(w, h) => {
                    let _ = self.window.request_inner_size(PhysicalSize::new(w, h));
                    runner.resize = Some(((w, h), Instant::now() + RESIZE_TIMEOUT));
                    runner.frames_left = 1;
                }
                Step::Camera(n) => {
                    let camera = *self.cameras.get(n - 1).ok_or_else(|| at(Error::InvalidParameter(format!("camera {n}: the scene has {}", self.cameras.len()))))?;
                    self.navigator.jump_to(&camera);
                }
                Step::Walk(by) => self.navigator.walk(by),
                Step::Look(yaw, pitch) => self.navigator.look(yaw.to_radians(), pitch.to_radians()),
                Step::Navigation(mode) => self.navigator.mode = if mode == "orbit" { Navigation::Orbit } else { Navigation::Fly },
                Step::Yee => self.yee_requested = true,
                Step::PrintCamera => println!("{}", describe(&self.navigator.camera())),
                Step::Screenshot(path) => self.screenshot_to = Some(path),
                Step::Timings(path) => crate::output::write_json(&path, &self.timings_report())?,
                Step::Pause(name) => {
                    let position = self.window.inner_position().unwrap_or_default();
                    let size = self.window.inner_size();
                    println!("paused {name} window {} {} {} {}", position.x, position.y, size.width, size.height);
                    std::io::stdout().flush().map_err(|e| Error::Other(format!("stdout: {e}")))?;
                    let mut answer = String::new();
                    std::io::stdin().lock().read_line(&mut answer).map_err(|e| Error::Other(format!("stdin: {e}")))?;
                }
                Step::Quit => {
                    runner.finished = true;
                    return Ok(false);
                }
            }
        }
        Ok(true)
    }

    /// Brings the frames to the pending settings (or keeps the old ones, saying why).
    fn apply_settings(&mut self) -> Result<()> {
        let size = self.window.inner_size();
        let window = (size.width, size.height);
        if window.0 == 0 || window.1 == 0 {
            return Ok(());
        }
        if let Err(e) = self.pending.check() {
            self.refused = Some(e.to_string());
            self.pending = self.settings.clone();
        }
        let changes = self.settings.changes(&self.pending);
        let resized = window != self.frames_for;
        if !changes.any() && !resized {
            return Ok(());
        }
        if changes.compose && self.pending.compare == Compare::Yee && self.settings.compare != Compare::Yee {
            self.yee_requested = true;
        }
        let next = self.pending.clone();
        let rebuild = changes.rebuild || resized;
        if rebuild {
            // The old frames' memory goes before the new frames take theirs; a Yee map of the
            // old size describes nothing now.
            self.full = None;
            self.yee = None;
            self.scene.camera = self.camera;
            self.variant = build_frame(&self.device, &self.scene, &next, window, false)?;
            self.frames_for = window;
        } else if changes.replan {
            self.variant.set_ao(&next.variant_params())?;
            if let Some(full) = &mut self.full {
                if self.settings.full_params() != next.full_params() {
                    full.set_ao(&next.full_params())?;
                }
            }
        }
        if changes.power {
            self.variant.set_ao_power(next.power)?;
            if let Some(full) = &mut self.full {
                full.set_ao_power(next.power)?;
            }
        }
        if rebuild || changes.replan {
            self.variant_times.clear();
            self.full_times.clear();
            self.frame_times = Rolling::new(self.frame_times.capacity());
            self.last_present = None;
            self.refused = None;
        }
        if let Some(yee) = &mut self.yee {
            yee.current &= !(changes.replan || changes.power || self.settings.picture != next.picture);
        }
        self.settings = next;
        self.sync_full_frame()
    }

    /// The full form's frame exists exactly when the comparison needs it. Adding or removing
    /// it changes what a frame costs: the frame times start again.
    fn sync_full_frame(&mut self) -> Result<()> {
        let wanted = self.settings.compare.needs_full();
        match (&self.full, wanted) {
            (None, true) => {
                self.scene.camera = self.camera;
                self.full = Some(build_frame(&self.device, &self.scene, &self.settings, self.frames_for, true)?);
            }
            (Some(_), false) => self.full = None,
            _ => return Ok(()),
        }
        self.full_times.clear();
        self.frame_times = Rolling::new(self.frame_times.capacity());
        self.last_present = None;
        Ok(())
    }

    /// With accumulation on: the next frame table of the sequence, and the history's N (short
    /// while the camera moves). The history itself follows the camera by reprojection.
    fn advance_accumulation(&mut self, moving: bool) -> Result<()> {
        let Some(temporal) = self.settings.variant_params().temporal else { return Ok(()) };
        let index = self.frame_count % crate::ao::temporal::FRAME_SEQUENCE_PERIOD;
        self.frame_count = self.frame_count.wrapping_add(1);
        let fixed = temporal.blend == crate::ao::temporal::HistoryBlend::Fixed;
        let history = if moving && fixed { temporal.history.min(MOVING_HISTORY) } else { temporal.history };
        for frame in std::iter::once(&mut self.variant).chain(self.full.as_mut()) {
            frame.set_frame_index(index)?;
            frame.set_history_length(history)?;
        }
        Ok(())
    }

    fn set_camera(&mut self, camera: Camera) -> Result<()> {
        self.variant.set_camera(camera)?;
        if let Some(full) = &mut self.full {
            full.set_camera(camera)?;
        }
        self.camera = camera;
        if let Some(yee) = &mut self.yee {
            yee.current = false;
        }
        Ok(())
    }

    /// The Yee map of the variant against the full form, on the CPU, from the pictures of the
    /// frames as they ran last: the raw AO (as the trade-off compares it), or the final shading.
    fn compute_yee(&mut self) -> Result<()> {
        // Outside a comparison, a full frame made, run and dropped for this one map.
        let temporary = match &self.full {
            Some(_) => None,
            None => {
                self.scene.camera = self.camera;
                let mut full = build_frame(&self.device, &self.scene, &self.settings, self.frames_for, true)?;
                run_frame(&mut full)?;
                Some(full)
            }
        };
        let full = temporary.as_ref().or(self.full.as_ref()).ok_or_else(|| Error::Other("no full frame for the Yee map".into()))?;
        let (w, h) = (self.variant.width, self.variant.height);
        let picture = |frame: &Frame| -> Result<RgbImage> {
            Ok(match self.settings.picture {
                Picture::Ao => RgbImage::from_grey(w, h, &frame.read_ao()?),
                Picture::Final => RgbImage::from_rgba8(w, h, &frame.read_final()?),
                // as the picture shows it (bent.png's encoding)
                Picture::Bent => RgbImage {
                    width: w,
                    height: h,
                    pixels: frame.read_bent()?.iter().map(|b| if *b == glam::Vec3::ZERO { [0.0; 3] } else { (*b * 0.5 + glam::Vec3::splat(0.5)).to_array() }).collect(),
                },
            })
        };
        let (variant, reference) = (picture(&self.variant)?, picture(full)?);
        drop(temporary);
        let started = Instant::now();
        let result = yee(&reference, &variant, &YeeOptions::default());
        let cpu_ms = started.elapsed().as_secs_f64() * 1e3;
        let map: Vec<f32> = result.failed.iter().map(|&f| f as u32 as f32).collect();
        let image = Image::new(&self.device, "yee map", w, h, vk::Format::R32_SFLOAT, vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_DST)?;
        image.upload(&map)?;
        println!(
            "yee: {:.3} % of pixels differ{} ({} of {}), {cpu_ms:.0} ms on the CPU",
            result.failing_fraction() * 100.0,
            if result.visible { " visibly" } else { "" },
            result.failing_pixels,
            result.total_pixels
        );
        self.yee = Some(YeeMap { image, failing_fraction: result.failing_fraction(), visible: result.visible, cpu_ms, current: true });
        Ok(())
    }

    /// The panel for this frame: its tessellated shapes, its texture changes, its scale. Its
    /// edits go to the pending settings, its actions are carried out now.
    fn run_panel(&mut self) -> (Vec<egui::ClippedPrimitive>, egui::TexturesDelta, f32) {
        let info = self.panel_info();
        let mut edited = self.pending.clone();
        let mut actions = Vec::new();
        let input = self.egui_state.take_egui_input(&self.window);
        let output = self.egui.run_ui(input, |ui| actions = panel::draw(ui, &mut edited, &info));
        self.egui_state.handle_platform_output(&self.window, output.platform_output);
        if edited != self.pending {
            if edited.compare == Compare::Yee && self.pending.compare != Compare::Yee {
                self.yee_requested = true;
            }
            self.pending = edited;
        }
        for action in actions {
            match action {
                Action::PrintCamera => println!("{}", describe(&self.camera)),
                Action::Yee => self.yee_requested = true,
                Action::Camera(n) => {
                    if let Some(camera) = self.cameras.get(n - 1) {
                        self.navigator.jump_to(camera);
                    }
                }
                Action::Navigation(mode) => self.navigator.mode = mode,
            }
        }
        let primitives = self.egui.tessellate(output.shapes, output.pixels_per_point);
        (primitives, output.textures_delta, output.pixels_per_point)
    }

    fn panel_info(&self) -> PanelInfo {
        let variant = self.variant_times.medians();
        let full = self.full_times.medians();
        let mut passes: Vec<(String, Option<f64>, Option<f64>)> = variant.iter().map(|(p, ms)| (p.name().to_string(), Some(*ms), None)).collect();
        for (p, ms) in &full {
            match passes.iter_mut().find(|row| row.0 == p.name()) {
                Some(row) => row.2 = Some(*ms),
                None => passes.push((p.name().to_string(), None, Some(*ms))),
            }
        }
        let size = self.window.inner_size();
        PanelInfo {
            device: self.device.info.name.clone(),
            present_mode: self.screen.present_mode().map_or("–".into(), |m| format!("{m:?}")),
            window: (size.width, size.height),
            render: (self.variant.width, self.variant.height),
            passes,
            ao_totals: (self.variant_times.total(true), self.full.as_ref().and(self.full_times.total(true))),
            frame_ms: self.frame_times.median(),
            median_frames: self.variant_times.frames(),
            yee: self.yee.as_ref().map(|y| (y.failing_fraction, y.visible, y.cpu_ms, y.current)),
            cameras: self.cameras.len(),
            navigation: Some(self.navigator.mode),
            refused: self.refused.clone(),
            radius_hint: self.scene.suggested_radius,
        }
    }

    fn timings_report(&self) -> TimingsReport {
        let size = self.window.inner_size();
        let params = self.settings.variant_params();
        let variant_ao = self.variant_times.total(true);
        let full_ao = self.full.as_ref().and(self.full_times.total(true));
        TimingsReport {
            window: [size.width, size.height],
            render: [self.variant.width, self.variant.height],
            scale: self.settings.scale.name().to_string(),
            present_mode: self.screen.present_mode().map_or("none".into(), |m| format!("{m:?}")),
            technique: params.technique.name().to_string(),
            variant: params.variant.name().to_string(),
            size: params.size,
            frames: self.frame_times.len(),
            frame_ms: self.frame_times.median(),
            frames_per_second: self.frame_times.median().filter(|&m| m > 0.0).map(|m| 1e3 / m),
            variant_passes: PassTime::list(&self.variant_times),
            full_passes: if self.full.is_some() { PassTime::list(&self.full_times) } else { Vec::new() },
            ao_speedup: match (variant_ao, full_ao) {
                (Some(v), Some(f)) if v > 0.0 => Some(f / v),
                _ => None,
            },
        }
    }
}

/// A frame of `settings` for a window of `window`: the variant's, or the full form's.
fn build_frame(device: &Arc<Device>, scene: &Scene, settings: &Settings, window: (u32, u32), full: bool) -> Result<Frame> {
    let (width, height) = settings.scale.of(window.0, window.1);
    let params = if full { settings.full_params() } else { settings.variant_params() };
    let effects = settings.frame_effects();
    let mut frame = Frame::new(device, scene, width, height, &effects, &params)?;
    // A frame with AO is built able to blur; the blur control decides whether this plan does.
    if effects.contains(&crate::scene::Effect::Ao) && !params.blur {
        frame.set_ao(&params)?;
    }
    frame.set_ao_power(settings.power)?;
    frame.set_multibounce(settings.multibounce);
    Ok(frame)
}

/// Records and runs a frame; its timings.
fn run_frame(frame: &mut Frame) -> Result<crate::gpu::FrameTimings> {
    frame.record()?;
    frame.run()
}
