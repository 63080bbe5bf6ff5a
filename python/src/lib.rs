//! `mj_ilc` for Python: the co-simulation run from numpy, with learning laws written in Python.
//!
//! The extension module `mj_ilc._mj_ilc`; `python/mj_ilc/__init__.py` re-exports it, and
//! `python/mj_ilc/__init__.pyi` types it. Every function is the library's: a run here equals the
//! command line's to the bit.

use pyo3::prelude::*;

mod convert;
mod failure;
mod info;
mod law;
mod result;
mod run;
mod scenario;
mod studies;

#[pymodule]
fn _mj_ilc(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<scenario::Scenario>()?;
    m.add_class::<result::RunResult>()?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(info::arm_info, m)?)?;
    m.add_function(wrap_pyfunction!(studies::lifted, m)?)?;
    m.add_function(wrap_pyfunction!(studies::learn, m)?)?;
    m.add_function(wrap_pyfunction!(studies::identify, m)?)?;
    m.add_function(wrap_pyfunction!(convert::_jsonable, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add(
        "MUJOCO_VERSION",
        ::mj_ilc::report::provenance::mujoco_version(),
    )?;
    Ok(())
}
