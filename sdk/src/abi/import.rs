//! The host side: opening a plugin library, checking it, and presenting its FFI objects
//! as the safe traits.

use std::path::{Path, PathBuf};

use abi_stable::{
    library::{lib_header_from_path, LibraryError},
    std_types::{ROption, RResult, RStr, RString, RVec, Tuple2},
};

use super::{
    objects::*,
    types::{
        calls_from_ffi, calls_to_ffi, parameters_from_ffi, parameters_to_ffi, results_from_ffi,
        results_to_ffi, ROutcome, RPlannerCall, RProblem, RRecord, RTensor,
    },
    PluginModRef, SDK_VERSION,
};
use crate::{
    Algorithm, AlgorithmInfo, Diagnostics, Domain, DomainInfo, Error, Manifest, Outcome,
    Parameters, Planner, Problem, ProblemSet, Record, Result, Split,
};

/// A loaded, checked plugin library.
///
/// Libraries are never unloaded: objects created from them may live as long as the
/// process.
#[derive(Clone)]
pub struct PluginLibrary {
    path: PathBuf,
    manifest: Manifest,
    module: PluginModRef,
}

impl std::fmt::Debug for PluginLibrary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PluginLibrary")
            .field("path", &self.path)
            .field("manifest", &self.manifest)
            .finish()
    }
}

impl PluginLibrary {
    /// Opens the library at `path`, checks that it is an opof plugin with this SDK's
    /// ABI layout and a compatible SDK version, and reads its manifest. A file cut
    /// short is refused before it is mapped ([`check_library_file`](super::check_library_file)). Nothing in the
    /// library is called before those checks pass, but the dynamic loader runs the
    /// library's own initialisers when it opens it, as with any native plugin: open
    /// only libraries you trust.
    ///
    /// Each library is opened through its own header, so any number of plugins load
    /// side by side.
    pub fn open(path: &Path) -> Result<Self> {
        let shown = path.display();
        super::check_library_file(path)?;
        // The dynamic loader searches its own library path for a name without a
        // directory; a relative path given here means the current directory. Messages
        // name the path as it was given.
        let absolute = std::path::absolute(path)
            .map_err(|e| Error::new(format!("cannot locate {shown}: {e}")))?;
        let header = lib_header_from_path(&absolute).map_err(|e| describe(path, e))?;
        let module = header
            .init_root_module::<PluginModRef>()
            .map_err(|e| describe(path, e))?;
        let manifest_json = from_ffi(module.manifest()())?;
        let manifest: Manifest = serde_json::from_str(&manifest_json).map_err(|e| {
            Error::new(format!(
                "{shown} sent an unreadable manifest ({e}): rebuild it against opof-sdk {SDK_VERSION}"
            ))
        })?;
        Ok(PluginLibrary {
            path: absolute,
            manifest,
            module,
        })
    }

    /// Where the library was loaded from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// What the library provides.
    pub fn manifest(&self) -> &Manifest {
        &self.manifest
    }

    /// Creates the domain named by `spec` in this library.
    pub fn create_domain(&self, spec: &str) -> Result<Box<dyn Domain>> {
        let ffi = from_ffi(self.module.create_domain()(RStr::from_str(spec)))?;
        let info_json = from_ffi(ffi.info_json())?;
        let info = serde_json::from_str(&info_json)
            .map_err(|e| Error::new(format!("domain {spec} sent an unreadable info: {e}")))?;
        Ok(Box::new(RemoteDomain { ffi, info }))
    }

    /// Creates the algorithm named by `spec` in this library, for `domain`.
    pub fn create_algorithm(
        &self,
        spec: &str,
        domain: &DomainInfo,
        seed: u64,
    ) -> Result<Box<dyn Algorithm>> {
        let info_json = serde_json::to_string(domain)
            .map_err(|e| Error::new(format!("cannot encode the domain info: {e}")))?;
        let ffi = from_ffi(self.module.create_algorithm()(
            RStr::from_str(spec),
            RStr::from_str(&info_json),
            seed,
        ))?;
        let info_json = from_ffi(ffi.info_json())?;
        let info = serde_json::from_str(&info_json)
            .map_err(|e| Error::new(format!("algorithm {spec} sent an unreadable info: {e}")))?;
        Ok(Box::new(RemoteAlgorithm { ffi, info }))
    }
}

/// One line per failure to load, saying what to do.
fn describe(path: &Path, error: LibraryError) -> Error {
    let shown = path.display();
    let flat = |s: String| s.split_whitespace().collect::<Vec<_>>().join(" ");
    Error::new(match error {
        LibraryError::OpenError { err, .. } => {
            format!("cannot load {shown} as a shared library ({}): give the path of a plugin built with cargo build", flat(err.to_string()))
        }
        LibraryError::GetSymbolError { .. } => format!(
            "{shown} is not an opof plugin: it exports no opof-sdk root module (plugins call opof_sdk::export_plugin!)"
        ),
        LibraryError::IncompatibleVersionNumber {
            actual_version, ..
        } => format!(
            "{shown} was built against opof-sdk {actual_version}, but this host uses opof-sdk {SDK_VERSION}: rebuild the plugin against opof-sdk {SDK_VERSION}"
        ),
        LibraryError::AbiInstability(_) | LibraryError::InvalidAbiHeader(_) | LibraryError::InvalidCAbi { .. } => format!(
            "{shown} has an ABI layout incompatible with opof-sdk {SDK_VERSION}: rebuild the plugin against this SDK"
        ),
        other => format!("cannot load {shown}: {}", flat(other.to_string())),
    })
}

fn from_ffi<T>(result: RResult<T, RString>) -> Result<T> {
    result
        .into_result()
        .map_err(|e| Error::new(e.into_string()))
}

/// Parameter sets from an algorithm, each checked for agreeing shapes and data.
fn decode_parameters(sets: &RVec<RVec<RTensor>>, algorithm: &str) -> Result<Vec<Parameters>> {
    (sets.iter())
        .map(|p| {
            parameters_from_ffi(p).map_err(|e| {
                e.context(format!(
                    "algorithm {algorithm} sent malformed parameters: fix the algorithm"
                ))
            })
        })
        .collect()
}

fn problems_to(problems: &[Problem]) -> RVec<RProblem> {
    problems.iter().map(RProblem::from).collect()
}

struct RemoteDomain {
    ffi: FfiDomainBox,
    info: DomainInfo,
}

impl Domain for RemoteDomain {
    fn info(&self) -> DomainInfo {
        self.info.clone()
    }

    fn problem_set(&self, split: Split, seed: u64) -> Result<Box<dyn ProblemSet>> {
        let ffi = from_ffi(self.ffi.problem_set(RStr::from_str(split.as_str()), seed))?;
        Ok(Box::new(RemoteProblemSet(ffi)))
    }

    fn planner(&self) -> Result<Box<dyn Planner>> {
        Ok(Box::new(RemotePlanner(from_ffi(self.ffi.planner())?)))
    }

    fn render(
        &self,
        problem: &Problem,
        parameters: Option<&Parameters>,
        outcome: Option<&Outcome>,
    ) -> Result<Option<String>> {
        let (problem, parameters, outcome) = picture_args(problem, parameters, outcome);
        let svg = from_ffi(self.ffi.render(&problem, parameters, outcome))?;
        Ok(svg.into_option().map(RString::into_string))
    }

    fn scene(
        &self,
        problem: &Problem,
        parameters: Option<&Parameters>,
        outcome: Option<&Outcome>,
    ) -> Result<Option<crate::scene::Scene>> {
        let (problem, parameters, outcome) = picture_args(problem, parameters, outcome);
        let json = from_ffi(self.ffi.scene(&problem, parameters, outcome))?;
        self.optional_json(json, "3-D scene")
    }

    fn evaluate(
        &self,
        generator: &mut dyn crate::Generator,
        planners: &mut dyn crate::Planners,
        seed: u64,
    ) -> Result<Option<crate::Evaluated>> {
        let mut adapter = GeneratorAdapter(generator);
        let lent = FfiGenerator_TO::from_ptr(&mut adapter, abi_stable::sabi_trait::TD_Opaque);
        let mut planners = PlannersAdapter(planners);
        let lent_planners =
            FfiPlanners_TO::from_ptr(&mut planners, abi_stable::sabi_trait::TD_Opaque);
        let json = from_ffi(self.ffi.evaluate(lent, lent_planners, seed))?;
        self.optional_json(json, "evaluation")
    }
}

impl RemoteDomain {
    /// An optional answer sent as JSON, read back as `T`.
    fn optional_json<T: serde::de::DeserializeOwned>(
        &self,
        json: ROption<RString>,
        what: &str,
    ) -> Result<Option<T>> {
        json.into_option()
            .map(|j| {
                serde_json::from_str(&j).map_err(|e| {
                    Error::new(format!(
                        "domain {} sent an unreadable {what} ({e}); rebuild it against this SDK",
                        self.info.spec
                    ))
                })
            })
            .transpose()
    }
}

/// The FFI forms of the inputs of [`Domain::render`] and [`Domain::scene`].
fn picture_args(
    problem: &Problem,
    parameters: Option<&Parameters>,
    outcome: Option<&Outcome>,
) -> (RProblem, ROption<RVec<RTensor>>, ROption<ROutcome>) {
    (
        RProblem::from(problem),
        parameters.map(parameters_to_ffi).into(),
        outcome.map(ROutcome::from).into(),
    )
}

/// A host-side [`crate::Generator`] lent to a plugin's evaluation; a panic in it is
/// reported to the plugin as an error rather than unwinding through the boundary.
struct GeneratorAdapter<'a>(&'a mut dyn crate::Generator);

impl FfiGenerator for GeneratorAdapter<'_> {
    fn generate(&mut self, problems: RVec<RProblem>) -> RResult<RVec<RVec<RTensor>>, RString> {
        let run = || -> Result<RVec<RVec<RTensor>>> {
            let problems = (problems.iter())
                .map(Problem::try_from)
                .collect::<Result<Vec<_>>>()?;
            let params = self.0.generate(&problems)?;
            Ok(params.iter().map(parameters_to_ffi).collect())
        };
        match std::panic::catch_unwind(std::panic::AssertUnwindSafe(run)) {
            Ok(Ok(params)) => RResult::ROk(params),
            Ok(Err(e)) => RResult::RErr(RString::from(e.message())),
            Err(_) => RResult::RErr(RString::from("the generator panicked")),
        }
    }
}

/// The host's [`crate::Planners`] lent to a plugin's evaluation; a panic in them is
/// reported to the plugin as failed calls rather than unwinding through the boundary.
struct PlannersAdapter<'a>(&'a mut dyn crate::Planners);

impl FfiPlanners for PlannersAdapter<'_> {
    fn plan(&mut self, calls: RVec<RPlannerCall>) -> RVec<RResult<ROutcome, RString>> {
        let count = calls.len();
        let run = || -> Result<Vec<Result<Outcome>>> { Ok(self.0.plan(&calls_from_ffi(&calls)?)) };
        let failed = |why: &str| {
            (0..count)
                .map(|_| RResult::RErr(RString::from(why)))
                .collect()
        };
        match std::panic::catch_unwind(std::panic::AssertUnwindSafe(run)) {
            Ok(Ok(results)) => results_to_ffi(results),
            Ok(Err(e)) => failed(e.message()),
            Err(_) => failed("the host's planners panicked"),
        }
    }
}

struct RemoteProblemSet(FfiProblemSetBox);

impl ProblemSet for RemoteProblemSet {
    fn next(&mut self, previous: Option<&Record>) -> Result<Problem> {
        let previous: ROption<RRecord> = previous.map(RRecord::from).into();
        Problem::try_from(&from_ffi(self.0.next(previous))?)
            .map_err(|e| e.context("the domain's problem set sent a malformed problem"))
    }

    fn len(&self) -> Option<usize> {
        self.0.len().into_option().map(|n| n as usize)
    }

    fn get(&self, index: usize) -> Option<Problem> {
        self.0
            .get(index as u64)
            .into_option()
            .and_then(|p| Problem::try_from(&p).ok())
    }
}

struct RemotePlanner(FfiPlannerBox);

impl Planner for RemotePlanner {
    fn plan(&mut self, problem: &Problem, parameters: &Parameters, seed: u64) -> Result<Outcome> {
        let outcome = from_ffi(self.0.plan(
            &RProblem::from(problem),
            &parameters_to_ffi(parameters),
            seed,
        ))?;
        Ok(Outcome::from(&outcome))
    }

    fn keeps_time_limits(&self) -> bool {
        self.0.keeps_time_limits()
    }

    fn plan_within(
        &mut self,
        problem: &Problem,
        parameters: &Parameters,
        seed: u64,
        limit: std::time::Duration,
    ) -> Result<Outcome> {
        let outcome = from_ffi(self.0.plan_within(
            &RProblem::from(problem),
            &parameters_to_ffi(parameters),
            seed,
            limit.as_secs_f64(),
        ))?;
        Ok(Outcome::from(&outcome))
    }

    fn batch_size(&self) -> usize {
        usize::try_from(self.0.batch_size()).map_or(1, |n| n.max(1))
    }

    fn plan_batch(&mut self, calls: &[crate::PlannerCall]) -> Vec<Result<Outcome>> {
        results_from_ffi(
            self.0.plan_batch(calls_to_ffi(calls)),
            calls.len(),
            "the planner",
        )
    }
}

struct RemoteAlgorithm {
    ffi: FfiAlgorithmBox,
    info: AlgorithmInfo,
}

impl Algorithm for RemoteAlgorithm {
    fn info(&self) -> AlgorithmInfo {
        self.info.clone()
    }

    fn propose(&mut self, problems: &[Problem]) -> Result<Vec<Parameters>> {
        let proposals = from_ffi(self.ffi.propose(problems_to(problems)))?;
        decode_parameters(&proposals, &self.info.spec)
    }

    fn propose_indexed(
        &mut self,
        count: usize,
        available: usize,
    ) -> Result<Option<Vec<(usize, Parameters)>>> {
        let indexed = from_ffi(self.ffi.propose_indexed(count as u64, available as u64))?;
        let Some(Tuple2(indices, params)) = indexed.into_option() else {
            return Ok(None);
        };
        if indices.len() != params.len() {
            return Err(Error::new(format!(
                "algorithm {} sent {} problem indices for {} parameter sets: fix the algorithm",
                self.info.spec,
                indices.len(),
                params.len()
            )));
        }
        let params = decode_parameters(&params, &self.info.spec)?;
        let indices = indices
            .iter()
            .map(|&i| usize::try_from(i).unwrap_or(usize::MAX));
        Ok(Some(indices.zip(params).collect()))
    }

    fn observe(&mut self, records: &[Record]) -> Result<Diagnostics> {
        let json = from_ffi(
            self.ffi
                .observe(records.iter().map(RRecord::from).collect()),
        )?;
        // JSON has no NaN: serde_json writes a NaN diagnostic as null, read back as NaN.
        let pairs: Vec<(String, Option<f64>)> = serde_json::from_str(&json)
            .map_err(|e| Error::new(format!("algorithm sent unreadable diagnostics: {e}")))?;
        Ok(pairs
            .into_iter()
            .map(|(name, value)| (name, value.unwrap_or(f64::NAN)))
            .collect())
    }

    fn generate(&self, problems: &[Problem], seed: u64) -> Result<Vec<Parameters>> {
        let generated = from_ffi(self.ffi.generate(problems_to(problems), seed))?;
        decode_parameters(&generated, &self.info.spec)
    }

    fn save(&self) -> Result<Vec<u8>> {
        Ok(from_ffi(self.ffi.save())?.into_vec())
    }

    fn load(&mut self, state: &[u8]) -> Result<()> {
        from_ffi(self.ffi.load(RVec::from_slice(state)))
    }

    fn idle(&mut self) -> Result<bool> {
        from_ffi(self.ffi.idle())
    }
}
