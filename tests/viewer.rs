//! `sepao view` in a real window, on an X server of its own (Xvfb), driven by `--script`
//! with the validation layer and synchronisation validation on: what it shows is checked
//! against `sepao render`'s files, once through the viewer's own screenshot and once from
//! outside the program (the X server's root window).

mod common;

use common::*;
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicU32, Ordering};
use std::time::{Duration, Instant};
use x11rb::connection::Connection;
use x11rb::protocol::xproto::{self, ConnectionExt as _};

/// An Xvfb server on a display of its own, stopped when dropped.
struct XServer {
    child: Child,
    display: String,
}

static NEXT_DISPLAY: AtomicU32 = AtomicU32::new(0);

impl XServer {
    fn start() -> XServer {
        // A display number no other test process is likely to hold: from the pid, then the
        // next free one. -noreset: the server would otherwise reset, refusing connections for a
        // moment, when the readiness check below disconnects.
        let base = 200 + (std::process::id() % 400) * 8;
        for _attempt in 0..20 {
            let n = base + NEXT_DISPLAY.fetch_add(1, Ordering::SeqCst);
            if Path::new(&format!("/tmp/.X{n}-lock")).exists() {
                continue;
            }
            let child = Command::new("Xvfb")
                .args([format!(":{n}").as_str(), "-screen", "0", "1280x1024x24", "-nolisten", "tcp", "-noreset"])
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
                .expect("Xvfb (Debian's xvfb, which tools/ensure-deps.sh installs)");
            let mut server = XServer { child, display: format!(":{n}") };
            let socket = PathBuf::from(format!("/tmp/.X11-unix/X{n}"));
            let deadline = Instant::now() + Duration::from_secs(20);
            while Instant::now() < deadline {
                if socket.exists() && x11rb::connect(Some(&server.display)).is_ok() {
                    return server;
                }
                if let Ok(Some(_)) = server.child.try_wait() {
                    break; // lost a race for the display: try the next one
                }
                std::thread::sleep(Duration::from_millis(50));
            }
            server.stop();
        }
        panic!("no Xvfb could be started on 20 display numbers from :{base}: run `Xvfb :{base}` by hand to see why");
    }

    /// Stops the server with SIGTERM, so that it removes its lock file and socket.
    fn stop(&mut self) {
        let terminated = Command::new("kill").arg(self.child.id().to_string()).status().is_ok_and(|s| s.success());
        if !terminated {
            let _ = self.child.kill();
        }
        let _ = self.child.wait();
    }

    /// The pixels of `rect` (x, y, w, h) of the root window, RGB8, as the X server holds them.
    fn grab(&self, (x, y, w, h): (i16, i16, u16, u16)) -> Vec<u8> {
        let (conn, screen) = x11rb::connect(Some(&self.display)).unwrap();
        let root = conn.setup().roots[screen].root;
        let reply = conn.get_image(xproto::ImageFormat::Z_PIXMAP, root, x, y, w, h, !0).unwrap().reply().unwrap();
        assert_eq!(reply.depth, 24, "the test's Xvfb is 24-bit");
        // 24-bit ZPixmap: 32 bits a pixel, B, G, R, pad (little-endian).
        reply.data.chunks_exact(4).flat_map(|p| [p[2], p[1], p[0]]).collect()
    }

    /// The top-level windows named `name`.
    fn windows_named(&self, name: &str) -> Vec<xproto::Window> {
        let Ok((conn, screen)) = x11rb::connect(Some(&self.display)) else { return Vec::new() };
        let root = conn.setup().roots[screen].root;
        let tree = conn.query_tree(root).unwrap().reply().unwrap();
        tree.children
            .into_iter()
            .filter(|&w| {
                let title = conn.get_property(false, w, xproto::AtomEnum::WM_NAME, xproto::AtomEnum::ANY, 0, 256).ok().and_then(|c| c.reply().ok());
                title.is_some_and(|t| t.value == name.as_bytes())
            })
            .collect()
    }

    /// Asks `window` to close, as a window manager's close button does (WM_DELETE_WINDOW).
    fn close(&self, window: xproto::Window) {
        let (conn, _) = x11rb::connect(Some(&self.display)).unwrap();
        let atom = |name: &[u8]| conn.intern_atom(false, name).unwrap().reply().unwrap().atom;
        let (protocols, delete) = (atom(b"WM_PROTOCOLS"), atom(b"WM_DELETE_WINDOW"));
        let event = xproto::ClientMessageEvent::new(32, window, protocols, [delete, x11rb::CURRENT_TIME, 0, 0, 0]);
        conn.send_event(false, window, xproto::EventMask::NO_EVENT, event).unwrap();
        // A round trip before the connection closes: a server that sees a client go may drop
        // the requests it has not processed yet.
        conn.get_input_focus().unwrap().reply().unwrap();
    }
}

impl Drop for XServer {
    fn drop(&mut self) {
        self.stop();
    }
}

/// Waits for `child` at most `seconds`, then kills it: a viewer that hangs fails its test
/// instead of holding CI.
fn finish(mut child: Child, seconds: u64) -> std::process::Output {
    let deadline = Instant::now() + Duration::from_secs(seconds);
    while child.try_wait().unwrap().is_none() {
        if Instant::now() > deadline {
            let _ = child.kill();
            let output = child.wait_with_output().unwrap();
            panic!("the viewer ran past {seconds} s: {}", String::from_utf8_lossy(&output.stderr));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

/// `sepao view` with a script, its output once it ends (at most `seconds`).
fn run_viewer(mut command: Command, seconds: u64) -> std::process::Output {
    finish(command.stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap(), seconds)
}

/// `sepao view` on `x`'s display, with validation (synchronisation included).
fn viewer(x: &XServer, args: &[&str]) -> Command {
    let mut command = sepao_command();
    command.arg("view").args(args).arg("--validation").env("DISPLAY", &x.display).env_remove("WAYLAND_DISPLAY");
    command
}

fn read_png_rgb(path: &Path) -> (u32, u32, Vec<u8>) {
    let image = image::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())).to_rgb8();
    (image.width(), image.height(), image.into_raw())
}

/// The largest difference between two RGB8 images' channels, and how many channels differ.
fn difference(a: &[u8], b: &[u8]) -> (u8, usize) {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).fold((0, 0), |(max, n), (&x, &y)| (max.max(x.abs_diff(y)), n + (x != y) as usize))
}

const SCENE_ARGS: &[&str] = &["--effects", "ao,blur,shading,direct,shadows", "--technique", "vo", "--size", "7"];
const VARIANT: &[&str] = &["--variant", "separable-polar"];

fn render_final(scratch: &Scratch, name: &str, width: u32, height: u32, variant: &[&str]) -> PathBuf {
    let out = scratch.0.join(name);
    let output = sepao_command()
        .args(["render", "--width", &width.to_string(), "--height", &height.to_string(), "--out", out.to_str().unwrap()])
        .args(SCENE_ARGS)
        .args(variant)
        .output()
        .unwrap();
    assert!(output.status.success(), "render: {}", String::from_utf8_lossy(&output.stderr));
    out.join("final.png")
}

/// The tolerance between what the viewer presents and `render`'s final.png, per channel. At a
/// render scale of 1 the compose pass reads each pixel's own bytes, and the blit from the
/// 16-bit float picture to the 8-bit swapchain rounds back to them (view_compose.comp), so the
/// images are the same: measured 0 on lavapipe, the viewer's screenshot and the root window
/// both. The bound is that measurement, with no margin: a difference means a changed picture.
const SCREENSHOT_TOLERANCE: u8 = 0;

/// How much closer to the full form 24 accumulated frames of VO's polar cross must come than
/// one (AO at the display power, 160×120, k = 7, no blur): measured 0.49 (RMSE 0.0183 against
/// 0.0372 on lavapipe); the bound keeps half of that improvement.
const ACCUMULATED_AGAINST_ONE: f64 = 0.75;

#[test]
fn the_scripted_sequence_shows_on_screen_what_render_writes_and_keeps_presenting_after_a_resize() {
    let scratch = Scratch::new("viewer-sequence");
    let x = XServer::start();
    let expected = render_final(&scratch, "render-320", 320, 240, VARIANT);
    let expected_resized = render_final(&scratch, "render-400", 400, 300, VARIANT);
    let expected_full = render_final(&scratch, "render-400-full", 400, 300, &["--variant", "full"]);
    let shot = |name: &str| scratch.0.join(name).to_str().unwrap().to_string();
    let script = scratch.0.join("sequence.txt");
    std::fs::write(
        &script,
        format!(
            "set panel off\nframes 3\nscreenshot {}\npause root\nset variant full\nframes 2\nset variant separable-polar\nresize 400 300\nframes 2\nscreenshot {}\n\
             set compare split\nframes 2\nscreenshot {}\nset panel on\nframes 2\nscreenshot {}\nquit\n",
            shot("first.png"),
            shot("resized.png"),
            shot("split.png"),
            shot("panel.png")
        ),
    )
    .unwrap();
    let mut child = viewer(&x, &["--width", "320", "--height", "240", "--script", script.to_str().unwrap()])
        .args(SCENE_ARGS)
        .args(VARIANT)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let mut root = None;
    for line in BufReader::new(child.stdout.take().unwrap()).lines() {
        let line = line.unwrap();
        if let Some(rest) = line.strip_prefix("paused root window ") {
            let n: Vec<i32> = rest.split_whitespace().map(|v| v.parse().unwrap()).collect();
            let rect = (n[0] as i16, n[1] as i16, n[2] as u16, n[3] as u16);
            // The last present may still be on its way to the X server (a FIFO present is
            // handed to the driver's present thread): look again for up to 5 s.
            let (_, _, wanted) = read_png_rgb(&expected);
            let deadline = Instant::now() + Duration::from_secs(5);
            let mut pixels = x.grab(rect);
            while pixels != wanted && Instant::now() < deadline {
                std::thread::sleep(Duration::from_millis(100));
                pixels = x.grab(rect);
            }
            root = Some((n[2] as u32, n[3] as u32, pixels));
            writeln!(stdin, "go on").unwrap();
        }
    }
    let output = finish(child, 300);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "the sequence did not complete: {stderr}");
    assert!(!stderr.contains("vulkan:"), "validation messages: {stderr}");

    let (w, h, render) = read_png_rgb(&expected);
    let (sw, sh, viewer_shot) = read_png_rgb(&scratch.0.join("first.png"));
    assert_eq!((sw, sh), (w, h));
    let (max, count) = difference(&viewer_shot, &render);
    println!("viewer screenshot against render's final.png: max channel difference {max}, {count} channels differ");
    assert!(max <= SCREENSHOT_TOLERANCE, "the viewer's screenshot differs from final.png by up to {max} ({count} channels)");
    let (rw, rh, root_pixels) = root.expect("the script's pause was reached");
    assert_eq!((rw, rh), (w, h), "the window's size on the X server");
    let (max, count) = difference(&root_pixels, &render);
    println!("root window against render's final.png: max channel difference {max}, {count} channels differ");
    assert!(max <= SCREENSHOT_TOLERANCE, "what the X server shows differs from final.png by up to {max} ({count} channels)");

    // After the resize, frames come at the new size and still show the render.
    let (rw, rh, resized) = read_png_rgb(&scratch.0.join("resized.png"));
    let (ew, eh, expected_resized) = read_png_rgb(&expected_resized);
    assert_eq!((rw, rh), (ew, eh), "presenting at the new size");
    assert!(difference(&resized, &expected_resized).0 <= SCREENSHOT_TOLERANCE, "after the resize");

    // The split screen: the full form left of the divider, the variant right of it, an
    // orange line between.
    let (_, _, split) = read_png_rgb(&scratch.0.join("split.png"));
    let (_, _, full) = read_png_rgb(&expected_full);
    let row = |img: &[u8], y: usize, x0: usize, x1: usize| img[(y * 400 + x0) * 3..(y * 400 + x1) * 3].to_vec();
    for y in 0..300 {
        assert!(difference(&row(&split, y, 0, 198), &row(&full, y, 0, 198)).0 <= SCREENSHOT_TOLERANCE, "left of the divider, row {y}, is the full form");
        assert!(difference(&row(&split, y, 202, 400), &row(&expected_resized, y, 202, 400)).0 <= SCREENSHOT_TOLERANCE, "right of it, row {y}, the variant");
        assert_eq!(row(&split, y, 199, 201), [255, 128, 0, 255, 128, 0], "the divider, row {y}");
    }
    assert_ne!(difference(&full, &expected_resized).1, 0, "full and the variant differ, so the split shows both");
    // The panel is drawn over the picture.
    let (_, _, panel) = read_png_rgb(&scratch.0.join("panel.png"));
    assert!(difference(&panel, &split).1 > 1000, "the panel shows");
}

/// Every control of the panel, set through the script (the same `Settings::set` the panel's
/// edits go through): each must change the presented image or the passes that run.
#[test]
fn each_control_changes_the_image_or_the_passes() {
    let scratch = Scratch::new("viewer-controls");
    let x = XServer::start();
    // (step, what it changes), applied one after the other: each panel control through
    // `set`, and the navigation as the keys and the mouse move it.
    let controls: &[(&str, &str)] = &[
        ("set technique hbao", "image"),
        ("set variant separable-naive", "image"),
        ("set size 13", "image"),
        ("set preset low", "image"),
        ("set preset none", "image"),
        ("set radius 1.5", "image"),
        ("set power 1", "image"),
        ("set pattern 2", "image"),
        ("set layout pixel", "image"),
        ("set layout world", "image"),
        // the compact taps' chain carries the MIP's levels: the passes stay, the far taps move
        ("set depth-mip on", "image"),
        ("set tap-depth r16f", "image"),
        ("set blur box", "image"),
        ("set effect.blur off", "image"),
        ("set effect.shadows off", "image"),
        ("set effect.direct off", "image"),
        ("set effect.ao off", "image"),
        ("set effect.ao on", "image"),
        ("set picture ao", "image"),
        ("set accumulate on", "passes"),
        ("set accumulate off", "passes"),
        ("set effect.shading off", "passes"),
        ("walk 0.5 0 0", "image"),
        ("look 15 -5", "image"),
        ("navigation orbit\nlook 30 0", "image"),
        ("camera 1", "image"),
        ("set compare split", "image"),
        ("set split 0.25", "image"),
        ("set compare difference", "image"),
        ("set gain 32", "image"),
        ("set compare yee", "image"),
        ("set compare one", "image"),
        ("set scale 1/2", "image"),
        ("set scale 1/4", "image"),
        ("set panel on", "image"),
    ];
    let mut script = String::from("set panel off\nframes 2\n");
    let step = |i: usize| (scratch.0.join(format!("{i:02}.png")), scratch.0.join(format!("{i:02}.json")));
    let (png, json) = step(0);
    script += &format!("screenshot {}\ntimings {}\n", png.display(), json.display());
    for (i, (control, _)) in controls.iter().enumerate() {
        let (png, json) = step(i + 1);
        script += &format!("{control}\nframes 2\nscreenshot {}\ntimings {}\n", png.display(), json.display());
    }
    script += "quit\n";
    let path = scratch.0.join("controls.txt");
    std::fs::write(&path, script).unwrap();
    let mut command = viewer(&x, &["--width", "192", "--height", "144", "--script", path.to_str().unwrap()]);
    command.args(SCENE_ARGS);
    let output = run_viewer(command, 600);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    assert!(!stderr.contains("vulkan:"), "validation messages: {stderr}");
    let passes = |path: &Path| -> Vec<String> {
        let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        report["variant_passes"].as_array().unwrap().iter().map(|p| p["pass"].as_str().unwrap().to_string()).collect()
    };
    let mut before = (read_png_rgb(&step(0).0).2, passes(&step(0).1));
    for (i, (control, what)) in controls.iter().enumerate() {
        let (png, json) = step(i + 1);
        let after = (read_png_rgb(&png).2, passes(&json));
        match *what {
            "image" => assert!(after.0 != before.0, "{control} left the image as it was"),
            _ => assert!(after.1 != before.1, "{control} left the passes as they were: {:?}", after.1),
        }
        before = after;
    }
}

/// Accumulating live (the accumulation pass of #21, a frame table of the sequence each frame):
/// with the camera still the AO comes closer to the full form's than one frame of it; with the
/// camera moving it keeps running (the history reprojected, N shortened).
#[test]
fn the_viewer_accumulates_live_still_and_moving() {
    let scratch = Scratch::new("viewer-accumulate");
    let x = XServer::start();
    let file = |name: &str| scratch.0.join(name).display().to_string();
    let script = format!(
        "set panel off\nset picture ao\nset effect.blur off\nframes 2\nscreenshot {}\nset variant full\nframes 2\nscreenshot {}\nset variant separable-polar\n\
         set accumulate on\nframes 24\nscreenshot {}\ntimings {}\nwalk 0.02 0 0\nframes 1\nwalk 0.02 0 0\nframes 1\nwalk 0.02 0 0\nframes 1\nscreenshot {}\nquit\n",
        file("single.png"),
        file("full.png"),
        file("still.png"),
        file("still.json"),
        file("moving.png")
    );
    let path = scratch.0.join("accumulate.txt");
    std::fs::write(&path, script).unwrap();
    let mut command = viewer(&x, &["--width", "160", "--height", "120", "--script", path.to_str().unwrap()]);
    command.args(SCENE_ARGS).args(VARIANT);
    let output = run_viewer(command, 300);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success() && !stderr.contains("vulkan:"), "{stderr}");
    let grey = |name: &str| read_png_rgb(&scratch.0.join(name)).2.iter().step_by(3).map(|&v| v as f64 / 255.0).collect::<Vec<f64>>();
    let rmse = |a: &[f64], b: &[f64]| (a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / a.len() as f64).sqrt();
    let (single, full, still) = (grey("single.png"), grey("full.png"), grey("still.png"));
    let (one, accumulated) = (rmse(&single, &full), rmse(&still, &full));
    println!("AO^power against full's, one frame {one:.5}, 24 accumulated {accumulated:.5}");
    assert!(accumulated < ACCUMULATED_AGAINST_ONE * one, "24 accumulated frames ({accumulated:.5}) against one ({one:.5})");
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(scratch.0.join("still.json")).unwrap()).unwrap();
    let passes: Vec<&str> = report["variant_passes"].as_array().unwrap().iter().map(|p| p["pass"].as_str().unwrap()).collect();
    assert!(passes.contains(&"ao_accumulate"), "{passes:?}");
    assert_ne!(grey("moving.png"), still, "the moved camera's picture");
}

/// FIFO by default; `--no-vsync` takes MAILBOX or IMMEDIATE where the surface offers them
/// (lavapipe's X11 surface offers both; a surface with neither would print a note and keep FIFO).
#[test]
fn the_present_mode_is_fifo_unless_no_vsync_asks_otherwise() {
    let scratch = Scratch::new("viewer-present-mode");
    let x = XServer::start();
    for (flags, fifo) in [(&[][..], true), (&["--no-vsync"][..], false)] {
        let json = scratch.0.join(format!("{fifo}.json"));
        let script = scratch.0.join(format!("{fifo}.txt"));
        std::fs::write(&script, format!("frames 2\ntimings {}\nquit\n", json.display())).unwrap();
        let mut command = viewer(&x, &["--width", "64", "--height", "48", "--script", script.to_str().unwrap()]);
        command.args(flags);
        let output = run_viewer(command, 120);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(output.status.success() && !stderr.contains("vulkan:"), "{flags:?}: {stderr}");
        let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        let mode = report["present_mode"].as_str().unwrap().to_string();
        if fifo {
            assert_eq!(mode, "FIFO", "{flags:?}");
        } else {
            assert!(["MAILBOX", "IMMEDIATE"].contains(&mode.as_str()) || stderr.contains("neither MAILBOX nor IMMEDIATE"), "{flags:?}: {mode}, {stderr}");
        }
    }
}

#[test]
fn closing_the_window_mid_stream_ends_cleanly_without_validation_messages() {
    let x = XServer::start();
    let mut child = viewer(&x, &["--width", "160", "--height", "120"]).args(SCENE_ARGS).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    let window = loop {
        if let Some(&w) = x.windows_named("sepao view").first() {
            break w;
        }
        assert!(Instant::now() < deadline, "no viewer window appeared");
        if child.try_wait().unwrap().is_some() {
            let output = child.wait_with_output().unwrap();
            panic!("the viewer ended before its window appeared: {}", String::from_utf8_lossy(&output.stderr));
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    // Close it once frames show (the window is no longer black), while more are coming.
    let deadline = Instant::now() + Duration::from_secs(60);
    while x.grab((0, 0, 160, 120)).iter().all(|&c| c == 0) {
        assert!(Instant::now() < deadline, "no frame was presented");
        std::thread::sleep(Duration::from_millis(100));
    }
    std::thread::sleep(Duration::from_millis(500));
    x.close(window);
    let deadline = Instant::now() + Duration::from_secs(30);
    while child.try_wait().unwrap().is_none() {
        if Instant::now() > deadline {
            let _ = child.kill();
            let output = child.wait_with_output().unwrap();
            panic!("the viewer did not close: {}", String::from_utf8_lossy(&output.stderr));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    assert!(!stderr.contains("vulkan:") && !stderr.contains("panicked"), "{stderr}");
}

#[test]
fn without_a_display_the_error_names_both_variables_and_suggests_render() {
    let no_server = XServer::start();
    let unused = no_server.display.clone();
    drop(no_server); // a display nothing listens on any more
    let scratch = Scratch::new("viewer-no-display");
    let quit = scratch.0.join("quit.txt");
    std::fs::write(&quit, "frames 1\nquit\n").unwrap();
    for display in [None, Some(unused.as_str())] {
        let mut command = sepao_command();
        command.args(["view", "--width", "64", "--height", "48", "--script", quit.to_str().unwrap()]).env_remove("WAYLAND_DISPLAY").env_remove("DISPLAY");
        if let Some(d) = display {
            command.env("DISPLAY", d);
        }
        let output = run_viewer(command, 120);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(1), "{display:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{display:?}: {stderr}");
        for says in ["DISPLAY", "WAYLAND_DISPLAY", "sepao render"] {
            assert!(stderr.contains(says), "{display:?}: the error should name {says}: {stderr}");
        }
    }
}

#[test]
fn a_script_with_a_mistake_is_refused_before_a_window_opens() {
    let scratch = Scratch::new("viewer-bad-script");
    // A bad step is found before anything opens: with no display at all, the error is the
    // script's, not the display's.
    std::fs::write(scratch.0.join("worse.txt"), "frames 2\nzoom 3\nquit\n").unwrap();
    let mut command = sepao_command();
    command.args(["view", "--width", "64", "--height", "48", "--script", scratch.0.join("worse.txt").to_str().unwrap()]).env_remove("DISPLAY").env_remove("WAYLAND_DISPLAY");
    let output = run_viewer(command, 60);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("worse.txt:2: no step \"zoom\""), "{stderr}");
    assert!(!stderr.contains("needs a display"), "{stderr}");
    // A bad value is found when its step runs, and ends the run with its line.
    let path = scratch.0.join("bad.txt");
    std::fs::write(&path, "frames 2\nset variant nonsense\nquit\n").unwrap();
    let x = XServer::start();
    let output = run_viewer(viewer(&x, &["--width", "64", "--height", "48", "--script", path.to_str().unwrap()]), 120);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("bad.txt:2:") && stderr.contains("nonsense"), "{stderr}");
    assert!(!stderr.contains("panicked") && !stderr.contains("vulkan:"), "{stderr}");
}
