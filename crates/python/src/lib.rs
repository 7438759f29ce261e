//! The native part of the `sidenotch` Python package (`sidenotch._sidenotch`): the
//! library's instruments, simulations, measurement workflows, design and cut files. The
//! Python layer (`python/sidenotch`) wraps these in documented classes and functions.

mod design;
mod effects;
mod errors;
mod export;
mod instrument;
mod json;
mod pool;
mod simulate;
mod workflows;

use pyo3::prelude::*;

/// The native module.
#[pymodule]
fn _sidenotch(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    pool::init();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("SidenotchError", py.get_type::<errors::SidenotchError>())?;
    m.add("InputError", py.get_type::<errors::InputError>())?;
    m.add("SolveError", py.get_type::<errors::SolveError>())?;
    m.add_class::<instrument::PyInstrument>()?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::_time_loading_curve, m)?)?;
    m.add_function(wrap_pyfunction!(workflows::compare_data, m)?)?;
    m.add_function(wrap_pyfunction!(workflows::fit, m)?)?;
    m.add_function(wrap_pyfunction!(workflows::diagnose, m)?)?;
    m.add_function(wrap_pyfunction!(workflows::candidates, m)?)?;
    m.add_function(wrap_pyfunction!(workflows::_calibrate, m)?)?;
    m.add_function(wrap_pyfunction!(design::_design, m)?)?;
    m.add_function(wrap_pyfunction!(design::_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(effects::_register_effect, m)?)?;
    m.add_function(wrap_pyfunction!(export::export, m)?)?;
    m.add_function(wrap_pyfunction!(export::_file_stem, m)?)?;
    m.add("NOTCH_COLUMNS", simulate::NOTCH_COLUMNS.to_vec())?;
    m.add(
        "SAMPLES",
        sidenotch::model::samples::SAMPLES.map(|s| s.0).to_vec(),
    )?;
    Ok(())
}
