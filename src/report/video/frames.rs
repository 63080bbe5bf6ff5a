//! Frames of recorded motions from MuJoCo's renderer, into a video or a still (the `render`
//! feature). The rendering runs on a thread of its own, joined before each function returns
//! ([`on_own_thread`]).

use std::path::Path;
use std::sync::Arc;

use super::{bounded_frame_count, caption, MotionError, MotionOptions, Replay, Video, VideoInfo};
use crate::mujoco::render::{on_own_thread, Camera, Frame, Framing, Overlay, Renderer};
use crate::mujoco::{Data, Model};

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
                actual: Data::try_new(model.clone())?,
                ghost: options
                    .ghost
                    .then(|| Data::try_new(model.clone()))
                    .transpose()?,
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
        self.actual.forward()?;
        if let Some(ghost) = &mut self.ghost {
            ghost.qpos_mut()[..self.nq].copy_from_slice(replay.q_desired.get(i));
            ghost.forward()?;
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
        &video_instants(replays, options.fps)?,
        options,
    )?
    .0)
}

/// The instants of the frames of a video of `replays`, s from each one's start, as long as the
/// longest; counted before they are made ([`bounded_frame_count`]).
fn video_instants(replays: &[Replay<'_>], fps: u32) -> Result<Vec<f64>, MotionError> {
    let longest = replays
        .iter()
        .map(|r| (r, r.shown()))
        .filter(|&(_, n)| n > 0)
        .map(|(r, n)| (r, r.duration(n)))
        .max_by(|a, b| a.1.total_cmp(&b.1));
    let frames = match longest {
        Some((r, duration)) => bounded_frame_count(&r.title, duration, fps)?,
        None => 1,
    };
    Ok((0..frames).map(|f| f as f64 / f64::from(fps)).collect())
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
    on_own_thread(|| render_video(model, replays, path, options)).map_err(MotionError::Thread)?
}

fn render_video(
    model: &Arc<Model>,
    replays: &[Replay<'_>],
    path: &Path,
    options: &MotionOptions,
) -> Result<VideoInfo, MotionError> {
    let instants = video_instants(replays, options.fps)?;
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
    on_own_thread(|| render_still(model, replay, path, options)).map_err(MotionError::Thread)?
}

fn render_still(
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
    crate::report::write_png(path, width, height, &studio.canvas)?;
    Ok(())
}
