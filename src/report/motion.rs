//! The arm seen moving: recorded iterations replayed through MuJoCo's own renderer, from the MJCF
//! the plant uses, into a WebM video (`motion.webm`, one panel per iteration, side by side) and a
//! still (`arm_kN.png`, a few instants of one iteration).
//!
//! Each frame sets qpos from the recorded q, and a second state from the desired q_d, which is
//! drawn over the arm as a translucent ghost; a caption names the iteration and the time. Frames
//! are taken at `fps` per second of simulated time, each showing the sample nearest its instant;
//! one camera, fixed, frames every panel's whole motion (see [`Framing::for_motion`]).

use std::path::Path;
use std::sync::Arc;

use super::video::{Video, VideoError, VideoInfo};
use super::OutputError;
use crate::experiment::{JointSeries, Trace};
use crate::mujoco::{
    Camera, CameraError, Data, Frame, Framing, Model, Overlay, Quality, RenderError, Renderer,
};

/// Why frames of a motion could not be made. [`MotionError::is_unavailable`] tells the machine's
/// limits (no EGL, no ffmpeg) from errors in what was asked.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MotionError {
    /// The renderer failed, or this machine cannot render.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// No camera frames the motion.
    #[error("cannot frame the motion: {0}")]
    Camera(#[from] CameraError),
    /// The encoder failed, or is not installed.
    #[error(transparent)]
    Video(#[from] VideoError),
    /// The still cannot be written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A recorded motion has another number of joints than the model.
    #[error("{title}: {got} joints, but the model has {expected} (nq)")]
    Joints {
        /// The motion (e.g. the trace file).
        title: String,
        /// Its joints.
        got: usize,
        /// The model's nq.
        expected: usize,
    },
    /// A recorded motion has no sample whose q and q_d are finite.
    #[error("{title}: no sample with finite q and q_d to show")]
    Empty {
        /// The motion.
        title: String,
    },
    /// Nothing to show.
    #[error("no motion to show")]
    NothingToShow,
    /// A size or rate is out of range.
    #[error("{what}: expected {expected}")]
    OutOfRange {
        /// What, with its value.
        what: String,
        /// What is allowed.
        expected: &'static str,
    },
}

impl MotionError {
    /// `true` when this machine cannot make the video at all (no headless OpenGL, no ffmpeg): the
    /// caller skips it, says why, and carries on.
    pub fn is_unavailable(&self) -> bool {
        match self {
            MotionError::Render(e) => e.is_unavailable(),
            MotionError::Video(e) => matches!(e, VideoError::NoEncoder { .. }),
            _ => false,
        }
    }
}

/// One recorded iteration to show: its sample times and its actual and desired joint angles.
#[derive(Debug, Clone)]
pub struct Replay<'a> {
    /// The caption's first line (e.g. `first iteration, k = 1`).
    pub title: String,
    /// t_i, s.
    pub t: &'a [f64],
    /// q(t_i), rad (or m for a slide joint), `nq` per sample.
    pub q: &'a JointSeries,
    /// q_d(t_i), drawn as the ghost.
    pub q_desired: &'a JointSeries,
}

impl<'a> Replay<'a> {
    /// The recorded iteration `trace`, captioned `title`.
    pub fn of_trace(title: impl Into<String>, trace: &'a Trace) -> Self {
        Replay {
            title: title.into(),
            t: &trace.t,
            q: &trace.q,
            q_desired: &trace.q_desired,
        }
    }

    /// The samples that can be shown: up to the first with a non-finite time, q or q_d (a
    /// diverged iteration's tail).
    fn shown(&self) -> usize {
        let n = self.t.len().min(self.q.len()).min(self.q_desired.len());
        (0..n)
            .find(|&i| {
                !self.t[i].is_finite()
                    || !self.q.get(i).iter().all(|v| v.is_finite())
                    || !self.q_desired.get(i).iter().all(|v| v.is_finite())
            })
            .unwrap_or(n)
    }

    /// The length of the part that can be shown, s.
    fn duration(&self, shown: usize) -> f64 {
        self.t[shown - 1] - self.t[0]
    }

    /// The shown sample nearest `time` s after the first (the last one after the end).
    fn sample_at(&self, time: f64, shown: usize) -> usize {
        let at = self.t[0] + time;
        let after = self.t[..shown].partition_point(|&t| t < at);
        if after == 0 {
            0
        } else if after >= shown {
            shown - 1
        } else if at - self.t[after - 1] <= self.t[after] - at {
            after - 1
        } else {
            after
        }
    }
}

/// How the motion is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionOptions {
    /// Width of one panel, pixels (the video is as wide as its panels together).
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// Frames per second of simulated time.
    pub fps: u32,
    /// Anti-aliasing and shadows.
    pub quality: Quality,
    /// Draw the ghost (q_d) over the arm.
    pub ghost: bool,
    /// Write the caption (title, time, what the ghost is) in each panel's corner.
    pub caption: bool,
}

impl Default for MotionOptions {
    /// 640 × 480 per panel, 30 frames per second, 4 samples of anti-aliasing and no shadows:
    /// on MuJoCo's black background the shadows fall only on the arm itself, and leaving them
    /// out makes a frame about four times cheaper on a CPU renderer.
    fn default() -> Self {
        MotionOptions {
            width: 640,
            height: 480,
            fps: 30,
            quality: Quality {
                samples: 4,
                shadow_size: 0,
            },
            ghost: true,
            caption: true,
        }
    }
}

/// How many frames show `duration` s at `fps`: one per 1/fps s from t = 0, up to but not
/// including `duration` (so the video lasts exactly `duration` when it is a whole number of
/// frames), and at least one.
pub fn frame_count(duration: f64, fps: u32) -> usize {
    let frames = (duration * f64::from(fps) - 1e-9).ceil();
    if frames.is_finite() && frames >= 1.0 {
        frames as usize
    } else {
        1
    }
}

/// The caption of a panel: the motion's title, the time shown (`t` s from its start, and
/// whether the recording has ended before the frame's instant: a shorter or diverged iteration
/// held at its last finite sample) and, if drawn, what the ghost is.
pub fn caption(title: &str, t: f64, ended: bool, ghost: bool) -> String {
    let mut text = format!("{title}\nt = {t:.2} s");
    if ended {
        text.push_str(", where the recording ends");
    }
    if ghost {
        text.push_str("\nghost: desired q_d");
    }
    text
}

/// A renderer, its camera and the two states (actual and ghost) for a set of motions, and the
/// canvas their panels are laid out on.
struct Studio {
    renderer: Renderer,
    camera: Camera,
    actual: Data,
    /// The desired configuration's state, unless the ghost is left out.
    ghost: Option<Data>,
    panel: Frame,
    canvas: Vec<u8>,
    columns: usize,
    nq: usize,
    caption: bool,
}

impl Studio {
    /// Checks `replays` against `model` and frames the configurations `instants` of each (times
    /// from its start, s) in a `columns` × `rows` canvas of panels.
    fn new(
        model: &Arc<Model>,
        replays: &[Replay<'_>],
        instants: &[f64],
        columns: usize,
        rows: usize,
        options: &MotionOptions,
    ) -> Result<(Studio, Vec<usize>), MotionError> {
        let (camera, shown) = camera_over(model, replays, instants, options)?;
        let (width, height) = (options.width, options.height);
        let renderer = Renderer::with_quality(model.clone(), width, height, options.quality)?;
        let canvas = vec![0; 3 * width as usize * height as usize * columns * rows];
        Ok((
            Studio {
                renderer,
                camera,
                actual: Data::new(model.clone()),
                ghost: options.ghost.then(|| Data::new(model.clone())),
                panel: Frame::new(width, height),
                canvas,
                columns,
                nq: model.nq(),
                caption: options.caption,
            },
            shown,
        ))
    }

    /// Draws sample `i` of `replay` with its ghost and `caption` into panel `cell` (row by
    /// row from the top left) of the canvas.
    fn draw(
        &mut self,
        replay: &Replay<'_>,
        i: usize,
        caption: &str,
        cell: usize,
    ) -> Result<(), MotionError> {
        self.actual.qpos_mut()[..self.nq].copy_from_slice(replay.q.get(i));
        self.actual.forward();
        if let Some(ghost) = &mut self.ghost {
            ghost.qpos_mut()[..self.nq].copy_from_slice(replay.q_desired.get(i));
            ghost.forward();
        }
        let overlay = Overlay {
            ghost: self.ghost.as_mut(),
            caption: self.caption.then_some(caption),
        };
        self.renderer
            .render_with(&mut self.actual, overlay, &self.camera, &mut self.panel)?;
        let row_bytes = 3 * self.panel.width() as usize;
        let stride = row_bytes * self.columns;
        let height = self.panel.height() as usize;
        let (cx, cy) = (cell % self.columns, cell / self.columns);
        for (y, src) in self.panel.rgb().chunks_exact(row_bytes).enumerate() {
            let at = (cy * height + y) * stride + cx * row_bytes;
            self.canvas[at..at + row_bytes].copy_from_slice(src);
        }
        Ok(())
    }
}

/// The fixed camera that frames `replays` at `instants` (times from each one's start, s) in
/// panels of `options`' size, and how many samples of each can be shown; checks each replay
/// against `model`.
fn camera_over(
    model: &Arc<Model>,
    replays: &[Replay<'_>],
    instants: &[f64],
    options: &MotionOptions,
) -> Result<(Camera, Vec<usize>), MotionError> {
    if replays.is_empty() {
        return Err(MotionError::NothingToShow);
    }
    if !(1..=240).contains(&options.fps) {
        return Err(MotionError::OutOfRange {
            what: format!("fps {}", options.fps),
            expected: "1 to 240 frames per second",
        });
    }
    let nq = model.nq();
    let mut shown = Vec::with_capacity(replays.len());
    for r in replays {
        for series in [r.q, r.q_desired] {
            if series.joints() != nq {
                return Err(MotionError::Joints {
                    title: r.title.clone(),
                    got: series.joints(),
                    expected: nq,
                });
            }
        }
        let n = r.shown();
        if n == 0 {
            return Err(MotionError::Empty {
                title: r.title.clone(),
            });
        }
        shown.push(n);
    }
    let mut configurations: Vec<&[f64]> = Vec::new();
    for (r, &n) in replays.iter().zip(&shown) {
        for &time in instants {
            let i = r.sample_at(time, n);
            configurations.extend([r.q.get(i), r.q_desired.get(i)]);
        }
    }
    let framing = Framing::for_motion(model, &configurations)?;
    let camera = framing.camera(model, &configurations, options.width, options.height)?;
    Ok((camera, shown))
}

/// The camera [`write_video`] draws `replays` with: fixed, framing every panel's configurations
/// (actual and desired) at every frame.
///
/// # Errors
/// As [`write_video`], before any rendering.
pub fn video_camera(
    model: &Arc<Model>,
    replays: &[Replay<'_>],
    options: &MotionOptions,
) -> Result<Camera, MotionError> {
    Ok(camera_over(
        model,
        replays,
        &video_instants(replays, options.fps),
        options,
    )?
    .0)
}

/// The instants of the frames of a video of `replays`, s from each one's start.
fn video_instants(replays: &[Replay<'_>], fps: u32) -> Vec<f64> {
    let duration = replays
        .iter()
        .map(|r| (r, r.shown()))
        .filter(|&(_, n)| n > 0)
        .map(|(r, n)| r.duration(n))
        .fold(0.0, f64::max);
    (0..frame_count(duration, fps))
        .map(|f| f as f64 / f64::from(fps))
        .collect()
}

/// Writes `path` (a `.webm`): every replay side by side, each with its ghost and caption, at
/// `options.fps` frames per second of simulated time for as long as the longest (a shorter or
/// diverged one holds its last finite sample).
///
/// # Errors
/// A replay does not match the model or has nothing finite to show; the machine cannot render or
/// encode ([`MotionError::is_unavailable`]); the renderer or ffmpeg fails.
pub fn write_video(
    model: &Arc<Model>,
    replays: &[Replay<'_>],
    path: &Path,
    options: &MotionOptions,
) -> Result<VideoInfo, MotionError> {
    let instants = video_instants(replays, options.fps);
    let (mut studio, shown) = Studio::new(model, replays, &instants, replays.len(), 1, options)?;
    let mut video = Video::create(
        path,
        options.width * replays.len() as u32,
        options.height,
        options.fps,
    )?;
    for &time in &instants {
        for (cell, (r, &n)) in replays.iter().zip(&shown).enumerate() {
            let i = r.sample_at(time, n);
            let ended = time > r.t[i] - r.t[0] + 1.0 / f64::from(options.fps);
            let text = caption(&r.title, r.t[i] - r.t[0], ended, options.ghost);
            studio.draw(r, i, &text, cell)?;
        }
        video.push(&studio.canvas)?;
    }
    Ok(video.finish()?)
}

/// How many instants a still shows, in a 2 × 2 grid: the start, a third, two thirds and the end.
pub const STILL_INSTANTS: usize = 4;

/// Writes `path` (a PNG): `replay` at [`STILL_INSTANTS`] instants evenly spread from its start to
/// its end (its last finite sample), each panel over its ghost with its time, in a 2 × 2 grid.
///
/// # Errors
/// As [`write_video`], and the PNG cannot be written.
pub fn write_still(
    model: &Arc<Model>,
    replay: &Replay<'_>,
    path: &Path,
    options: &MotionOptions,
) -> Result<(), MotionError> {
    let n = replay.shown();
    let duration = if n > 0 { replay.duration(n) } else { 0.0 };
    let instants: Vec<f64> = (0..STILL_INSTANTS)
        .map(|s| duration * s as f64 / (STILL_INSTANTS - 1) as f64)
        .collect();
    let (mut studio, shown) = Studio::new(
        model,
        std::slice::from_ref(replay),
        &instants,
        2,
        2,
        options,
    )?;
    for (cell, &time) in instants.iter().enumerate() {
        let i = replay.sample_at(time, shown[0]);
        let text = caption(
            &replay.title,
            replay.t[i] - replay.t[0],
            false,
            options.ghost,
        );
        studio.draw(replay, i, &text, cell)?;
    }
    let (width, height) = (2 * options.width, 2 * options.height);
    super::write_png(path, width, height, &studio.canvas)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(values: &[f64]) -> JointSeries {
        let mut s = JointSeries::with_capacity(1, values.len());
        for v in values {
            s.push(&[*v]);
        }
        s
    }

    #[test]
    fn frames_cover_the_iteration_at_the_rate_asked() {
        // 4 s at 30 frames/s: t = 0, 1/30, …, 119/30; 4.000 s of video.
        assert_eq!(frame_count(4.0, 30), 120);
        // 0.1 s at 30 frames/s needs 3 frames (0, 1/30, 2/30), a fraction more: 4.
        assert_eq!(frame_count(0.1, 30), 3);
        assert_eq!(frame_count(0.11, 30), 4);
        assert_eq!(frame_count(0.0, 30), 1);
        assert_eq!(frame_count(f64::NAN, 30), 1);
    }

    #[test]
    fn each_instant_shows_the_nearest_finite_sample() {
        let t = [0.0, 0.001, 0.002, 0.003, 0.004];
        let q = series(&[0.0, 1.0, 2.0, f64::NAN, 4.0]);
        let qd = series(&[0.0; 5]);
        let r = Replay {
            title: "x".into(),
            t: &t,
            q: &q,
            q_desired: &qd,
        };
        let shown = r.shown();
        assert_eq!(shown, 3, "the NaN at sample 3 ends what can be shown");
        assert_eq!(r.sample_at(0.0, shown), 0);
        assert_eq!(r.sample_at(0.0014, shown), 1);
        assert_eq!(r.sample_at(0.0016, shown), 2);
        assert_eq!(
            r.sample_at(10.0, shown),
            2,
            "held at the last finite sample"
        );
        assert_eq!(r.sample_at(-1.0, shown), 0);
        assert!((r.duration(shown) - 0.002).abs() < 1e-15);
    }
}
