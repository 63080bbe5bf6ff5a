//! `mj_ilc.arm_info`: what the tool reads from an arm's file.

use std::path::PathBuf;

use pyo3::prelude::*;

use ::mj_ilc::scenario::Scenario;

use crate::convert;
use crate::failure::Failure;

/// The arm of an MJCF or URDF file as the tool drives it, as a dict: its name, the simulator,
/// the step, each driven joint (name, kind, range, drive, torque limit and where it comes from),
/// the rigid-body chain MuJoCo compiled and the keyframes. Raises `ValueError` with the command
/// line's message for a file that is missing or is not an arm the tool can drive.
#[pyfunction]
pub(crate) fn arm_info(py: Python<'_>, path: PathBuf) -> PyResult<PyObject> {
    let mut s = Scenario::default();
    s.plant.model = Some(path);
    let info = py.allow_threads(|| {
        let s = s.validate().map_err(Failure::input)?;
        s.load_plant()
            .map(|arm| arm.info().clone())
            .map_err(Failure::input)
    })?;
    convert::to_py(py, &info)
}
