//! MuJoCo's own renderer, headless (the `render` feature): the plant's geometry drawn from a model
//! and a state into an RGB [`Frame`], offscreen, in a [`GlContext`] made from EGL without any
//! display; [`Camera`] and [`Framing`] say where it looks from. Without EGL on the machine only
//! rendering fails, with [`RenderError::EglUnavailable`]. `rendering.md` beside this file records
//! how the context is made and what was measured.
//!
//! Work that renders runs on a thread of its own ([`on_own_thread`]): see [`thread`] for why.

mod camera;
mod egl;
mod error;
mod gl_context;
mod renderer;
pub mod thread;

pub use camera::{Camera, CameraError, Framing};
pub use egl::EglPlatform;
pub use error::{RenderError, EGL_PACKAGES};
pub use gl_context::{GlContext, GlInfo};
pub use renderer::{Frame, Overlay, Quality, Renderer, GHOST_RGBA};
pub use thread::on_own_thread;
