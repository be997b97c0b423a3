//! The plugin side: a plugin's definition, the root module built from it, and the
//! adapters that present safe trait objects as FFI objects with every panic caught.

use std::{
    any::Any,
    cell::RefCell,
    panic::{catch_unwind, AssertUnwindSafe},
};

use abi_stable::{
    prefix_type::PrefixTypeTrait,
    sabi_trait::TD_Opaque,
    std_types::{ROption, RResult, RStr, RString, RVec, Tuple2},
};

use super::{
    objects::*,
    types::{
        calls_from_ffi, calls_to_ffi, parameters_from_ffi, parameters_to_ffi, results_from_ffi,
        results_to_ffi, ROutcome, RPlannerCall, RProblem, RRecord, RTensor,
    },
    PluginMod, PluginModRef, SDK_VERSION,
};
use crate::{
    Algorithm, AlgorithmFactory, Args, Domain, DomainFactory, DomainInfo, Error, Manifest,
    ManifestEntry, Outcome, Planner, Problem, ProblemSet, Record, Result, Spec, Split,
};

type DomainConstructor = fn(&Args) -> Result<Box<dyn Domain>>;
type AlgorithmConstructor = fn(&Args, &DomainInfo, u64) -> Result<Box<dyn Algorithm>>;

struct Entry<C> {
    manifest: ManifestEntry,
    construct: C,
}

/// What a plugin library provides: its name, version, and a constructor per domain
/// and algorithm signature. Built by [`crate::export_plugin!`].
pub struct PluginDefinition {
    name: &'static str,
    version: &'static str,
    domains: Vec<Entry<DomainConstructor>>,
    algorithms: Vec<Entry<AlgorithmConstructor>>,
}

impl PluginDefinition {
    /// An empty definition.
    pub fn new(name: &'static str, version: &'static str) -> Self {
        PluginDefinition {
            name,
            version,
            domains: Vec::new(),
            algorithms: Vec::new(),
        }
    }

    /// Adds a domain type.
    pub fn domain<D: DomainFactory>(mut self) -> Self {
        fn construct<D: DomainFactory>(args: &Args) -> Result<Box<dyn Domain>> {
            Ok(Box::new(D::create(args)?))
        }
        self.domains.push(Entry {
            manifest: ManifestEntry {
                signature: D::signature(),
                default_spec: D::default_spec(),
            },
            construct: construct::<D>,
        });
        self
    }

    /// Adds an algorithm type.
    pub fn algorithm<A: AlgorithmFactory>(mut self) -> Self {
        fn construct<A: AlgorithmFactory>(
            args: &Args,
            domain: &DomainInfo,
            seed: u64,
        ) -> Result<Box<dyn Algorithm>> {
            Ok(Box::new(A::create(args, domain, seed)?))
        }
        self.algorithms.push(Entry {
            manifest: ManifestEntry {
                signature: A::signature(),
                default_spec: A::default_spec(),
            },
            construct: construct::<A>,
        });
        self
    }

    /// The manifest the host reads.
    pub fn manifest(&self) -> Manifest {
        Manifest {
            plugin: self.name.to_string(),
            version: self.version.to_string(),
            sdk_version: SDK_VERSION.to_string(),
            domains: self.domains.iter().map(|e| e.manifest.clone()).collect(),
            algorithms: self.algorithms.iter().map(|e| e.manifest.clone()).collect(),
        }
    }

    /// Creates a domain from a spec string, in process.
    pub fn create_domain(&self, spec: &str) -> Result<Box<dyn Domain>> {
        let spec = Spec::parse(spec)?;
        let entry = find(&self.domains, &spec.name, self.name, "domain")?;
        (entry.construct)(&entry.manifest.signature.bind(&spec)?)
    }

    /// Creates an algorithm from a spec string, in process.
    pub fn create_algorithm(
        &self,
        spec: &str,
        domain: &DomainInfo,
        seed: u64,
    ) -> Result<Box<dyn Algorithm>> {
        let spec = Spec::parse(spec)?;
        let entry = find(&self.algorithms, &spec.name, self.name, "algorithm")?;
        (entry.construct)(&entry.manifest.signature.bind(&spec)?, domain, seed)
    }
}

fn find<'a, C>(
    entries: &'a [Entry<C>],
    name: &str,
    plugin: &str,
    what: &str,
) -> Result<&'a Entry<C>> {
    entries
        .iter()
        .find(|e| e.manifest.signature.name == name)
        .ok_or_else(|| {
            let known: Vec<_> = entries
                .iter()
                .map(|e| e.manifest.signature.to_string())
                .collect();
            Error::new(format!(
                "plugin {plugin} has no {what} '{name}' (it provides: {})",
                if known.is_empty() {
                    "none".to_string()
                } else {
                    known.join(", ")
                }
            ))
        })
}

/// Implemented by the type [`crate::export_plugin!`] generates.
pub trait PluginExport: 'static {
    /// The plugin's definition, built once.
    fn definition() -> &'static PluginDefinition;
}

/// The root-module constructor a plugin's library header points at.
pub extern "C" fn root_module_constructor<P: PluginExport>() -> abi_stable::library::RootModuleResult
{
    abi_stable::library::__call_root_module_loader(root_module::<P>)
}

fn root_module<P: PluginExport>() -> PluginModRef {
    install_quiet_panic_hook();
    PluginMod {
        manifest: manifest::<P>,
        create_domain: create_domain::<P>,
        create_algorithm: create_algorithm::<P>,
    }
    .leak_into_prefix()
}

extern "C" fn manifest<P: PluginExport>() -> RResult<RString, RString> {
    guard("reading the manifest", || json(&P::definition().manifest()))
}

extern "C" fn create_domain<P: PluginExport>(spec: RStr<'_>) -> RResult<FfiDomainBox, RString> {
    guard("creating the domain", || {
        let domain = P::definition().create_domain(spec.as_str())?;
        Ok(FfiDomain_TO::from_value(DomainAdapter(domain), TD_Opaque))
    })
}

extern "C" fn create_algorithm<P: PluginExport>(
    spec: RStr<'_>,
    domain_info: RStr<'_>,
    seed: u64,
) -> RResult<FfiAlgorithmBox, RString> {
    guard("creating the algorithm", || {
        let info: DomainInfo = serde_json::from_str(domain_info.as_str())
            .map_err(|e| Error::new(format!("the host sent an unreadable domain info: {e}")))?;
        let algorithm = P::definition().create_algorithm(spec.as_str(), &info, seed)?;
        Ok(FfiAlgorithm_TO::from_value(
            AlgorithmAdapter(algorithm),
            TD_Opaque,
        ))
    })
}

fn json<T: serde::Serialize>(value: &T) -> Result<RString> {
    serde_json::to_string(value)
        .map(RString::from)
        .map_err(|e| Error::new(format!("cannot encode as JSON: {e}")))
}

thread_local! {
    static LAST_PANIC: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// Inside a plugin library (which has its own copy of std), panics are reported as
/// errors by [`guard`]; the hook records where they happened instead of printing.
/// Set `OPOF_PLUGIN_PANIC_TRACE=1` to print them as well.
fn install_quiet_panic_hook() {
    let verbose = std::env::var_os("OPOF_PLUGIN_PANIC_TRACE").is_some();
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let location = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        let text = format!("{}{location}", payload_text(info.payload()));
        LAST_PANIC.with(|p| *p.borrow_mut() = Some(text));
        if verbose {
            previous(info);
        }
    }));
}

fn payload_text(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "a non-string panic payload".to_string()
    }
}

/// Runs plugin code, turning an error or a panic into an `RErr` with a one-line message.
fn guard<T>(what: &str, f: impl FnOnce() -> Result<T>) -> RResult<T, RString> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(value)) => RResult::ROk(value),
        Ok(Err(e)) => RResult::RErr(RString::from(one_line(e.message()))),
        Err(payload) => {
            let text = LAST_PANIC
                .with(|p| p.borrow_mut().take())
                .unwrap_or_else(|| payload_text(payload.as_ref()));
            RResult::RErr(RString::from(one_line(&format!(
                "panicked while {what}: {text}"
            ))))
        }
    }
}

/// The longest message that crosses the boundary: a panic from deep inside a native
/// library (libtorch) can carry a whole backtrace.
const MAX_MESSAGE: usize = 400;

/// A message on one line: its first line (also where it is an escaped `\n` inside a
/// debug-printed value), whitespace collapsed, at most [`MAX_MESSAGE`] characters.
fn one_line(message: &str) -> String {
    let first = message.split(['\n', '\r']).next().unwrap_or("");
    let first = first.split("\\n").next().unwrap_or("");
    let mut line = first.split_whitespace().collect::<Vec<_>>().join(" ");
    if line.chars().count() > MAX_MESSAGE {
        line = line.chars().take(MAX_MESSAGE).collect::<String>() + "...";
    }
    line
}

fn split_from(split: RStr<'_>) -> Result<Split> {
    Split::parse(split.as_str())
        .ok_or_else(|| Error::new(format!("unknown split '{split}': use train or test")))
}

struct DomainAdapter(Box<dyn Domain>);

impl FfiDomain for DomainAdapter {
    fn info_json(&self) -> RResult<RString, RString> {
        guard("describing the domain", || json(&self.0.info()))
    }

    fn problem_set(&self, split: RStr<'_>, seed: u64) -> RResult<FfiProblemSetBox, RString> {
        guard("creating a problem set", || {
            let set = self.0.problem_set(split_from(split)?, seed)?;
            Ok(FfiProblemSet_TO::from_value(
                ProblemSetAdapter(set),
                TD_Opaque,
            ))
        })
    }

    fn planner(&self) -> RResult<FfiPlannerBox, RString> {
        guard("creating a planner", || {
            let planner = self.0.planner()?;
            Ok(FfiPlanner_TO::from_value(
                PlannerAdapter(planner),
                TD_Opaque,
            ))
        })
    }

    fn render(
        &self,
        problem: &RProblem,
        parameters: ROption<RVec<RTensor>>,
        outcome: ROption<ROutcome>,
    ) -> RResult<ROption<RString>, RString> {
        guard("rendering", || {
            let (problem, parameters, outcome) = picture_inputs(problem, &parameters, &outcome)?;
            let svg = self
                .0
                .render(&problem, parameters.as_ref(), outcome.as_ref())?;
            Ok(svg.map(RString::from).into())
        })
    }

    fn scene(
        &self,
        problem: &RProblem,
        parameters: ROption<RVec<RTensor>>,
        outcome: ROption<ROutcome>,
    ) -> RResult<ROption<RString>, RString> {
        guard("building a 3-D scene", || {
            let (problem, parameters, outcome) = picture_inputs(problem, &parameters, &outcome)?;
            match self
                .0
                .scene(&problem, parameters.as_ref(), outcome.as_ref())?
            {
                Some(scene) => Ok(ROption::RSome(json(&scene)?)),
                None => Ok(ROption::RNone),
            }
        })
    }

    fn evaluate(
        &self,
        generator: FfiGeneratorMut<'_>,
        planners: FfiPlannersMut<'_>,
        seed: u64,
    ) -> RResult<ROption<RString>, RString> {
        guard("evaluating", || {
            let mut generator = LentGenerator(generator);
            let mut planners = LentPlanners(planners);
            match self.0.evaluate(&mut generator, &mut planners, seed)? {
                Some(evaluated) => Ok(ROption::RSome(json(&evaluated)?)),
                None => Ok(ROption::RNone),
            }
        })
    }
}

/// The inputs of [`Domain::render`] and [`Domain::scene`] from their FFI forms.
fn picture_inputs(
    problem: &RProblem,
    parameters: &ROption<RVec<RTensor>>,
    outcome: &ROption<ROutcome>,
) -> Result<(Problem, Option<crate::Parameters>, Option<Outcome>)> {
    let parameters = parameters
        .as_ref()
        .map(parameters_from_ffi)
        .into_option()
        .transpose()?;
    let outcome = outcome.as_ref().map(Outcome::from).into_option();
    Ok((Problem::try_from(problem)?, parameters, outcome))
}

/// The host's generator, lent to the domain's evaluation.
struct LentGenerator<'a>(FfiGeneratorMut<'a>);

impl crate::Generator for LentGenerator<'_> {
    fn generate(&mut self, problems: &[Problem]) -> Result<Vec<crate::Parameters>> {
        let sent = problems.iter().map(RProblem::from).collect();
        let params = self
            .0
            .generate(sent)
            .into_result()
            .map_err(|e| Error::new(e.into_string()))?;
        params.iter().map(parameters_from_ffi).collect()
    }
}

/// The host's planners, lent to the domain's evaluation.
struct LentPlanners<'a>(FfiPlannersMut<'a>);

impl crate::Planners for LentPlanners<'_> {
    fn plan(&mut self, calls: &[crate::PlannerCall]) -> Vec<Result<Outcome>> {
        results_from_ffi(self.0.plan(calls_to_ffi(calls)), calls.len(), "the host")
    }
}

struct ProblemSetAdapter(Box<dyn ProblemSet>);

impl FfiProblemSet for ProblemSetAdapter {
    fn next(&mut self, previous: ROption<RRecord>) -> RResult<RProblem, RString> {
        guard("drawing a problem", || {
            let previous = previous
                .as_ref()
                .map(Record::try_from)
                .into_option()
                .transpose()?;
            Ok(RProblem::from(&self.0.next(previous.as_ref())?))
        })
    }

    fn len(&self) -> ROption<u64> {
        match catch_unwind(AssertUnwindSafe(|| self.0.len())) {
            Ok(len) => len.map(|n| n as u64).into(),
            Err(_) => ROption::RNone,
        }
    }

    fn get(&self, index: u64) -> ROption<RProblem> {
        match catch_unwind(AssertUnwindSafe(|| self.0.get(index as usize))) {
            Ok(problem) => problem.as_ref().map(RProblem::from).into(),
            Err(_) => ROption::RNone,
        }
    }
}

struct PlannerAdapter(Box<dyn Planner>);

impl FfiPlanner for PlannerAdapter {
    fn plan(
        &mut self,
        problem: &RProblem,
        parameters: &RVec<RTensor>,
        seed: u64,
    ) -> RResult<ROutcome, RString> {
        guard("planning", || {
            let outcome = self.0.plan(
                &Problem::try_from(problem)?,
                &parameters_from_ffi(parameters)?,
                seed,
            )?;
            Ok(ROutcome::from(&outcome))
        })
    }

    fn keeps_time_limits(&self) -> bool {
        catch_unwind(AssertUnwindSafe(|| self.0.keeps_time_limits())).unwrap_or(false)
    }

    fn plan_within(
        &mut self,
        problem: &RProblem,
        parameters: &RVec<RTensor>,
        seed: u64,
        limit_s: f64,
    ) -> RResult<ROutcome, RString> {
        guard("planning", || {
            let limit = std::time::Duration::try_from_secs_f64(limit_s)
                .map_err(|e| Error::new(format!("a time limit of {limit_s} s: {e}")))?;
            let outcome = self.0.plan_within(
                &Problem::try_from(problem)?,
                &parameters_from_ffi(parameters)?,
                seed,
                limit,
            )?;
            Ok(ROutcome::from(&outcome))
        })
    }

    fn batch_size(&self) -> u64 {
        catch_unwind(AssertUnwindSafe(|| self.0.batch_size())).map_or(1, |n| n.max(1) as u64)
    }

    fn plan_batch(&mut self, calls: RVec<RPlannerCall>) -> RVec<RResult<ROutcome, RString>> {
        let count = calls.len();
        let planned = guard("planning a batch", || {
            let results = self.0.plan_batch(&calls_from_ffi(&calls)?);
            Ok(results_to_ffi(crate::util::one_per_call(
                results,
                count,
                "the planner",
            )))
        });
        match planned {
            RResult::ROk(results) => results,
            RResult::RErr(why) => (0..count).map(|_| RResult::RErr(why.clone())).collect(),
        }
    }
}

struct AlgorithmAdapter(Box<dyn Algorithm>);

fn problems_from(problems: &RVec<RProblem>) -> Result<Vec<Problem>> {
    problems.iter().map(Problem::try_from).collect()
}

fn proposals_to(params: Vec<crate::Parameters>) -> RVec<RVec<RTensor>> {
    params.iter().map(parameters_to_ffi).collect()
}

impl FfiAlgorithm for AlgorithmAdapter {
    fn info_json(&self) -> RResult<RString, RString> {
        guard("describing the algorithm", || json(&self.0.info()))
    }

    fn propose(&mut self, problems: RVec<RProblem>) -> RResult<RVec<RVec<RTensor>>, RString> {
        guard("proposing parameters", || {
            Ok(proposals_to(self.0.propose(&problems_from(&problems)?)?))
        })
    }

    fn propose_indexed(
        &mut self,
        count: u64,
        available: u64,
    ) -> RResult<ROption<RIndexedProposals>, RString> {
        guard("proposing parameters", || {
            let Some(indexed) = self.0.propose_indexed(count as usize, available as usize)? else {
                return Ok(ROption::RNone);
            };
            let indices = indexed.iter().map(|(i, _)| *i as u64).collect();
            let params = indexed.iter().map(|(_, p)| parameters_to_ffi(p)).collect();
            Ok(ROption::RSome(Tuple2(indices, params)))
        })
    }

    fn observe(&mut self, records: RVec<RRecord>) -> RResult<RString, RString> {
        guard("learning from records", || {
            let records = (records.iter())
                .map(Record::try_from)
                .collect::<Result<Vec<Record>>>()?;
            json(&self.0.observe(&records)?)
        })
    }

    fn generate(
        &self,
        problems: RVec<RProblem>,
        seed: u64,
    ) -> RResult<RVec<RVec<RTensor>>, RString> {
        guard("generating parameters", || {
            Ok(proposals_to(
                self.0.generate(&problems_from(&problems)?, seed)?,
            ))
        })
    }

    fn save(&self) -> RResult<RVec<u8>, RString> {
        guard("saving its state", || Ok(RVec::from(self.0.save()?)))
    }

    fn load(&mut self, state: RVec<u8>) -> RResult<(), RString> {
        guard("loading its state", || self.0.load(&state))
    }

    fn idle(&mut self) -> RResult<bool, RString> {
        guard("learning while it waits", || self.0.idle())
    }
}

#[cfg(test)]
mod tests {
    use super::one_line;

    #[test]
    fn messages_are_cut_to_their_first_line() {
        assert_eq!(one_line("a  b\nframe #0: ..."), "a b");
        assert_eq!(
            one_line(r#"Torch("element 0\nException raised")"#),
            r#"Torch("element 0"#
        );
        assert_eq!(one_line(&"x".repeat(1000)).len(), 403);
    }
}
