//! A headless OpenGL context from EGL, for MuJoCo's renderer: no window, no X server, no display.
//!
//! `libEGL.so.1` is opened at run time (with `libloading`), not linked, so a machine without EGL
//! still runs every other part of the program; [`GlContext::new`] then says, in one line, what is
//! missing ([`RenderError::EglUnavailable`]).
//!
//! How the context is made, once per process for the display and once per [`GlContext`] for the
//! context:
//! - the display: Mesa's surfaceless platform (`eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA,
//!   EGL_DEFAULT_DISPLAY)`), else the first EGL device that initialises
//!   (`EGL_PLATFORM_DEVICE_EXT`, what NVIDIA's driver offers and MuJoCo's Python `egl` backend uses);
//!   neither reads `DISPLAY` or `EGL_PLATFORM`;
//! - a config with `EGL_PBUFFER_BIT` and `EGL_OPENGL_BIT`, RGBA 8 8 8 8, depth 24, stencil 8;
//! - `eglBindAPI(EGL_OPENGL_API)` and `eglCreateContext` with no attributes: a compatibility-profile
//!   context, which MuJoCo 2.2's renderer needs (it draws with fixed-function OpenGL);
//! - `eglMakeCurrent` with `EGL_NO_SURFACE`: MuJoCo renders into its own framebuffer object.
//!
//! The library and the display live until the process ends: MuJoCo's GL loader keeps function
//! pointers into the library after the first `mjr_makeContext`, and `eglTerminate` would destroy
//! the contexts of every other [`GlContext`] on the same display.
//!
//! How MuJoCo 2.2 finds the GL functions: its glad loader (`src/render/glad/glad.c`) takes
//! `eglGetProcAddress` from the global symbols or, failing that, from the first loaded shared
//! object whose name starts with `libGLX.so`, `libGL.so`, `libEGL.so` or `libOSMesa.so`
//! (`dl_iterate_phdr`). A `libEGL.so.1` opened here (`RTLD_LOCAL`) is found that way, so neither
//! libGL nor libOpenGL is needed. The pointers it gets are glvnd's dispatch stubs, which call into
//! whichever context is current on the calling thread.

use std::ffi::{c_char, c_void, CStr};
use std::fmt;
use std::sync::OnceLock;

use super::error::{egl_error_name, RenderError};

type EglDisplay = *mut c_void;
type EglConfig = *mut c_void;
pub(super) type EglContext = *mut c_void;
type EglSurface = *mut c_void;
type EglDevice = *mut c_void;
type EglInt = i32;
type EglEnum = u32;
type EglBoolean = u32;

pub(super) const EGL_NONE: EglInt = 0x3038;
const EGL_RED_SIZE: EglInt = 0x3024;
const EGL_GREEN_SIZE: EglInt = 0x3023;
const EGL_BLUE_SIZE: EglInt = 0x3022;
const EGL_ALPHA_SIZE: EglInt = 0x3021;
const EGL_DEPTH_SIZE: EglInt = 0x3025;
const EGL_STENCIL_SIZE: EglInt = 0x3026;
const EGL_SURFACE_TYPE: EglInt = 0x3033;
const EGL_PBUFFER_BIT: EglInt = 0x0001;
const EGL_RENDERABLE_TYPE: EglInt = 0x3040;
const EGL_OPENGL_BIT: EglInt = 0x0008;
pub(super) const EGL_OPENGL_API: EglEnum = 0x30A2;
const EGL_EXTENSIONS: EglInt = 0x3055;
const EGL_PLATFORM_SURFACELESS_MESA: EglEnum = 0x31DD;
const EGL_PLATFORM_DEVICE_EXT: EglEnum = 0x313F;
pub(super) const EGL_FALSE: EglBoolean = 0;

pub(super) const GL_VENDOR: u32 = 0x1F00;
pub(super) const GL_RENDERER: u32 = 0x1F01;
pub(super) const GL_VERSION: u32 = 0x1F02;
pub(super) const GL_EXTENSIONS: u32 = 0x1F03;
pub(super) const GL_NUM_EXTENSIONS: u32 = 0x821D;
pub(super) const GL_MAX_TEXTURE_SIZE: u32 = 0x0D33;
pub(super) const GL_MAX_VIEWPORT_DIMS: u32 = 0x0D3A;
pub(super) const GL_MAX_RENDERBUFFER_SIZE: u32 = 0x84E8;

/// The one library name glvnd and Mesa install (Debian's `libegl1`).
const LIBRARY: &str = "libEGL.so.1";

/// At most this many EGL devices are tried on the device platform.
const MAX_DEVICES: usize = 16;

/// Which EGL platform the display comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum EglPlatform {
    /// Mesa's surfaceless platform (`EGL_MESA_platform_surfaceless`): software rendering with
    /// llvmpipe where no GPU is reachable.
    Surfaceless,
    /// An EGL device (`EGL_EXT_platform_device`), e.g. a GPU under NVIDIA's driver.
    Device,
}

impl fmt::Display for EglPlatform {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            EglPlatform::Surfaceless => "EGL surfaceless platform",
            EglPlatform::Device => "EGL device platform",
        })
    }
}

type GetProcAddress = unsafe extern "C" fn(*const c_char) -> *mut c_void;
type GetError = unsafe extern "C" fn() -> EglInt;
type QueryString = unsafe extern "C" fn(EglDisplay, EglInt) -> *const c_char;
type GetPlatformDisplay = unsafe extern "C" fn(EglEnum, *mut c_void, *const EglInt) -> EglDisplay;
type QueryDevices = unsafe extern "C" fn(EglInt, *mut EglDevice, *mut EglInt) -> EglBoolean;
type Initialize = unsafe extern "C" fn(EglDisplay, *mut EglInt, *mut EglInt) -> EglBoolean;
type ChooseConfig = unsafe extern "C" fn(
    EglDisplay,
    *const EglInt,
    *mut EglConfig,
    EglInt,
    *mut EglInt,
) -> EglBoolean;
type BindApi = unsafe extern "C" fn(EglEnum) -> EglBoolean;
type CreateContext =
    unsafe extern "C" fn(EglDisplay, EglConfig, EglContext, *const EglInt) -> EglContext;
type DestroyContext = unsafe extern "C" fn(EglDisplay, EglContext) -> EglBoolean;
type MakeCurrent =
    unsafe extern "C" fn(EglDisplay, EglSurface, EglSurface, EglContext) -> EglBoolean;
type GetCurrentContext = unsafe extern "C" fn() -> EglContext;
type ReleaseThread = unsafe extern "C" fn() -> EglBoolean;
type GlGetString = unsafe extern "C" fn(u32) -> *const u8;
type GlGetStringi = unsafe extern "C" fn(u32, u32) -> *const u8;
type GlGetIntegerv = unsafe extern "C" fn(u32, *mut i32);

/// The EGL and GL functions used here, resolved from libEGL.
#[derive(Clone, Copy)]
pub(super) struct Api {
    pub(super) get_proc_address: GetProcAddress,
    pub(super) get_error: GetError,
    pub(super) query_string: QueryString,
    pub(super) initialize: Initialize,
    pub(super) choose_config: ChooseConfig,
    pub(super) bind_api: BindApi,
    pub(super) create_context: CreateContext,
    pub(super) destroy_context: DestroyContext,
    pub(super) make_current: MakeCurrent,
    pub(super) get_current_context: GetCurrentContext,
    pub(super) release_thread: ReleaseThread,
    pub(super) gl_get_string: GlGetString,
    pub(super) gl_get_stringi: GlGetStringi,
    pub(super) gl_get_integerv: GlGetIntegerv,
}

/// The EGL library and the headless display, made once per process.
pub(super) struct Egl {
    /// Kept open for the life of the process (see the module docs); never read again.
    _library: libloading::Library,
    pub(super) api: Api,
    pub(super) display: EglDisplay,
    pub(super) config: EglConfig,
    pub(super) platform: EglPlatform,
}

// SAFETY: EGL 1.4 and later are thread-safe (EGL 1.5 §3.2: every EGL function may be called from
// any thread), and an EGLDisplay or EGLConfig is a process-wide handle, not tied to the thread
// that made it; the function pointers are plain code addresses in a library that is never unloaded.
unsafe impl Send for Egl {}
// SAFETY: as for Send; `Egl` has no interior mutability of its own.
unsafe impl Sync for Egl {}

static EGL: OnceLock<Result<Egl, RenderError>> = OnceLock::new();

/// The process's EGL display, made on first use; the same error every time if it cannot be made
/// (nothing about the machine changes while the process runs).
pub(super) fn egl() -> Result<&'static Egl, RenderError> {
    EGL.get_or_init(Egl::load).as_ref().map_err(Clone::clone)
}

/// A [`RenderError::EglUnavailable`]; on one line, whatever the library's message was.
fn unavailable(reason: String) -> RenderError {
    RenderError::EglUnavailable {
        reason: reason.replace(['\n', '\r'], " "),
    }
}

/// Copies a function pointer out of the library.
///
/// # Safety
/// `T` must be the C signature of the symbol `name`.
unsafe fn symbol<T: Copy>(library: &libloading::Library, name: &str) -> Result<T, RenderError> {
    let c_name = format!("{name}\0");
    // SAFETY: the caller vouches for the type; the library outlives the copied pointer (it is
    // never unloaded).
    unsafe { library.get::<T>(c_name.as_bytes()) }
        .map(|s| *s)
        .map_err(|e| unavailable(format!("{LIBRARY} has no {name} ({e})")))
}

/// The function `name` through `eglGetProcAddress`: EGL extensions, and the GL functions (glvnd's
/// libEGL returns core GL functions too: `EGL_KHR_client_get_all_proc_addresses`).
///
/// # Safety
/// `T` must be the C signature of `name`.
unsafe fn proc_address<T: Copy>(get: GetProcAddress, name: &str) -> Option<T> {
    assert_eq!(
        std::mem::size_of::<T>(),
        std::mem::size_of::<*mut c_void>(),
        "a function pointer type"
    );
    let c_name = format!("{name}\0");
    // SAFETY: the name is NUL-terminated; eglGetProcAddress returns null or the function.
    let p = unsafe { get(c_name.as_ptr().cast()) };
    // SAFETY: non-null, a function of signature T (the caller vouches), and T is pointer-sized.
    (!p.is_null()).then(|| unsafe { std::mem::transmute_copy::<*mut c_void, T>(&p) })
}

/// Why one display could not be initialised, in a few words (one of the reasons
/// [`RenderError::EglUnavailable`] lists).
#[derive(Debug)]
struct NoDisplay(String);

impl fmt::Display for NoDisplay {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

fn has_extension(list: &str, name: &str) -> bool {
    list.split_ascii_whitespace().any(|e| e == name)
}

impl Api {
    /// Every function, or which one libEGL lacks.
    fn resolve(library: &libloading::Library) -> Result<Api, RenderError> {
        // SAFETY: each type is the function's signature in the EGL 1.5 headers (eglplatform.h:
        // EGLAPIENTRY is the C calling convention on Linux).
        let (get_proc_address, get_error, query_string, initialize, choose_config) = unsafe {
            (
                symbol::<GetProcAddress>(library, "eglGetProcAddress")?,
                symbol::<GetError>(library, "eglGetError")?,
                symbol::<QueryString>(library, "eglQueryString")?,
                symbol::<Initialize>(library, "eglInitialize")?,
                symbol::<ChooseConfig>(library, "eglChooseConfig")?,
            )
        };
        // SAFETY: as above.
        let (bind_api, create_context, destroy_context, make_current, get_current_context) = unsafe {
            (
                symbol::<BindApi>(library, "eglBindAPI")?,
                symbol::<CreateContext>(library, "eglCreateContext")?,
                symbol::<DestroyContext>(library, "eglDestroyContext")?,
                symbol::<MakeCurrent>(library, "eglMakeCurrent")?,
                symbol::<GetCurrentContext>(library, "eglGetCurrentContext")?,
            )
        };
        // SAFETY: as above (EGL 1.2).
        let release_thread = unsafe { symbol::<ReleaseThread>(library, "eglReleaseThread")? };
        // SAFETY: each type is the function's signature in the OpenGL headers (GLAPIENTRY is the
        // C calling convention on Linux).
        let gl = unsafe {
            (
                proc_address::<GlGetString>(get_proc_address, "glGetString"),
                proc_address::<GlGetStringi>(get_proc_address, "glGetStringi"),
                proc_address::<GlGetIntegerv>(get_proc_address, "glGetIntegerv"),
            )
        };
        let (Some(gl_get_string), Some(gl_get_stringi), Some(gl_get_integerv)) = gl else {
            return Err(unavailable(format!(
                "{LIBRARY} does not give the OpenGL functions glGetString, glGetStringi and \
                 glGetIntegerv"
            )));
        };
        Ok(Api {
            get_proc_address,
            get_error,
            query_string,
            initialize,
            choose_config,
            bind_api,
            create_context,
            destroy_context,
            make_current,
            get_current_context,
            release_thread,
            gl_get_string,
            gl_get_stringi,
            gl_get_integerv,
        })
    }

    /// The name of this thread's last EGL error.
    fn last_error(&self) -> String {
        // SAFETY: eglGetError has no preconditions; it reads this thread's last error.
        egl_error_name(unsafe { (self.get_error)() })
    }

    /// The space-separated client extensions (`eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS)`),
    /// or empty.
    fn client_extensions(&self) -> String {
        // SAFETY: EGL_NO_DISPLAY asks for the client extensions (EGL_EXT_client_extensions);
        // eglQueryString returns null (with an EGL error) or a static NUL-terminated string.
        let p = unsafe { (self.query_string)(std::ptr::null_mut(), EGL_EXTENSIONS) };
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: non-null, NUL-terminated, owned by the library.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    }

    /// Initialises a display `eglGetPlatformDisplayEXT` returned, or says why it cannot be.
    fn initialize(&self, display: EglDisplay) -> Result<(), NoDisplay> {
        if display.is_null() {
            return Err(NoDisplay(format!("no display ({})", self.last_error())));
        }
        let (mut major, mut minor) = (0, 0);
        // SAFETY: a display handle from eglGetPlatformDisplayEXT; the out-pointers are valid.
        if unsafe { (self.initialize)(display, &mut major, &mut minor) } == EGL_FALSE {
            return Err(NoDisplay(format!(
                "eglInitialize failed ({})",
                self.last_error()
            )));
        }
        Ok(())
    }

    /// The first headless display that initialises: Mesa's surfaceless platform, then each EGL
    /// device; or what each attempt answered.
    fn headless_display(&self) -> Result<(EglDisplay, EglPlatform), RenderError> {
        let client = self.client_extensions();
        let get_platform_display: Option<GetPlatformDisplay> =
            if has_extension(&client, "EGL_EXT_platform_base") {
                // SAFETY: the type is eglGetPlatformDisplayEXT's signature (EGL_EXT_platform_base).
                unsafe { proc_address(self.get_proc_address, "eglGetPlatformDisplayEXT") }
            } else {
                None
            };
        let Some(get_platform_display) = get_platform_display else {
            return Err(unavailable(format!(
                "{LIBRARY} offers no platform displays (EGL_EXT_platform_base), so no display \
                 without a window system"
            )));
        };

        let mut tried = Vec::new();
        if has_extension(&client, "EGL_MESA_platform_surfaceless") {
            // SAFETY: the surfaceless platform takes EGL_DEFAULT_DISPLAY (null) and no attributes.
            let display = unsafe {
                get_platform_display(
                    EGL_PLATFORM_SURFACELESS_MESA,
                    std::ptr::null_mut(),
                    std::ptr::null(),
                )
            };
            match self.initialize(display) {
                Ok(()) => return Ok((display, EglPlatform::Surfaceless)),
                Err(e) => tried.push(format!("surfaceless platform: {e}")),
            }
        } else {
            tried.push("surfaceless platform: not offered".to_string());
        }

        // SAFETY: the type is eglQueryDevicesEXT's signature (EGL_EXT_device_enumeration).
        let query_devices: Option<QueryDevices> =
            unsafe { proc_address(self.get_proc_address, "eglQueryDevicesEXT") };
        match query_devices {
            Some(query_devices) if has_extension(&client, "EGL_EXT_platform_device") => {
                let mut devices = [std::ptr::null_mut(); MAX_DEVICES];
                let mut n = 0;
                // SAFETY: `devices` holds MAX_DEVICES entries, the count passed.
                let ok =
                    unsafe { query_devices(MAX_DEVICES as EglInt, devices.as_mut_ptr(), &mut n) };
                let n = if ok == EGL_FALSE {
                    0
                } else {
                    n.clamp(0, MAX_DEVICES as EglInt) as usize
                };
                for (i, &device) in devices.iter().take(n).enumerate() {
                    // SAFETY: a device eglQueryDevicesEXT returned; no attributes.
                    let display = unsafe {
                        get_platform_display(EGL_PLATFORM_DEVICE_EXT, device, std::ptr::null())
                    };
                    match self.initialize(display) {
                        Ok(()) => return Ok((display, EglPlatform::Device)),
                        Err(e) => tried.push(format!("device {i}: {e}")),
                    }
                }
                if n == 0 {
                    tried.push("device platform: no EGL devices".to_string());
                }
            }
            _ => tried.push("device platform: not offered".to_string()),
        }
        Err(unavailable(format!(
            "{LIBRARY} gives no headless display ({})",
            tried.join("; ")
        )))
    }

    /// An OpenGL config with a pbuffer, RGBA 8, depth 24 and stencil 8 on `display`.
    fn config(&self, display: EglDisplay, platform: EglPlatform) -> Result<EglConfig, RenderError> {
        let attributes = [
            EGL_SURFACE_TYPE,
            EGL_PBUFFER_BIT,
            EGL_RENDERABLE_TYPE,
            EGL_OPENGL_BIT,
            EGL_RED_SIZE,
            8,
            EGL_GREEN_SIZE,
            8,
            EGL_BLUE_SIZE,
            8,
            EGL_ALPHA_SIZE,
            8,
            EGL_DEPTH_SIZE,
            24,
            EGL_STENCIL_SIZE,
            8,
            EGL_NONE,
        ];
        let mut config = std::ptr::null_mut();
        let mut n = 0;
        // SAFETY: the display is initialised, the attribute list ends in EGL_NONE, and `config`
        // has room for the one config asked for.
        let ok =
            unsafe { (self.choose_config)(display, attributes.as_ptr(), &mut config, 1, &mut n) };
        if ok == EGL_FALSE || n < 1 {
            return Err(unavailable(format!(
                "the {platform} has no OpenGL config with a pbuffer, RGBA8, depth 24 and \
                 stencil 8 ({})",
                self.last_error()
            )));
        }
        Ok(config)
    }
}

impl Egl {
    fn load() -> Result<Egl, RenderError> {
        // SAFETY: loading libEGL runs its initialisers, which have no preconditions; the library
        // stays loaded for the rest of the process.
        let library = unsafe { libloading::Library::new(LIBRARY) }
            .map_err(|e| unavailable(format!("{LIBRARY} cannot be loaded ({e})")))?;
        let api = Api::resolve(&library)?;
        let (display, platform) = api.headless_display()?;
        let config = api.config(display, platform)?;
        Ok(Egl {
            _library: library,
            api,
            display,
            config,
            platform,
        })
    }

    pub(super) fn error(&self, call: &'static str) -> RenderError {
        RenderError::Egl {
            call,
            // SAFETY: eglGetError has no preconditions; it reads this thread's last error.
            code: unsafe { (self.api.get_error)() },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::has_extension;

    #[test]
    fn extension_lists_match_whole_names() {
        let list = "EGL_EXT_platform_base EGL_MESA_platform_surfaceless";
        assert!(has_extension(list, "EGL_EXT_platform_base"));
        assert!(!has_extension(list, "EGL_EXT_platform"));
    }
}
