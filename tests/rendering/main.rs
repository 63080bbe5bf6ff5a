//! Rendering: MuJoCo's offscreen renderer, the video encoder, the arm's video and stills.

#[path = "../common/mod.rs"]
mod common;

mod arm_video;
mod render;
mod video;
