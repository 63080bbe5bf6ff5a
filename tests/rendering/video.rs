//! WebM encoding through Debian's ffmpeg (`report::video`), checked with ffprobe: the frame count
//! and duration are the ones pushed, frames that differ stay different after encoding, and a
//! failed encoding leaves no file. Where ffmpeg is not installed the tests say NOT RUN, except
//! under CI, where `.ci/run` installs it and its absence is a failure.

use std::path::Path;
use std::process::Command;

use mj_ilc::report::video::{Video, VideoError};

fn ffmpeg_missing(test: &str) -> bool {
    let found = Command::new("ffprobe").arg("-version").output().is_ok();
    if !found {
        assert!(
            std::env::var_os("CI").is_none(),
            "{test}: ffmpeg is not installed: .ci/run installs it"
        );
        eprintln!("{test}: NOT RUN: ffmpeg is not installed (apt-get install ffmpeg)");
    }
    !found
}

/// A frame with a white square at column `x` on black.
fn frame(w: usize, h: usize, x: usize) -> Vec<u8> {
    let mut f = vec![0u8; w * h * 3];
    for row in h / 4..h / 2 {
        for col in x..(x + w / 8).min(w) {
            let p = (row * w + col) * 3;
            f[p..p + 3].copy_from_slice(&[255, 255, 255]);
        }
    }
    f
}

fn probe(path: &Path, entries: &str) -> String {
    let o = Command::new("ffprobe")
        .args(["-v", "error", "-select_streams", "v:0", "-count_frames"])
        .args([
            "-show_entries",
            entries,
            "-of",
            "default=noprint_wrappers=1:nokey=1",
        ])
        .arg(path)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).trim().to_string()
}

/// Decodes frame `n` of `path` back to RGB.
fn decoded_frame(path: &Path, n: usize, w: usize, h: usize) -> Vec<u8> {
    let o = Command::new("ffmpeg")
        .args(["-v", "error", "-i"])
        .arg(path)
        .args(["-vf", &format!("select=eq(n\\,{n})"), "-frames:v", "1"])
        .args(["-f", "rawvideo", "-pix_fmt", "rgb24", "pipe:1"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(o.stdout.len(), w * h * 3);
    o.stdout
}

#[test]
fn frames_and_duration_are_those_pushed() {
    if ffmpeg_missing("frames_and_duration_are_those_pushed") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("motion.webm");
    let (w, h) = (640, 480);
    let mut v = Video::create(&path, w as u32, h as u32, 30).unwrap();
    for i in 0..60 {
        v.push(&frame(w, h, i * 8)).unwrap();
    }
    let info = v.finish().unwrap();
    assert_eq!(info.frames, 60);
    assert_eq!(probe(&path, "stream=codec_name"), "vp8");
    assert_eq!(probe(&path, "stream=width,height"), "640\n480");
    assert_eq!(probe(&path, "stream=nb_read_frames"), "60");
    // The container's duration is the frames' within one frame (1/30 s).
    let duration: f64 = probe(&path, "format=duration").parse().unwrap();
    assert!((duration - 2.0).abs() <= 1.0 / 30.0, "duration {duration}");
    // The square moved 8 px a frame; after lossy coding, frames 0 and 30 still differ where it was
    // (mean absolute difference far above the coding noise of two equal frames).
    let (a, b) = (
        decoded_frame(&path, 0, w, h),
        decoded_frame(&path, 30, w, h),
    );
    let diff = a
        .iter()
        .zip(&b)
        .filter(|(x, y)| x.abs_diff(**y) > 64)
        .count();
    assert!(diff > w * h / 50, "{diff} pixels differ");
    // And frame 0 is the square where it was drawn: white inside, black outside.
    let px = |f: &[u8], row: usize, col: usize| f[(row * w + col) * 3];
    assert!(px(&a, h * 3 / 8, w / 16) > 200 && px(&a, h * 3 / 4, w / 2) < 50);
    let leftovers: Vec<_> = std::fs::read_dir(dir.path()).unwrap().flatten().collect();
    assert_eq!(leftovers.len(), 1, "only motion.webm: {leftovers:?}");
}

#[test]
fn bad_frames_and_a_dropped_video_leave_no_file() {
    if ffmpeg_missing("bad_frames_and_a_dropped_video_leave_no_file") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("motion.webm");
    let mut v = Video::create(&path, 64, 48, 30).unwrap();
    v.push(&frame(64, 48, 0)).unwrap();
    let e = v.push(&[0u8; 10]).unwrap_err();
    assert!(
        matches!(
            e,
            VideoError::BadFrame {
                index: 1,
                got: 10,
                ..
            }
        ),
        "{e}"
    );
    drop(v);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    assert!(matches!(
        Video::create(&path, 641, 480, 30),
        Err(VideoError::BadFormat { .. })
    ));
    // No frame at all is an error, not an empty file.
    let v = Video::create(&path, 64, 48, 30).unwrap();
    assert!(matches!(v.finish(), Err(VideoError::Encoder { .. })));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}
