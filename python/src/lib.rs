//! `opof_rs._native`: the compiled part of the `opof_rs` Python package. It holds
//! [`Generator`], a trained generator restored through its algorithm plugin (the same
//! library `opof-host` trained it with), so that a GC, SMAC or ES result can be
//! deployed inside a Python planner without `opof-host`.

use std::{path::PathBuf, sync::Mutex};

use numpy::{PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use opof_host::{
    plugins::discovery::{search_dirs, Plugins},
    plugins::registry::Registry,
    run::trained::TrainedGenerator,
};
use opof_sdk::{Problem, Tensor};
use pyo3::{
    exceptions::{PyRuntimeError, PyValueError},
    prelude::*,
    types::{PyList, PyTuple},
};

/// How a Python user adds plugin directories, for the message of an algorithm not found.
const PYTHON_SEARCH_HINT: &str =
    "pass the folder of its plugin library in plugin_dirs=[...] (for a cargo build, target/release)";

/// A trained generator: `Generator.load(RUN_DIR or CHECKPOINT)`, then
/// `generate(features)` for one problem or `generate_batch([features, ...])` for many.
///
/// `features` are the problem's feature arrays in the domain's layout (one array if the
/// domain has one feature); the parameters come back as one float32 array per
/// parameter space, shaped `(count, width)`.
#[pyclass(module = "opof_rs", name = "Generator")]
struct Generator {
    inner: Mutex<TrainedGenerator>,
}

#[pymethods]
impl Generator {
    /// Restores the generator of a run directory (its newest checkpoint) or of a
    /// checkpoint file. Its algorithm plugin is looked up in `plugin_dirs`, then
    /// `OPOF_PLUGIN_PATH` and the plugin registry, as `opof-host` looks them up.
    /// A generator trained on a Python domain (`py[MODULE:CLASS, ...]`) needs that
    /// domain named in `domain`: a run directory may come from anyone, and its domain
    /// is code that would run. `algo` restores the state with other arguments of its
    /// algorithm (those it names changed in the recorded spec, or a whole spec): GC's
    /// generator gives its distributions' means by default, and draws from them with
    /// `algo="gc[draw=sample, deploy=generator]"`.
    #[staticmethod]
    #[pyo3(signature = (path, plugin_dirs = None, domain = None, algo = None))]
    fn load(
        path: PathBuf,
        plugin_dirs: Option<Vec<PathBuf>>,
        domain: Option<String>,
        algo: Option<String>,
    ) -> PyResult<Self> {
        let registry = Registry::locate(None);
        let dirs = search_dirs(&plugin_dirs.unwrap_or_default(), registry.as_ref());
        let mut plugins = Plugins::discover(&dirs, registry);
        plugins.search_hint = PYTHON_SEARCH_HINT.to_string();
        plugins.trust(domain.as_deref());
        let inner = TrainedGenerator::load(&plugins, &path, algo.as_deref())
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        Ok(Generator {
            inner: Mutex::new(inner),
        })
    }

    /// The canonical spec of the domain the generator was trained on.
    #[getter]
    fn domain(&self) -> String {
        self.with(|g| g.domain().spec.clone())
    }

    /// The canonical spec of the algorithm.
    #[getter]
    fn algorithm(&self) -> String {
        self.with(|g| g.algorithm())
    }

    /// Training planner calls before the checkpoint.
    #[getter]
    fn calls(&self) -> u64 {
        self.with(|g| g.calls())
    }

    /// The checkpoint file restored.
    #[getter]
    fn checkpoint(&self) -> PathBuf {
        self.with(|g| g.checkpoint().to_path_buf())
    }

    /// The shape of each feature array a problem has.
    #[getter]
    fn feature_shapes(&self) -> Vec<Vec<usize>> {
        self.with(|g| g.domain().features.iter().map(|f| f.kind.shape()).collect())
    }

    /// The shape `(count, width)` of each parameter array.
    #[getter]
    fn parameter_shapes(&self) -> Vec<(usize, usize)> {
        self.with(|g| {
            (g.domain().parameters.iter())
                .map(|s| (s.count(), s.width()))
                .collect()
        })
    }

    /// Parameters for one problem: one array per parameter space. `seed` seeds a
    /// stochastic generator's draw.
    #[pyo3(signature = (features, seed = 0))]
    fn generate<'py>(
        &self,
        py: Python<'py>,
        features: &Bound<'py, PyAny>,
        seed: u64,
    ) -> PyResult<Vec<Bound<'py, PyArrayDyn<f32>>>> {
        let mut sets = self.generate_problems(py, vec![self.problem(py, features)?], seed)?;
        Ok(sets.remove(0))
    }

    /// Parameters for several problems at once, in one call of the algorithm's
    /// `generate` (as `opof-host`'s evaluations make it): one list of arrays per problem.
    #[pyo3(signature = (batch, seed = 0))]
    fn generate_batch<'py>(
        &self,
        py: Python<'py>,
        batch: Vec<Bound<'py, PyAny>>,
        seed: u64,
    ) -> PyResult<Vec<Vec<Bound<'py, PyArrayDyn<f32>>>>> {
        let problems = (batch.iter())
            .map(|f| self.problem(py, f))
            .collect::<PyResult<Vec<_>>>()?;
        self.generate_problems(py, problems, seed)
    }

    fn __repr__(&self) -> String {
        self.with(|g| {
            format!(
                "Generator({} on {}, after {} calls)",
                g.algorithm(),
                g.domain().spec,
                g.calls()
            )
        })
    }
}

impl Generator {
    fn with<T>(&self, f: impl FnOnce(&TrainedGenerator) -> T) -> T {
        let inner = self.inner.lock().unwrap_or_else(|e| e.into_inner());
        f(&inner)
    }

    /// A problem with these features and no payload. A single array stands for the
    /// features of a domain with one feature.
    fn problem(&self, py: Python<'_>, features: &Bound<'_, PyAny>) -> PyResult<Problem> {
        let single = self.with(|g| g.domain().features.len()) == 1
            && !(features.is_instance_of::<PyList>() || features.is_instance_of::<PyTuple>())
            || features
                .cast::<PyList>()
                .ok()
                .and_then(|l| l.get_item(0).ok())
                .is_some_and(|first| first.extract::<f64>().is_ok());
        let arrays: Vec<Bound<'_, PyAny>> = if single {
            vec![features.clone()]
        } else {
            features.try_iter()?.collect::<PyResult<_>>()?
        };
        let numpy = py.import("numpy")?;
        let features = (arrays.iter())
            .map(|a| {
                let array = numpy.call_method1("asarray", (a, "float32"))?;
                let array: PyReadonlyArrayDyn<'_, f32> = array.extract()?;
                let data: Vec<f32> = array.as_array().iter().copied().collect();
                Tensor::new(array.shape().to_vec(), data)
                    .map_err(|e| PyValueError::new_err(e.to_string()))
            })
            .collect::<PyResult<Vec<_>>>()?;
        Ok(Problem {
            id: 0,
            features,
            payload: Vec::new(),
        })
    }

    fn generate_problems<'py>(
        &self,
        py: Python<'py>,
        problems: Vec<Problem>,
        seed: u64,
    ) -> PyResult<Vec<Vec<Bound<'py, PyArrayDyn<f32>>>>> {
        let sets = self
            .with(|g| g.generate(&problems, seed))
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        (sets.into_iter())
            .map(|parameters| {
                (parameters.0.into_iter())
                    .map(|t| {
                        numpy::PyArray1::from_vec(py, t.data)
                            .reshape(t.shape)
                            .map(|a| a.to_dyn().clone())
                    })
                    .collect()
            })
            .collect()
    }
}

/// The module `opof_rs._native`.
#[pymodule]
#[pyo3(name = "_native")]
fn native(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<Generator>()
}
