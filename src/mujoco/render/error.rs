//! Why a frame cannot be rendered, and what EGL's error codes are called.

/// Installing these gives a headless OpenGL context on Debian 12 (llvmpipe, no GPU needed).
pub const EGL_PACKAGES: &str = "libegl1, libegl-mesa0 and libgl1-mesa-dri";

/// Why a frame cannot be rendered.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// There is no headless OpenGL on this machine: libEGL is missing, or gives no display
    /// without a window system. Everything but rendering still works.
    #[error(
        "EGL is unavailable: {reason}; headless rendering needs the Debian packages {EGL_PACKAGES}"
    )]
    EglUnavailable {
        /// What is missing, in one line.
        reason: String,
    },
    /// An EGL call failed.
    #[error("{call} failed: {}", egl_error_name(*code))]
    Egl {
        /// The call, e.g. `eglCreateContext`.
        call: &'static str,
        /// `eglGetError()` right after it.
        code: i32,
    },
    /// The OpenGL context lacks what MuJoCo's renderer needs.
    #[error("MuJoCo's renderer needs OpenGL 1.5 with GL_ARB_framebuffer_object and GL_ARB_vertex_buffer_object; this context ({info}) lacks {missing}")]
    GlUnsupported {
        /// The driver's renderer and version.
        info: String,
        /// What it lacks, comma-separated.
        missing: String,
    },
    /// A frame must have at least one pixel.
    #[error("a frame must be at least 1 × 1 pixel, not {width} × {height}")]
    EmptyFrame {
        /// Width asked for, pixels.
        width: u32,
        /// Height asked for, pixels.
        height: u32,
    },
    /// The frame is larger than the driver's framebuffer or viewport.
    #[error("a {width} × {height} frame is larger than this OpenGL ({info}) renders: at most {max_width} × {max_height} pixels")]
    FrameTooLarge {
        /// Width asked for, pixels.
        width: u32,
        /// Height asked for, pixels.
        height: u32,
        /// The largest width, pixels.
        max_width: u32,
        /// The largest height, pixels.
        max_height: u32,
        /// The driver's renderer and version.
        info: String,
    },
    /// The shadow map is larger than the driver's largest texture.
    #[error("a shadow map of {size} pixels (<visual><quality shadowsize>) is more than the largest texture this OpenGL ({info}) makes, {max}")]
    ShadowTooLarge {
        /// The shadow map's side, pixels.
        size: u32,
        /// `GL_MAX_TEXTURE_SIZE`, pixels.
        max: i32,
        /// The driver's renderer and version.
        info: String,
    },
    /// The model has more textures than MuJoCo's renderer holds.
    #[error("the model has {count} textures; MuJoCo's renderer holds at most {max}")]
    TooManyTextures {
        /// `ntex`.
        count: usize,
        /// `mjMAXTEXTURE`.
        max: usize,
    },
    /// The state given belongs to another model than the renderer's (another `Arc`, even of
    /// the same file: the renderer's meshes and textures were uploaded from its own).
    #[error(
        "the state belongs to another model than the renderer's; make it from the renderer's model"
    )]
    ForeignData,
    /// The scene holds fewer geoms than this state draws (MuJoCo's `mjWARN_VGEOMFULL`): a frame
    /// would miss some.
    #[error(
        "the scene holds {max_geoms} geoms and this state draws more; the frame would miss some"
    )]
    SceneFull {
        /// The scene's capacity.
        max_geoms: usize,
    },
    /// MuJoCo made no offscreen framebuffer (it makes none of size 0).
    #[error("MuJoCo made no offscreen framebuffer")]
    NoOffscreenBuffer,
    /// MuJoCo could not allocate what the renderer needs (a model copy, a state).
    #[error("MuJoCo could not allocate {what} for the renderer (out of memory)")]
    OutOfMemory {
        /// What, e.g. `a copy of the model`.
        what: &'static str,
    },
    /// OpenGL reported an error while rendering (e.g. out of memory).
    #[error("OpenGL error {code:#06x} while rendering ({info})")]
    Gl {
        /// `glGetError()`.
        code: i32,
        /// The driver's renderer and version.
        info: String,
    },
}

impl RenderError {
    /// `true` when this machine cannot render at all (no EGL, EGL refuses a context, or the
    /// OpenGL is too old): a caller should then skip what needs frames, say why in one line,
    /// and carry on. `false` for errors in what was asked (a frame size, a model, a state).
    pub fn is_unavailable(&self) -> bool {
        matches!(
            self,
            RenderError::EglUnavailable { .. }
                | RenderError::Egl { .. }
                | RenderError::GlUnsupported { .. }
        )
    }
}

/// The name of an EGL error code, e.g. `EGL_BAD_MATCH (0x3009)`.
pub(super) fn egl_error_name(code: i32) -> String {
    let name = match code {
        0x3000 => "EGL_SUCCESS",
        0x3001 => "EGL_NOT_INITIALIZED",
        0x3002 => "EGL_BAD_ACCESS",
        0x3003 => "EGL_BAD_ALLOC",
        0x3004 => "EGL_BAD_ATTRIBUTE",
        0x3005 => "EGL_BAD_CONFIG",
        0x3006 => "EGL_BAD_CONTEXT",
        0x3007 => "EGL_BAD_CURRENT_SURFACE",
        0x3008 => "EGL_BAD_DISPLAY",
        0x3009 => "EGL_BAD_MATCH",
        0x300A => "EGL_BAD_NATIVE_PIXMAP",
        0x300B => "EGL_BAD_NATIVE_WINDOW",
        0x300C => "EGL_BAD_PARAMETER",
        0x300D => "EGL_BAD_SURFACE",
        0x300E => "EGL_CONTEXT_LOST",
        0x322B => "EGL_BAD_DEVICE_EXT",
        _ => "unknown EGL error",
    };
    format!("{name} ({code:#06x})")
}

#[cfg(test)]
mod tests {
    use super::egl_error_name;

    #[test]
    fn egl_errors_are_named() {
        assert_eq!(egl_error_name(0x3009), "EGL_BAD_MATCH (0x3009)");
        assert_eq!(egl_error_name(0x1234), "unknown EGL error (0x1234)");
    }
}
