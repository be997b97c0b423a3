// abi_stable 0.11's `#[sabi_trait]` expands to impls the `non_local_definitions` lint flags.
#![allow(non_local_definitions)]
//! The FFI trait objects a plugin hands to the host.
//!
//! Each `#[sabi_trait]` marks its first methods' end with `last_prefix_field`, and a
//! later SDK appends methods after them, with defaults, so that a plugin's source
//! compiles unchanged. abi_stable's load check still refuses a library whose trait
//! objects have fewer methods than the host's (abi_stable issue 118): a plugin built
//! against an SDK before an appended method is refused in one line and must be
//! rebuilt.

use abi_stable::{
    sabi_trait,
    std_types::{RBox, ROption, RResult, RStr, RString, RVec, Tuple2, Tuple3},
    RMut,
};

use super::types::{ROutcome, RPlannerCall, RProblem, RRecord, RTensor};

/// A [`crate::Domain`] at the boundary.
#[sabi_trait]
pub trait FfiDomain: Send + Sync {
    /// [`crate::DomainInfo`] as JSON.
    fn info_json(&self) -> RResult<RString, RString>;

    /// See [`crate::Domain::problem_set`]; `split` is `"train"` or `"test"`.
    fn problem_set(&self, split: RStr<'_>, seed: u64) -> RResult<FfiProblemSetBox, RString>;

    /// See [`crate::Domain::planner`].
    fn planner(&self) -> RResult<FfiPlannerBox, RString>;

    /// See [`crate::Domain::render`].
    #[sabi(last_prefix_field)]
    fn render(
        &self,
        problem: &RProblem,
        parameters: ROption<RVec<RTensor>>,
        outcome: ROption<ROutcome>,
    ) -> RResult<ROption<RString>, RString>;

    /// See [`crate::Domain::evaluate`]; the result as JSON. Appended after the prefix,
    /// with a default answering "no evaluation of its own".
    fn evaluate(
        &self,
        generator: FfiGeneratorMut<'_>,
        planners: FfiPlannersMut<'_>,
        seed: u64,
    ) -> RResult<ROption<RString>, RString> {
        let _ = (generator, planners, seed);
        RResult::ROk(ROption::RNone)
    }

    /// See [`crate::Domain::scene`]; the scene as JSON. Appended after `evaluate`, with
    /// a default answering "no scene".
    fn scene(
        &self,
        problem: &RProblem,
        parameters: ROption<RVec<RTensor>>,
        outcome: ROption<ROutcome>,
    ) -> RResult<ROption<RString>, RString> {
        let _ = (problem, parameters, outcome);
        RResult::ROk(ROption::RNone)
    }
}

/// A [`crate::Generator`] lent across the boundary for one evaluation.
#[sabi_trait]
pub trait FfiGenerator {
    /// See [`crate::Generator::generate`].
    #[sabi(last_prefix_field)]
    fn generate(&mut self, problems: RVec<RProblem>) -> RResult<RVec<RVec<RTensor>>, RString>;
}

/// A borrowed [`FfiGenerator`] object.
pub type FfiGeneratorMut<'a> = FfiGenerator_TO<'a, RMut<'a, ()>>;

/// The host's [`crate::Planners`] lent across the boundary for one evaluation.
#[sabi_trait]
pub trait FfiPlanners {
    /// See [`crate::Planners::plan`]: each call is (problem, parameters, seed).
    #[sabi(last_prefix_field)]
    fn plan(&mut self, calls: RVec<RPlannerCall>) -> RVec<RResult<ROutcome, RString>>;
}

/// A borrowed [`FfiPlanners`] object.
pub type FfiPlannersMut<'a> = FfiPlanners_TO<'a, RMut<'a, ()>>;

/// A [`crate::ProblemSet`] at the boundary.
#[sabi_trait]
pub trait FfiProblemSet: Send {
    /// See [`crate::ProblemSet::next`].
    fn next(&mut self, previous: ROption<RRecord>) -> RResult<RProblem, RString>;

    /// See [`crate::ProblemSet::len`].
    fn len(&self) -> ROption<u64>;

    /// See [`crate::ProblemSet::get`].
    #[sabi(last_prefix_field)]
    fn get(&self, index: u64) -> ROption<RProblem>;
}

/// A [`crate::Planner`] at the boundary.
#[sabi_trait]
pub trait FfiPlanner: Send {
    /// See [`crate::Planner::plan`].
    #[sabi(last_prefix_field)]
    fn plan(
        &mut self,
        problem: &RProblem,
        parameters: &RVec<RTensor>,
        seed: u64,
    ) -> RResult<ROutcome, RString>;

    /// See [`crate::Planner::keeps_time_limits`]. Appended after the prefix, with a
    /// default answering no (what a library built before it answers).
    fn keeps_time_limits(&self) -> bool {
        false
    }

    /// See [`crate::Planner::plan_within`], the limit in seconds. Appended after
    /// `keeps_time_limits`, with a default that plans without a limit.
    fn plan_within(
        &mut self,
        problem: &RProblem,
        parameters: &RVec<RTensor>,
        seed: u64,
        limit_s: f64,
    ) -> RResult<ROutcome, RString> {
        let _ = limit_s;
        self.plan(problem, parameters, seed)
    }

    /// See [`crate::Planner::batch_size`]. Appended after `plan_within`, with a default
    /// of one call.
    fn batch_size(&self) -> u64 {
        1
    }

    /// See [`crate::Planner::plan_batch`]: each call is (problem, parameters, seed).
    /// Appended after `batch_size`, with a default that plans the calls one by one.
    fn plan_batch(&mut self, calls: RVec<RPlannerCall>) -> RVec<RResult<ROutcome, RString>> {
        (calls.iter())
            .map(|Tuple3(problem, parameters, seed)| self.plan(problem, parameters, *seed))
            .collect()
    }
}

/// An [`crate::Algorithm`] at the boundary.
#[sabi_trait]
pub trait FfiAlgorithm: Send {
    /// [`crate::AlgorithmInfo`] as JSON.
    fn info_json(&self) -> RResult<RString, RString>;

    /// See [`crate::Algorithm::propose`].
    fn propose(&mut self, problems: RVec<RProblem>) -> RResult<RVec<RVec<RTensor>>, RString>;

    /// See [`crate::Algorithm::propose_indexed`]: problem indices and parameters.
    fn propose_indexed(
        &mut self,
        count: u64,
        available: u64,
    ) -> RResult<ROption<RIndexedProposals>, RString>;

    /// See [`crate::Algorithm::observe`]; diagnostics as a JSON list of pairs.
    fn observe(&mut self, records: RVec<RRecord>) -> RResult<RString, RString>;

    /// See [`crate::Algorithm::generate`].
    fn generate(
        &self,
        problems: RVec<RProblem>,
        seed: u64,
    ) -> RResult<RVec<RVec<RTensor>>, RString>;

    /// See [`crate::Algorithm::save`].
    fn save(&self) -> RResult<RVec<u8>, RString>;

    /// See [`crate::Algorithm::load`].
    #[sabi(last_prefix_field)]
    fn load(&mut self, state: RVec<u8>) -> RResult<(), RString>;

    /// See [`crate::Algorithm::idle`]. Appended after the prefix, with a default
    /// answering "nothing to do", which a library built before it gets.
    fn idle(&mut self) -> RResult<bool, RString> {
        RResult::ROk(false)
    }
}

/// Problem indices and the parameters for each, from `propose_indexed`.
pub type RIndexedProposals = Tuple2<RVec<u64>, RVec<RVec<RTensor>>>;

/// An owned [`FfiDomain`] object.
pub type FfiDomainBox = FfiDomain_TO<'static, RBox<()>>;
/// An owned [`FfiProblemSet`] object.
pub type FfiProblemSetBox = FfiProblemSet_TO<'static, RBox<()>>;
/// An owned [`FfiPlanner`] object.
pub type FfiPlannerBox = FfiPlanner_TO<'static, RBox<()>>;
/// An owned [`FfiAlgorithm`] object.
pub type FfiAlgorithmBox = FfiAlgorithm_TO<'static, RBox<()>>;
