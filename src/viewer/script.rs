//! `sepao view --script FILE`: a fixed sequence of steps, one a line, that drives the viewer as
//! a person would (the same settings, the same navigation, a real window), for tests and for
//! measuring. `#` starts a comment.
//!
//! | step | what it does |
//! |---|---|
//! | `frames N` | renders and presents N frames |
//! | `set NAME VALUE` | a control, as the panel sets it (`Settings::set`: technique, variant, size, …, `effect.shadows off`) |
//! | `resize W H` | asks for a window of W × H and waits until frames are presented at that size |
//! | `camera N` | the scene file's camera N (1 = the first) |
//! | `walk FORWARD RIGHT UP` | moves the camera, in scene units (as the keys do) |
//! | `look YAW PITCH` | turns it, in degrees (as the mouse does) |
//! | `navigation fly\|orbit` | how the keys and the mouse move the camera |
//! | `yee` | computes the Yee map of the variant against the full form (as the panel's button) |
//! | `print-camera` | prints the camera as a scene file's `[[camera]]` and as flags |
//! | `screenshot PATH` | writes the next presented image (what the swapchain image holds) as a PNG |
//! | `timings PATH` | writes the rolling medians of every pass's GPU time and of the frame time as JSON |
//! | `pause NAME` | prints `paused NAME window X Y W H` and waits for a line on standard input |
//! | `quit` | closes the window; the exit code is 0 only when a script reaches it |

use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

#[derive(Clone, Debug, PartialEq)]
pub enum Step {
    Frames(u32),
    Set(String, String),
    Resize(u32, u32),
    Camera(usize),
    Walk([f32; 3]),
    Look(f32, f32),
    Navigation(String),
    Yee,
    PrintCamera,
    Screenshot(PathBuf),
    Timings(PathBuf),
    Pause(String),
    Quit,
}

/// A parsed script: its steps with their line numbers.
#[derive(Clone, Debug, Default)]
pub struct Script {
    pub steps: Vec<(usize, Step)>,
    pub path: PathBuf,
}

impl Script {
    pub fn load(path: &Path) -> Result<Script> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io { path: path.to_path_buf(), source })?;
        Script::parse(&text, path)
    }

    /// The steps of `text`; an error names the file, the line and what was wrong.
    pub fn parse(text: &str, path: &Path) -> Result<Script> {
        let mut steps = Vec::new();
        for (i, line) in text.lines().enumerate() {
            let line_number = i + 1;
            let content = line.split('#').next().unwrap_or("").trim();
            if content.is_empty() {
                continue;
            }
            let step = parse_step(content).map_err(|message| Error::InvalidParameter(format!("{}:{line_number}: {message}", path.display())))?;
            steps.push((line_number, step));
        }
        if !matches!(steps.last(), Some((_, Step::Quit))) {
            return Err(Error::InvalidParameter(format!("{}: a script ends with `quit`", path.display())));
        }
        Ok(Script { steps, path: path.to_path_buf() })
    }
}

fn parse_step(content: &str) -> std::result::Result<Step, String> {
    let words: Vec<&str> = content.split_whitespace().collect();
    let args = &words[1..];
    let count = |n: usize| if args.len() == n { Ok(()) } else { Err(format!("`{}` takes {n} argument(s), got {}", words[0], args.len())) };
    let number = |s: &str| s.parse::<f32>().ok().filter(|v| v.is_finite()).ok_or_else(|| format!("{s:?} is not a number"));
    let positive = |s: &str| s.parse::<u32>().ok().filter(|&v| v > 0).ok_or_else(|| format!("{s:?} is not a positive whole number"));
    Ok(match words[0] {
        "frames" => {
            count(1)?;
            Step::Frames(positive(args[0])?)
        }
        "set" => {
            count(2)?;
            Step::Set(args[0].to_string(), args[1].to_string())
        }
        "resize" => {
            count(2)?;
            let (w, h) = (positive(args[0])?, positive(args[1])?);
            if w > 16384 || h > 16384 {
                return Err(format!("a window of {w} × {h} is larger than any display"));
            }
            Step::Resize(w, h)
        }
        "camera" => {
            count(1)?;
            Step::Camera(positive(args[0])? as usize)
        }
        "walk" => {
            count(3)?;
            Step::Walk([number(args[0])?, number(args[1])?, number(args[2])?])
        }
        "look" => {
            count(2)?;
            Step::Look(number(args[0])?, number(args[1])?)
        }
        "navigation" => {
            count(1)?;
            if !matches!(args[0], "fly" | "orbit") {
                return Err(format!("navigation {:?}: fly or orbit", args[0]));
            }
            Step::Navigation(args[0].to_string())
        }
        "yee" => {
            count(0)?;
            Step::Yee
        }
        "print-camera" => {
            count(0)?;
            Step::PrintCamera
        }
        "screenshot" | "timings" => {
            count(1)?;
            let path = PathBuf::from(args[0]);
            if words[0] == "screenshot" { Step::Screenshot(path) } else { Step::Timings(path) }
        }
        "pause" => {
            count(1)?;
            Step::Pause(args[0].to_string())
        }
        "quit" => {
            count(0)?;
            Step::Quit
        }
        other => return Err(format!("no step {other:?}: frames, set, resize, camera, walk, look, navigation, yee, print-camera, screenshot, timings, pause, quit")),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_script_parses_into_its_steps_with_their_lines() {
        let text = "# warm up\nframes 3\nset variant full   # the reference\nresize 640 480\nwalk 0.5 0 -1\nscreenshot out/a.png\nquit\n";
        let script = Script::parse(text, Path::new("s.txt")).unwrap();
        assert_eq!(
            script.steps,
            vec![
                (2, Step::Frames(3)),
                (3, Step::Set("variant".into(), "full".into())),
                (4, Step::Resize(640, 480)),
                (5, Step::Walk([0.5, 0.0, -1.0])),
                (6, Step::Screenshot("out/a.png".into())),
                (7, Step::Quit),
            ]
        );
    }

    #[test]
    fn mistakes_name_the_file_and_the_line() {
        for (text, says) in [
            ("frames 0\nquit", "s.txt:1: \"0\" is not a positive whole number"),
            ("frames\nquit", "s.txt:1: `frames` takes 1 argument(s), got 0"),
            ("frames 2\nzoom 3\nquit", "s.txt:2: no step \"zoom\""),
            ("walk 1 nan 0\nquit", "s.txt:1: \"nan\" is not a number"),
            ("resize 100000 10\nquit", "larger than any display"),
            ("frames 2", "ends with `quit`"),
        ] {
            let error = Script::parse(text, Path::new("s.txt")).unwrap_err().to_string();
            assert!(error.contains(says), "{text:?}: {error}");
        }
    }
}
