//! The owned `mjModel`.

use std::ffi::{c_char, c_int, CStr, CString};
use std::path::{Path, PathBuf};
use std::ptr::NonNull;

use super::{ffi, install_handlers, versions, MujocoError};

pub use super::mjcf_limits::MAX_MODEL_BYTES;

/// Size of the buffer MuJoCo writes load errors and warnings into. MuJoCo's messages include the
/// element, file and line; 1000 bytes holds them without truncation.
const ERROR_BUFFER_LEN: usize = 1000;

/// A compiled MuJoCo model. Owns its `mjModel` and frees it on drop.
#[derive(Debug)]
pub struct Model {
    ptr: NonNull<ffi::mjModel>,
    load_warning: Option<String>,
}

// SAFETY: `Model` exclusively owns its `mjModel`; nothing else holds the pointer, so moving it to
// another thread is sound.
unsafe impl Send for Model {}
// SAFETY: every `&self` method only reads the `mjModel`, and MuJoCo itself only reads a model during
// `mj_step`/`mj_forward` (it takes `const mjModel*`), so shared access from several threads is sound.
// The one writer, `set_timestep`, takes `&mut self`.
unsafe impl Sync for Model {}

/// The kind of a joint (`mjtJoint`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Six-dof free joint.
    Free,
    /// Three-dof ball joint.
    Ball,
    /// One-dof prismatic joint.
    Slide,
    /// One-dof revolute joint.
    Hinge,
}

/// What the controller needs to know about one actuator to decide whether it is a plain torque motor.
#[derive(Debug, Clone, PartialEq)]
pub struct ActuatorInfo {
    /// Actuator name, or `actuator N` if unnamed.
    pub name: String,
    /// Transmission is a joint (`mjTRN_JOINT`).
    pub joint_transmission: bool,
    /// Index of the driven joint (meaningful when `joint_transmission`).
    pub joint: i32,
    /// What the actuator acts on.
    pub transmission: Transmission,
    /// No activation dynamics (`mjDYN_NONE`).
    pub no_dynamics: bool,
    /// Fixed gain (`mjGAIN_FIXED`), with this gain.
    pub fixed_gain: Option<f64>,
    /// No bias term (`mjBIAS_NONE`).
    pub no_bias: bool,
    /// A position servo (MJCF `<position>`): fixed gain kp > 0 and the affine bias
    /// −kp·length − kv·velocity, so its control is the position (times gear) it drives to.
    pub position_servo: bool,
    /// The gain and bias parameters are all zero: the actuator applies no force.
    pub inert: bool,
    /// First gear component (the torque scale for a joint transmission).
    pub gear: f64,
    /// The range the control is clamped to (`ctrllimited`, `ctrlrange`), if any.
    pub ctrl_range: Option<[f64; 2]>,
    /// The range the actuator force is clamped to (`forcelimited`, `forcerange`), if any.
    pub force_range: Option<[f64; 2]>,
}

/// What an actuator acts on (`actuator_trntype` with `actuator_trnid[0]`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Transmission {
    /// A joint (`mjTRN_JOINT`), by joint id.
    Joint(usize),
    /// A joint in its parent's frame (`mjTRN_JOINTINPARENT`), by joint id.
    JointInParent(usize),
    /// A tendon, by tendon id.
    Tendon(usize),
    /// A site (`mjTRN_SITE`), by site id.
    Site(usize),
    /// A slider-crank, by the id of its crank site.
    SliderCrank(usize),
    /// A body (`mjTRN_BODY`, adhesion), by body id.
    Body(usize),
    /// A kind this program does not know, or an id MuJoCo left negative.
    Other,
}

impl Transmission {
    pub(super) fn of(kind: i32, id: i32) -> Transmission {
        let Ok(id) = usize::try_from(id) else {
            return Transmission::Other;
        };
        match kind as u32 {
            ffi::mjtTrn__mjTRN_JOINT => Transmission::Joint(id),
            ffi::mjtTrn__mjTRN_JOINTINPARENT => Transmission::JointInParent(id),
            ffi::mjtTrn__mjTRN_TENDON => Transmission::Tendon(id),
            ffi::mjtTrn__mjTRN_SITE => Transmission::Site(id),
            ffi::mjtTrn__mjTRN_SLIDERCRANK => Transmission::SliderCrank(id),
            ffi::mjtTrn__mjTRN_BODY => Transmission::Body(id),
            _ => Transmission::Other,
        }
    }
}

/// A named configuration of the model (`<keyframe><key>`).
#[derive(Debug, Clone, PartialEq)]
pub struct Keyframe {
    /// Its name, or `key N` if unnamed.
    pub name: String,
    /// Its simulation time, s.
    pub time: f64,
    /// Its generalised positions (`nq`).
    pub qpos: Vec<f64>,
    /// Its generalised velocities (`nv`).
    pub qvel: Vec<f64>,
}

impl Model {
    /// Loads and compiles an MJCF (or URDF) file.
    ///
    /// Text that MuJoCo leaves in its error buffer on success is a compiler warning, returned by
    /// [`Model::load_warning`].
    ///
    /// # Errors
    /// The file cannot be read, its path holds a NUL byte, MuJoCo's compiler rejects it, or the
    /// library's version is not the header's.
    pub fn from_xml_file(path: &Path) -> Result<Self, MujocoError> {
        // Checked here, not left to MuJoCo, which reports an unreadable file (no permission) as
        // not found and would compile a huge one for minutes.
        if let Err(source) = std::fs::metadata(path).and_then(|m| {
            if !m.is_file() {
                Err(std::io::Error::other(format!(
                    "{}, not a regular file",
                    crate::files::kind_of(m.file_type())
                )))
            } else if m.len() > MAX_MODEL_BYTES {
                Err(std::io::Error::other(format!(
                    "{} MiB, larger than the {} MiB a model file may be (MuJoCo's compile time \
                     grows fast with size: about 4 s at 4 MB)",
                    m.len() >> 20,
                    MAX_MODEL_BYTES >> 20
                )))
            } else {
                std::fs::File::open(path).map(drop)
            }
        }) {
            return Err(MujocoError::Unreadable {
                path: path.to_path_buf(),
                source,
            });
        }
        super::mjcf_limits::check_file(path).map_err(|r| MujocoError::Refused {
            path: path.to_path_buf(),
            file: r.file,
            what: r.what,
        })?;
        let c_path = CString::new(path.as_os_str().as_encoded_bytes()).map_err(|_| {
            MujocoError::BadPath {
                path: path.to_path_buf(),
            }
        })?;
        Self::load(path, &c_path, None)
    }

    /// Compiles an MJCF document held in memory, through MuJoCo's virtual file system. `name` is the
    /// file name reported in messages (and must end in `.xml`).
    ///
    /// # Errors
    /// The name holds a NUL byte, the document is too large for MuJoCo's virtual file system, MuJoCo's
    /// compiler rejects it, or the library's version is not the header's.
    pub fn from_xml_str(name: &str, xml: &str) -> Result<Self, MujocoError> {
        let path = PathBuf::from(name);
        let c_name = CString::new(name).map_err(|_| MujocoError::BadPath { path: path.clone() })?;
        super::mjcf_limits::check_text(&path, xml).map_err(|r| MujocoError::Refused {
            path: path.clone(),
            file: r.file,
            what: r.what,
        })?;
        // mjVFS (2.2) holds 2000 file names of 1000 bytes: about 2 MB, too large for the stack.
        let mut vfs: Box<ffi::mjVFS> = {
            let raw = Box::<ffi::mjVFS>::new_zeroed();
            // SAFETY: mjVFS is a plain C struct of integers, byte arrays and pointers, for which all
            // zero bytes is a valid value; mj_defaultVFS below sets it to the documented empty state.
            unsafe { raw.assume_init() }
        };
        // SAFETY: `vfs` points to a valid, writable mjVFS.
        unsafe { ffi::mj_defaultVFS(vfs.as_mut()) };
        // SAFETY: `vfs` was initialised by mj_defaultVFS just above.
        if let Err(rc) = unsafe { super::api::add_file(vfs.as_mut(), &c_name, xml.as_bytes()) } {
            // SAFETY: frees what MuJoCo allocated for the virtual file system.
            unsafe { ffi::mj_deleteVFS(vfs.as_mut()) };
            return Err(MujocoError::Compile {
                path,
                message: format!("virtual file system refused the file (code {rc})"),
            });
        }
        let result = Self::load(&path, &c_name, Some(vfs.as_ref()));
        // SAFETY: frees the buffers MuJoCo allocated for the virtual files; the compiled model does
        // not refer to them.
        unsafe { ffi::mj_deleteVFS(vfs.as_mut()) };
        result
    }

    fn load(path: &Path, c_path: &CStr, vfs: Option<&ffi::mjVFS>) -> Result<Self, MujocoError> {
        install_handlers();
        let (library, header) = versions();
        if library != header {
            return Err(MujocoError::VersionMismatch { library, header });
        }
        let mut buf = [0 as c_char; ERROR_BUFFER_LEN];
        let vfs_ptr = vfs.map_or(std::ptr::null(), |v| v as *const ffi::mjVFS);
        // SAFETY: `c_path` is NUL-terminated, `vfs_ptr` is null or a valid mjVFS that outlives the
        // call, and `buf` is writable for the length passed.
        let raw = unsafe {
            ffi::mj_loadXML(
                c_path.as_ptr(),
                vfs_ptr,
                buf.as_mut_ptr(),
                ERROR_BUFFER_LEN as c_int,
            )
        };
        // SAFETY: MuJoCo NUL-terminates what it writes; the buffer was zeroed, so it is terminated
        // even if MuJoCo wrote nothing.
        let message = unsafe { CStr::from_ptr(buf.as_ptr()) }
            .to_string_lossy()
            .trim()
            .to_string();
        match NonNull::new(raw) {
            None => Err(MujocoError::Compile {
                path: path.to_path_buf(),
                message: if message.is_empty() {
                    "no message from MuJoCo".into()
                } else {
                    format!(
                        "{}{}",
                        message.replace('\n', " "),
                        newer_mujoco_hint(&message)
                    )
                },
            }),
            Some(ptr) => {
                let model = Model {
                    ptr,
                    load_warning: (!message.is_empty()).then_some(message),
                };
                match super::api::unsupported(model.raw()) {
                    None => Ok(model),
                    Some(message) => Err(MujocoError::Compile {
                        path: path.to_path_buf(),
                        message,
                    }),
                }
            }
        }
    }

    /// The `mjModel`, writable: only for the edits of this module's files.
    pub(super) fn raw_mut(&mut self) -> &mut ffi::mjModel {
        // SAFETY: `ptr` is a valid mjModel owned by `self`; `&mut self` makes the access exclusive.
        unsafe { self.ptr.as_mut() }
    }

    pub(super) fn raw(&self) -> &ffi::mjModel {
        // SAFETY: `ptr` is a valid mjModel for the lifetime of `self`.
        unsafe { self.ptr.as_ref() }
    }

    pub(super) fn as_ptr(&self) -> *const ffi::mjModel {
        self.ptr.as_ptr()
    }

    /// A compiler warning MuJoCo reported while loading, if any.
    pub fn load_warning(&self) -> Option<&str> {
        self.load_warning.as_deref()
    }

    /// Number of generalised coordinates (`nq`).
    pub fn nq(&self) -> usize {
        self.raw().nq as usize
    }

    /// Number of degrees of freedom (`nv`).
    pub fn nv(&self) -> usize {
        self.raw().nv as usize
    }

    /// Number of actuators (`nu`).
    pub fn nu(&self) -> usize {
        self.raw().nu as usize
    }

    /// Integration step, s.
    pub fn timestep(&self) -> f64 {
        self.raw().opt.timestep
    }

    /// An independent copy of this model (`mj_copyModel`).
    ///
    /// # Errors
    /// MuJoCo could not allocate the copy.
    pub(super) fn copy(&self) -> Result<Model, MujocoError> {
        // SAFETY: `self.ptr` is a valid model; with a null destination mj_copyModel allocates a
        // new model and deep-copies every array into it, returning null only if allocation fails
        // (or raising an error, which comes back as one).
        let copy = unsafe { super::hooks::copy_model(self.ptr.as_ptr()) }?;
        let ptr = NonNull::new(copy).ok_or(MujocoError::OutOfMemory {
            what: "a copy of the model",
        })?;
        Ok(Model {
            ptr,
            load_warning: self.load_warning.clone(),
        })
    }

    /// A copy of this model whose actuators clamp neither control nor force (`ctrllimited` and
    /// `forcelimited` cleared): the same arm without its motors' torque limits.
    ///
    /// # Errors
    /// MuJoCo could not allocate the copy.
    pub fn without_actuator_limits(&self) -> Result<Model, MujocoError> {
        let mut copy = self.copy()?;
        // SAFETY: the copy is owned here alone; its actuator_ctrllimited and actuator_forcelimited
        // arrays hold nu bytes each (empty slices when nu is 0).
        unsafe {
            let m = copy.ptr.as_mut();
            let nu = m.nu as usize;
            super::raw_slice_mut(m.actuator_ctrllimited, nu).fill(Default::default());
            super::raw_slice_mut(m.actuator_forcelimited, nu).fill(Default::default());
            super::api::clear_joint_force_limits(m);
        }
        Ok(copy)
    }

    /// The size of MuJoCo's offscreen framebuffer, pixels: `<visual><global offwidth offheight>`
    /// (640 × 480 unless the model says otherwise).
    pub fn offscreen_size(&self) -> (u32, u32) {
        let g = &self.raw().vis.global;
        (g.offwidth.max(0) as u32, g.offheight.max(0) as u32)
    }

    #[cfg(feature = "render")]
    /// A copy of this model whose offscreen framebuffer is `width` × `height` pixels with
    /// `samples` multisamples, and whose shadow map is `shadow_size` pixels square: in MuJoCo 2.2
    /// `mjr_makeContext` reads these from the model, and nothing changes them later.
    pub(super) fn with_render_buffers(
        &self,
        width: u32,
        height: u32,
        samples: u32,
        shadow_size: u32,
    ) -> Result<Model, MujocoError> {
        let mut copy = self.copy()?;
        // SAFETY: the copy is owned here alone. The numbers fit in c_int: the caller checked the
        // sizes against the OpenGL limits, which are c_int, and the samples are clamped.
        unsafe {
            let vis = &mut copy.ptr.as_mut().vis;
            vis.global.offwidth = width as c_int;
            vis.global.offheight = height as c_int;
            vis.quality.offsamples = samples.min(c_int::MAX as u32) as c_int;
            vis.quality.shadowsize = shadow_size as c_int;
        }
        Ok(copy)
    }

    /// Each joint's range (`jnt_limited`, `jnt_range`), in joint order, if it is limited: rad for a
    /// hinge, m for a slide.
    pub fn joint_ranges(&self) -> Vec<Option<[f64; 2]>> {
        let m = self.raw();
        let n = m.njnt as usize;
        // SAFETY: jnt_limited has njnt entries, jnt_range 2 njnt.
        let (limited, range) = unsafe {
            (
                super::raw_slice(m.jnt_limited, n),
                super::raw_slice(m.jnt_range, 2 * n),
            )
        };
        (0..n)
            .map(|j| super::api::is_set(limited[j]).then(|| [range[2 * j], range[2 * j + 1]]))
            .collect()
    }

    pub(crate) fn set_timestep(&mut self, dt: f64) {
        // SAFETY: `&mut self` gives exclusive access to the mjModel.
        unsafe { self.ptr.as_mut().opt.timestep = dt };
    }

    /// `true` when the model integrates with 4th-order Runge-Kutta.
    pub fn uses_rk4(&self) -> bool {
        self.raw().opt.integrator == ffi::mjtIntegrator__mjINT_RK4 as i32
    }

    /// Gravity vector, m/s².
    pub fn gravity(&self) -> [f64; 3] {
        self.raw().opt.gravity
    }

    /// The kind of every joint, in model order.
    pub fn joint_kinds(&self) -> Vec<JointKind> {
        let m = self.raw();
        // SAFETY: jnt_type has njnt entries.
        let types = unsafe { super::raw_slice(m.jnt_type, m.njnt as usize) };
        types
            .iter()
            .map(|&t| match t as u32 {
                ffi::mjtJoint__mjJNT_FREE => JointKind::Free,
                ffi::mjtJoint__mjJNT_BALL => JointKind::Ball,
                ffi::mjtJoint__mjJNT_SLIDE => JointKind::Slide,
                _ => JointKind::Hinge,
            })
            .collect()
    }

    /// Index of the first degree of freedom of every joint (`jnt_dofadr`).
    pub(crate) fn joint_dof_addresses(&self) -> Vec<usize> {
        let m = self.raw();
        // SAFETY: jnt_dofadr has njnt entries.
        unsafe { super::raw_slice(m.jnt_dofadr, m.njnt as usize) }
            .iter()
            .map(|&a| a as usize)
            .collect()
    }

    /// Description of every actuator, in model order.
    pub fn actuators(&self) -> Vec<ActuatorInfo> {
        let m = self.raw();
        let nu = m.nu as usize;
        // SAFETY: each actuator_* array has nu rows of the documented width (trnid 2, gear 6,
        // gainprm mjNGAIN).
        unsafe {
            let trntype = super::raw_slice(m.actuator_trntype, nu);
            let dyntype = super::raw_slice(m.actuator_dyntype, nu);
            let gaintype = super::raw_slice(m.actuator_gaintype, nu);
            let biastype = super::raw_slice(m.actuator_biastype, nu);
            let trnid = super::raw_slice(m.actuator_trnid, 2 * nu);
            let gear = super::raw_slice(m.actuator_gear, 6 * nu);
            let ngain = ffi::mjNGAIN as usize;
            let gainprm = super::raw_slice(m.actuator_gainprm, ngain * nu);
            let nbias = ffi::mjNBIAS as usize;
            let biasprm = super::raw_slice(m.actuator_biasprm, nbias * nu);
            let ctrllimited = super::raw_slice(m.actuator_ctrllimited, nu);
            let forcelimited = super::raw_slice(m.actuator_forcelimited, nu);
            let ctrlrange = super::raw_slice(m.actuator_ctrlrange, 2 * nu);
            let forcerange = super::raw_slice(m.actuator_forcerange, 2 * nu);
            let range = |on: bool, r: &[f64], i: usize| on.then(|| [r[2 * i], r[2 * i + 1]]);
            let on = |flags: &[super::api::Flag], i: usize| super::api::is_set(flags[i]);
            (0..nu)
                .map(|i| ActuatorInfo {
                    name: self
                        .name(ffi::mjtObj__mjOBJ_ACTUATOR, i)
                        .unwrap_or_else(|| format!("actuator {i}")),
                    joint_transmission: trntype[i] as u32 == ffi::mjtTrn__mjTRN_JOINT,
                    joint: trnid[2 * i],
                    transmission: Transmission::of(trntype[i], trnid[2 * i]),
                    no_dynamics: dyntype[i] as u32 == ffi::mjtDyn__mjDYN_NONE,
                    fixed_gain: (gaintype[i] as u32 == ffi::mjtGain__mjGAIN_FIXED)
                        .then_some(gainprm[ngain * i]),
                    no_bias: biastype[i] as u32 == ffi::mjtBias__mjBIAS_NONE,
                    position_servo: gaintype[i] as u32 == ffi::mjtGain__mjGAIN_FIXED
                        && biastype[i] as u32 == ffi::mjtBias__mjBIAS_AFFINE
                        && gainprm[ngain * i] > 0.0
                        && biasprm[nbias * i] == 0.0
                        && biasprm[nbias * i + 1] == -gainprm[ngain * i],
                    inert: gainprm[ngain * i..ngain * (i + 1)]
                        .iter()
                        .chain(&biasprm[nbias * i..nbias * (i + 1)])
                        .all(|&p| p == 0.0),
                    gear: gear[6 * i],
                    ctrl_range: range(on(ctrllimited, i), ctrlrange, i),
                    force_range: range(on(forcelimited, i), forcerange, i),
                })
                .collect()
        }
    }

    /// Every joint's name, in joint order (`joint N` for an unnamed one).
    pub fn joint_names(&self) -> Vec<String> {
        (0..self.raw().njnt as usize)
            .map(|j| {
                self.name(ffi::mjtObj__mjOBJ_JOINT, j)
                    .unwrap_or_else(|| format!("joint {j}"))
            })
            .collect()
    }

    /// The model's keyframes (`<keyframe><key>`), in order: name (`key N` for an unnamed one),
    /// time, qpos and qvel.
    pub fn keyframes(&self) -> Vec<Keyframe> {
        let m = self.raw();
        let (nkey, nq, nv) = (m.nkey as usize, m.nq as usize, m.nv as usize);
        // SAFETY: key_time has nkey entries, key_qpos nkey rows of nq, key_qvel nkey rows of nv.
        let (time, qpos, qvel) = unsafe {
            (
                super::raw_slice(m.key_time, nkey),
                super::raw_slice(m.key_qpos, nkey * nq),
                super::raw_slice(m.key_qvel, nkey * nv),
            )
        };
        (0..nkey)
            .map(|k| Keyframe {
                name: self
                    .name(ffi::mjtObj__mjOBJ_KEY, k)
                    .unwrap_or_else(|| format!("key {k}")),
                time: time[k],
                qpos: qpos[k * nq..(k + 1) * nq].to_vec(),
                qvel: qvel[k * nv..(k + 1) * nv].to_vec(),
            })
            .collect()
    }

    pub(super) fn name(&self, kind: ffi::mjtObj, id: usize) -> Option<String> {
        // SAFETY: mj_id2name returns null or a NUL-terminated name stored in the model.
        let p = unsafe { ffi::mj_id2name(self.as_ptr(), kind as c_int, id as c_int) };
        if p.is_null() {
            return None;
        }
        // SAFETY: non-null, NUL-terminated, lives as long as the model.
        let s = unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
        (!s.is_empty()).then_some(s)
    }

    /// Number of bodies (`nbody`), the world body 0 included.
    pub(crate) fn nbody(&self) -> usize {
        self.raw().nbody as usize
    }

    /// Number of tendons (`ntendon`).
    pub(crate) fn ntendon(&self) -> usize {
        self.raw().ntendon as usize
    }

    /// Number of equality constraints (`neq`).
    pub(crate) fn neq(&self) -> usize {
        self.raw().neq as usize
    }

    /// `true` when gravity is disabled (`mjDSBL_GRAVITY` in `opt.disableflags`).
    pub(crate) fn gravity_disabled(&self) -> bool {
        self.raw().opt.disableflags & ffi::mjtDisableBit__mjDSBL_GRAVITY as i32 != 0
    }

    /// `true` when joint damping is disabled (`mjDSBL_PASSIVE` in MuJoCo 2.2, `mjDSBL_DAMPER`
    /// since).
    pub(crate) fn passive_disabled(&self) -> bool {
        super::api::damping_disabled(self.raw())
    }

    /// Each joint's `actuatorfrcrange`, if limited (MuJoCo 3 and later; `None` on 2.2).
    pub fn joint_actuator_force_ranges(&self) -> Vec<Option<[f64; 2]>> {
        super::api::joint_actuator_force_ranges(self.raw())
    }

    /// The name of body `id`, if it has one.
    pub(crate) fn body_name(&self, id: usize) -> Option<String> {
        self.name(ffi::mjtObj__mjOBJ_BODY, id)
    }

    /// Parent of every body (`body_parentid`); the world body 0 is its own parent.
    pub(crate) fn body_parent_ids(&self) -> Vec<usize> {
        let m = self.raw();
        // SAFETY: body_parentid has nbody entries.
        unsafe { super::raw_slice(m.body_parentid, m.nbody as usize) }
            .iter()
            .map(|&p| p as usize)
            .collect()
    }

    /// Every body's frame origin in its parent's frame at qpos0, m (`body_pos`).
    pub(crate) fn body_positions(&self) -> Vec<[f64; 3]> {
        let m = self.raw();
        // SAFETY: body_pos has nbody rows of 3.
        unsafe { rows(m.body_pos, m.nbody as usize) }
    }

    /// Every body's orientation relative to its parent at qpos0, unit quaternion w, x, y, z
    /// (`body_quat`).
    pub(crate) fn body_quats(&self) -> Vec<[f64; 4]> {
        let m = self.raw();
        // SAFETY: body_quat has nbody rows of 4.
        unsafe { rows(m.body_quat, m.nbody as usize) }
    }

    /// Every body's centre of mass in its own frame, m (`body_ipos`).
    pub(crate) fn body_inertial_positions(&self) -> Vec<[f64; 3]> {
        let m = self.raw();
        // SAFETY: body_ipos has nbody rows of 3.
        unsafe { rows(m.body_ipos, m.nbody as usize) }
    }

    /// Every body's principal-axes frame relative to its own frame, unit quaternion w, x, y, z
    /// (`body_iquat`).
    pub(crate) fn body_inertial_quats(&self) -> Vec<[f64; 4]> {
        let m = self.raw();
        // SAFETY: body_iquat has nbody rows of 4.
        unsafe { rows(m.body_iquat, m.nbody as usize) }
    }

    /// Every body's mass, kg (`body_mass`).
    pub(crate) fn body_masses(&self) -> Vec<f64> {
        let m = self.raw();
        // SAFETY: body_mass has nbody entries.
        unsafe { super::raw_slice(m.body_mass, m.nbody as usize) }.to_vec()
    }

    /// Every body's principal moments of inertia about its centre of mass, in the
    /// [`Model::body_inertial_quats`] frame, kg·m² (`body_inertia`).
    pub(crate) fn body_principal_inertias(&self) -> Vec<[f64; 3]> {
        let m = self.raw();
        // SAFETY: body_inertia has nbody rows of 3.
        unsafe { rows(m.body_inertia, m.nbody as usize) }
    }

    /// The body every joint belongs to (`jnt_bodyid`).
    pub(crate) fn joint_body_ids(&self) -> Vec<usize> {
        let m = self.raw();
        // SAFETY: jnt_bodyid has njnt entries.
        unsafe { super::raw_slice(m.jnt_bodyid, m.njnt as usize) }
            .iter()
            .map(|&b| b as usize)
            .collect()
    }

    /// Every joint's anchor in its body's frame, m (`jnt_pos`).
    pub(crate) fn joint_positions(&self) -> Vec<[f64; 3]> {
        let m = self.raw();
        // SAFETY: jnt_pos has njnt rows of 3.
        unsafe { rows(m.jnt_pos, m.njnt as usize) }
    }

    /// Every joint's unit axis in its body's frame (`jnt_axis`).
    pub(crate) fn joint_axes(&self) -> Vec<[f64; 3]> {
        let m = self.raw();
        // SAFETY: jnt_axis has njnt rows of 3.
        unsafe { rows(m.jnt_axis, m.njnt as usize) }
    }

    /// Every degree of freedom's armature, kg·m² or kg (`dof_armature`).
    pub(crate) fn dof_armature(&self) -> Vec<f64> {
        let m = self.raw();
        // SAFETY: dof_armature has nv entries.
        unsafe { super::raw_slice(m.dof_armature, m.nv as usize) }.to_vec()
    }

    /// Every degree of freedom's viscous damping, N·m·s/rad or N·s/m (`dof_damping`).
    pub(crate) fn dof_damping(&self) -> Vec<f64> {
        let m = self.raw();
        // SAFETY: dof_damping has nv entries.
        unsafe { super::raw_slice(m.dof_damping, m.nv as usize) }.to_vec()
    }

    /// The reference configuration (`qpos0`, a joint's `ref`), at which body frames are as
    /// `body_pos` and `body_quat` say.
    pub(crate) fn qpos0(&self) -> Vec<f64> {
        let m = self.raw();
        // SAFETY: qpos0 has nq entries.
        unsafe { super::raw_slice(m.qpos0, m.nq as usize) }.to_vec()
    }
}

/// For MuJoCo 2.2's refusal of a word or attribute a later MuJoCo knows (`implicitfast`,
/// `actuatorfrcrange`, `inheritrange`, a position actuator's `kv`, `gravcomp`, …): the one line on
/// building against a current MuJoCo; empty otherwise.
fn newer_mujoco_hint(message: &str) -> &'static str {
    let newer = message.contains("unrecognized attribute") || message.contains("invalid keyword");
    if cfg!(not(mujoco_api = "4")) && newer {
        " (this build links MuJoCo 2.2.2, which does not know it; the file needs a current MuJoCo: \
         build with MUJOCO_DIR=<a MuJoCo 3 or 4 folder, such as pip's site-packages/mujoco> \
         cargo build --release, see docs/guide/own-arm.md)"
    } else {
        ""
    }
}

/// Copies an `n × W` row-major mjtNum array of the model.
///
/// # Safety
/// `ptr` must point to at least `n * W` initialised f64 that stay valid for the call.
unsafe fn rows<const W: usize>(ptr: *const f64, n: usize) -> Vec<[f64; W]> {
    // SAFETY: the caller guarantees n * W readable entries.
    let flat = unsafe { super::raw_slice(ptr, n * W) };
    flat.chunks_exact(W)
        .map(|c| std::array::from_fn(|k| c[k]))
        .collect()
}

impl Drop for Model {
    fn drop(&mut self) {
        // SAFETY: `ptr` came from mj_loadXML, is owned by this value alone, and every `Data` borrowing
        // this model has been dropped (the borrow checker enforces it), so it is freed exactly once.
        unsafe { ffi::mj_deleteModel(self.ptr.as_ptr()) };
    }
}
