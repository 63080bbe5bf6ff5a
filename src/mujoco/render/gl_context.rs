//! An OpenGL context made from the process's headless EGL display (see [`super::egl`]), current
//! on the thread that made it, for MuJoCo's renderer.

use std::ffi::CStr;
use std::fmt;
use std::marker::PhantomData;

use super::egl::{
    egl, Egl, EglContext, EglPlatform, EGL_FALSE, EGL_NONE, EGL_OPENGL_API, GL_EXTENSIONS,
    GL_MAX_RENDERBUFFER_SIZE, GL_MAX_TEXTURE_SIZE, GL_MAX_VIEWPORT_DIMS, GL_NUM_EXTENSIONS,
    GL_RENDERER, GL_VENDOR, GL_VERSION,
};
use super::error::RenderError;

/// What OpenGL a [`GlContext`] is: the driver's own strings.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GlInfo {
    /// `GL_VENDOR`, e.g. `Mesa/X.org`.
    pub vendor: String,
    /// `GL_RENDERER`, e.g. `llvmpipe (LLVM 15.0.6, 256 bits)`.
    pub renderer: String,
    /// `GL_VERSION`, e.g. `4.5 (Compatibility Profile) Mesa 22.3.6`.
    pub version: String,
    /// Where the display came from.
    pub platform: EglPlatform,
}

impl fmt::Display for GlInfo {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}, OpenGL {}, {}",
            self.renderer, self.version, self.platform
        )
    }
}

/// The driver's limits that decide whether MuJoCo's offscreen buffers can be made (MuJoCo ends
/// the process, through its error hook, when they cannot: so they are checked first).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct GlLimits {
    /// `GL_MAX_RENDERBUFFER_SIZE`, pixels.
    pub(super) renderbuffer: i32,
    /// `GL_MAX_TEXTURE_SIZE`, pixels (the shadow map is a texture).
    pub(super) texture: i32,
    /// `GL_MAX_VIEWPORT_DIMS`, pixels.
    pub(super) viewport: [i32; 2],
}

/// An OpenGL context made from EGL with no window and no display server, current on the thread
/// that made it. Owns the EGL context and destroys it on drop.
///
/// Neither `Send` nor `Sync`: an EGL context is current on one thread at a time, and the OpenGL
/// calls MuJoCo makes go to the context current on the calling thread. Make one per thread that
/// renders.
pub struct GlContext {
    egl: &'static Egl,
    context: EglContext,
    info: GlInfo,
    limits: GlLimits,
    /// Not Send, not Sync (see the type's docs).
    _one_thread: PhantomData<*mut ()>,
}

impl fmt::Debug for GlContext {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("GlContext")
            .field("info", &self.info)
            .field("limits", &self.limits)
            .finish_non_exhaustive()
    }
}

impl GlContext {
    /// Makes a compatibility-profile OpenGL context on the process's headless EGL display (made
    /// on the first call; see the module docs) and makes it current on this thread.
    ///
    /// # Errors
    /// [`RenderError::EglUnavailable`] when libEGL cannot be loaded or gives no headless display
    /// (the message names what is missing); [`RenderError::Egl`] when EGL refuses the context;
    /// [`RenderError::GlUnsupported`] when the context lacks what MuJoCo's renderer needs.
    pub fn new() -> Result<GlContext, RenderError> {
        let egl = egl()?;
        // SAFETY: eglBindAPI sets this thread's client API; EGL_OPENGL_API is a valid value.
        if unsafe { (egl.api.bind_api)(EGL_OPENGL_API) } == EGL_FALSE {
            return Err(egl.error("eglBindAPI(EGL_OPENGL_API)"));
        }
        let attributes = [EGL_NONE];
        // SAFETY: the display is initialised, the config is one of its own, there is no share
        // context, and the attribute list ends in EGL_NONE.
        let context = unsafe {
            (egl.api.create_context)(
                egl.display,
                egl.config,
                std::ptr::null_mut(),
                attributes.as_ptr(),
            )
        };
        if context.is_null() {
            return Err(egl.error("eglCreateContext"));
        }
        let mut made = GlContext {
            egl,
            context,
            info: GlInfo {
                vendor: String::new(),
                renderer: String::new(),
                version: String::new(),
                platform: egl.platform,
            },
            limits: GlLimits {
                renderbuffer: 0,
                texture: 0,
                viewport: [0, 0],
            },
            _one_thread: PhantomData,
        };
        // From here on `made` destroys the context if anything fails.
        made.make_current()?;
        made.info.vendor = made.gl_string(GL_VENDOR);
        made.info.renderer = made.gl_string(GL_RENDERER);
        made.info.version = made.gl_string(GL_VERSION);
        made.check_mujoco_requirements()?;
        made.limits = GlLimits {
            renderbuffer: made.gl_integers::<1>(GL_MAX_RENDERBUFFER_SIZE)[0],
            texture: made.gl_integers::<1>(GL_MAX_TEXTURE_SIZE)[0],
            viewport: made.gl_integers::<2>(GL_MAX_VIEWPORT_DIMS),
        };
        Ok(made)
    }

    /// Makes this context current on the calling thread (a no-op when it already is), so that
    /// OpenGL calls, MuJoCo's among them, go to it.
    ///
    /// # Errors
    /// [`RenderError::Egl`] when EGL refuses (the context is current on another thread, or lost).
    pub fn make_current(&self) -> Result<(), RenderError> {
        let egl = self.egl;
        // SAFETY: eglGetCurrentContext has no preconditions.
        if unsafe { (egl.api.get_current_context)() } == self.context {
            return Ok(());
        }
        // SAFETY: the display is initialised and the context is this display's, alive until drop;
        // no surfaces (EGL_KHR_surfaceless_context, which Mesa and NVIDIA offer).
        let ok = unsafe {
            (egl.api.make_current)(
                egl.display,
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                self.context,
            )
        };
        if ok == EGL_FALSE {
            return Err(egl.error("eglMakeCurrent"));
        }
        Ok(())
    }

    /// Makes no context current on the calling thread, so that OpenGL calls go nowhere (glvnd
    /// sends them to no-op functions).
    pub(super) fn release_current(&self) {
        let egl = self.egl;
        // SAFETY: releasing (no surfaces, no context) is valid on an initialised display at any
        // time; a failure leaves the thread as it was, which the caller tolerates.
        unsafe {
            (egl.api.make_current)(
                egl.display,
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                std::ptr::null_mut(),
            )
        };
    }

    /// The driver's vendor, renderer and version strings, and the EGL platform.
    pub fn info(&self) -> &GlInfo {
        &self.info
    }

    pub(super) fn limits(&self) -> GlLimits {
        self.limits
    }

    /// `glGetString(name)`, or empty if the driver returns null. The context must be current.
    fn gl_string(&self, name: u32) -> String {
        // SAFETY: the context is current on this thread (callers make it so); glGetString
        // returns null or a static NUL-terminated string.
        let p = unsafe { (self.egl.api.gl_get_string)(name) };
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: non-null and NUL-terminated, owned by the driver.
            unsafe { CStr::from_ptr(p.cast()) }
                .to_string_lossy()
                .into_owned()
        }
    }

    /// `glGetIntegerv(name)` for a parameter of `N` values. The context must be current.
    fn gl_integers<const N: usize>(&self, name: u32) -> [i32; N] {
        let mut values = [0; N];
        // SAFETY: the context is current; every name passed here has exactly N values.
        unsafe { (self.egl.api.gl_get_integerv)(name, values.as_mut_ptr()) };
        values
    }

    /// The GL extensions, through `glGetStringi` on OpenGL 3.0 and later and the one string
    /// before. The context must be current.
    fn gl_extensions(&self, major: u32) -> Vec<String> {
        if major < 3 {
            return self
                .gl_string(GL_EXTENSIONS)
                .split_ascii_whitespace()
                .map(str::to_string)
                .collect();
        }
        let n = self.gl_integers::<1>(GL_NUM_EXTENSIONS)[0].max(0) as u32;
        (0..n)
            .filter_map(|i| {
                // SAFETY: the context is current and i < GL_NUM_EXTENSIONS.
                let p = unsafe { (self.egl.api.gl_get_stringi)(GL_EXTENSIONS, i) };
                // SAFETY: non-null, NUL-terminated, owned by the driver.
                (!p.is_null()).then(|| {
                    unsafe { CStr::from_ptr(p.cast()) }
                        .to_string_lossy()
                        .into_owned()
                })
            })
            .collect()
    }

    /// What `mjr_makeContext` checks and answers with `mju_error` (which ends the process):
    /// OpenGL 1.5 or later with ARB_framebuffer_object and ARB_vertex_buffer_object, as its
    /// glad loader sees them (the extension names, not the core version).
    fn check_mujoco_requirements(&self) -> Result<(), RenderError> {
        let (major, minor) = parse_gl_version(&self.info.version);
        let extensions = self.gl_extensions(major);
        let mut missing: Vec<&str> = ["GL_ARB_framebuffer_object", "GL_ARB_vertex_buffer_object"]
            .into_iter()
            .filter(|name| !extensions.iter().any(|e| e == name))
            .collect();
        if (major, minor) < (1, 5) {
            missing.insert(0, "OpenGL 1.5");
        }
        if missing.is_empty() {
            Ok(())
        } else {
            Err(RenderError::GlUnsupported {
                info: self.info.to_string(),
                missing: missing.join(", "),
            })
        }
    }
}

/// The leading `major.minor` of a `GL_VERSION` string (`4.5 (Compatibility Profile) Mesa 22.3.6`),
/// or (0, 0).
fn parse_gl_version(version: &str) -> (u32, u32) {
    let mut parts = version
        .split(|c: char| !c.is_ascii_digit())
        .map(|p| p.parse::<u32>().ok());
    match (parts.next().flatten(), parts.next().flatten()) {
        (Some(major), Some(minor)) => (major, minor),
        _ => (0, 0),
    }
}

impl Drop for GlContext {
    fn drop(&mut self) {
        let egl = self.egl;
        // Released first, so that eglDestroyContext frees it now rather than when the thread next
        // changes contexts.
        // SAFETY: eglGetCurrentContext has no preconditions.
        if unsafe { (egl.api.get_current_context)() } == self.context {
            self.release_current();
        }
        // SAFETY: the context was made on this display by `new`, is owned by this value alone and
        // is destroyed once. A failure could not be reported from drop, and leaves nothing to undo.
        unsafe { (egl.api.destroy_context)(egl.display, self.context) };
        // With no context left current on this thread, its EGL state is freed now, while the
        // thread lives. Otherwise glvnd frees it as the thread ends, and if that is while the
        // process exits, libEGL's own destructor frees it too: a double free, seen as SIGSEGV
        // or SIGABRT after the work was done (about one `mj_ilc render` in 70 on a worker
        // thread). A later context on the thread starts afresh.
        // SAFETY: eglGetCurrentContext and eglReleaseThread have no preconditions; with no
        // context current, eglReleaseThread unbinds nothing another value relies on.
        unsafe {
            if (egl.api.get_current_context)().is_null() {
                (egl.api.release_thread)();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gl_versions_parse_from_the_driver_string() {
        assert_eq!(
            parse_gl_version("4.5 (Compatibility Profile) Mesa 22.3.6"),
            (4, 5)
        );
        assert_eq!(parse_gl_version("1.4 Mesa"), (1, 4));
        assert_eq!(parse_gl_version("3.3.0 NVIDIA 535.54"), (3, 3));
        assert_eq!(parse_gl_version(""), (0, 0));
        assert_eq!(parse_gl_version("OpenGL ES 3.2"), (0, 0));
    }
}
