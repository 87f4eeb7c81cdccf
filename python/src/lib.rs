//! The native module `sphmoments._sphmoments`: the sphmoments library (moments matrix
//! diagnostics, adaptivity criterion, generators, particle files) for Python and NumPy.
//!
//! Every function calls the library code that the `sphmoments` command line calls, so results
//! equal the command line's bit for bit. Computations run with the GIL released, in a rayon pool
//! of `threads` threads when given.

mod assemble;
mod convert;
mod csv_table;
mod files;
mod generate;
mod moments;
mod table;

use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use sphmoments_core::criterion::SurfaceMethod;
use sphmoments_core::generators::ArrangementName;
use sphmoments_core::io::points;
use sphmoments_core::kernel::KernelKind;

/// A library error as the Python exception a user expects: `ValueError` for bad input,
/// `FileNotFoundError`/`OSError` for files, `RuntimeError` for internal failures.
pub(crate) fn to_py(e: sphmoments_core::Error) -> PyErr {
    let message = e.to_string();
    match &e {
        sphmoments_core::Error::Io { source, .. }
            if source.kind() == std::io::ErrorKind::NotFound =>
        {
            PyFileNotFoundError::new_err(message)
        }
        sphmoments_core::Error::Io { .. } => PyOSError::new_err(message),
        e if e.is_user_error() => PyValueError::new_err(message),
        _ => PyRuntimeError::new_err(message),
    }
}

/// A `ValueError` with this message.
pub(crate) fn value_error(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// Run `f` with the GIL released, in a rayon pool of `threads` threads (None: rayon's global
/// pool, one thread per core unless `RAYON_NUM_THREADS` says otherwise).
pub(crate) fn run_detached<T: Send>(
    py: Python<'_>,
    threads: Option<usize>,
    f: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    match threads {
        None => Ok(py.detach(f)),
        Some(0) => Err(value_error("threads must be at least 1, got 0")),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| PyRuntimeError::new_err(format!("thread pool: {e}")))?;
            Ok(py.detach(|| pool.install(f)))
        }
    }
}

#[pymodule]
fn _sphmoments(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(moments::moments, m)?)?;
    m.add_function(wrap_pyfunction!(moments::classify, m)?)?;
    m.add_function(wrap_pyfunction!(generate::kernels, m)?)?;
    m.add_function(wrap_pyfunction!(generate::generate, m)?)?;
    m.add_function(wrap_pyfunction!(files::read, m)?)?;
    m.add_function(wrap_pyfunction!(files::write, m)?)?;
    m.add_function(wrap_pyfunction!(table::table_particles, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // the library's names and defaults, for the stub's test and the ParaView plugin
    m.add("CLASSIFY_DEFAULTS", moments::classify_defaults(m.py())?)?;
    let methods = [
        SurfaceMethod::Paper,
        SurfaceMethod::Marrone,
        SurfaceMethod::Both,
    ];
    m.add("SURFACE_METHODS", methods.map(SurfaceMethod::name).to_vec())?;
    m.add("KERNELS", KernelKind::ALL.map(KernelKind::name).to_vec())?;
    m.add(
        "ARRANGEMENTS",
        ArrangementName::ALL.map(ArrangementName::name).to_vec(),
    )?;
    m.add("VOLUME_NAMES", points::VOLUME_NAMES.to_vec())?;
    m.add("MASS_NAMES", points::MASS_NAMES.to_vec())?;
    m.add("DENSITY_NAMES", points::DENSITY_NAMES.to_vec())?;
    Ok(())
}
