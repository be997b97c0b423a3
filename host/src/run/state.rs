//! The host's state of a run: what a checkpoint restores and the summary reports.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// One evaluation of a generator on the test problems.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// Training planner calls done when it was taken.
    pub calls: u64,
    /// Run wall-clock seconds when it was taken.
    #[serde(deserialize_with = "number::f64_or_nan")]
    pub wall_s: f64,
    /// Mean objective over the test problems (a failed call counts as the domain's
    /// worst objective).
    #[serde(deserialize_with = "number::f64_or_nan")]
    pub objective: f64,
    /// Mean of each metric over the calls that reported it, plus `failures`.
    #[serde(deserialize_with = "number::map_or_nan")]
    pub metrics: BTreeMap<String, f64>,
}

/// The host's side of a run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct HostState {
    /// Training planner calls done.
    pub calls: u64,
    /// Of those, calls whose planner failed.
    pub failed_calls: u64,
    /// Segments (stretches between evaluations) done; seeds the next segment's problem sets.
    pub segment: u64,
    /// Wall-clock seconds spent, over every session of the run.
    #[serde(deserialize_with = "number::f64_or_nan")]
    pub wall_s: f64,
    /// Every evaluation, in order.
    pub evals: Vec<Evaluation>,
    /// Uniform random parameters on the same test problems.
    pub baseline: Option<Evaluation>,
    /// The domain's default parameters on the same test problems, if it declares them.
    #[serde(default)]
    pub defaults: Option<Evaluation>,
    /// The algorithm's last diagnostics.
    #[serde(deserialize_with = "number::pairs_or_nan")]
    pub diagnostics: Vec<(String, f64)>,
    /// The first [`FAILURES_KEPT`] failed training calls: proposal number and message.
    #[serde(default)]
    pub failures: Vec<(u64, String)>,
    /// Where the learner's time went while training calls ran.
    #[serde(default)]
    pub learner: LearnerTime,
    /// The reasons of failed training calls, by kind.
    #[serde(default)]
    pub failure_reasons: FailureKinds,
}

/// Failure messages counted by kind: grouped by their text with numbers masked
/// ([`reason_kind`]), each with how often it occurred and its first message (at most
/// [`REASONS_KEPT`] kinds; the others are counted under [`OTHER_REASONS`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct FailureKinds(BTreeMap<String, (u64, String)>);

impl FailureKinds {
    /// Counts one failure with its `message`.
    pub fn count(&mut self, message: &str) {
        self.add(reason_kind(message), 1, message);
    }

    fn add(&mut self, kind: String, n: u64, first: &str) {
        let key = match self.0.contains_key(&kind) || self.0.len() < REASONS_KEPT {
            true => kind,
            false => OTHER_REASONS.to_string(),
        };
        let entry = self.0.entry(key).or_insert_with(|| (0, first.to_string()));
        entry.0 += n;
    }

    /// Adds the counts of `other`.
    pub fn merge(&mut self, other: FailureKinds) {
        for (kind, (n, first)) in other.0 {
            self.add(kind, n, &first);
        }
    }

    /// The number of kinds counted (the kinds beyond [`REASONS_KEPT`] as one).
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Whether nothing was counted.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The most frequent kinds, most frequent first: the first message of each and how
    /// often the kind occurred.
    pub fn frequent(&self, count: usize) -> Vec<(&str, u64)> {
        let mut reasons: Vec<(&str, u64)> = (self.0.iter())
            .map(|(kind, (n, first))| {
                let shown = if kind == OTHER_REASONS { kind } else { first };
                (shown.as_str(), *n)
            })
            .collect();
        reasons.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(b.0)));
        reasons.truncate(count);
        reasons
    }

    /// The [`REASONS_SHOWN`] most frequent kinds as one phrase: `3 × first message; ...`.
    pub fn summary(&self) -> String {
        let reasons: Vec<String> = (self.frequent(REASONS_SHOWN).into_iter())
            .map(|(reason, n)| format!("{n} × {reason}"))
            .collect();
        reasons.join("; ")
    }
}

/// A failure message with every run of digits replaced by `#`: messages that differ
/// only in a call number, a line or a value are one kind of failure.
pub fn reason_kind(message: &str) -> String {
    let mut kind = String::with_capacity(message.len());
    for c in message.chars() {
        if !c.is_ascii_digit() {
            kind.push(c);
        } else if !kind.ends_with('#') {
            kind.push('#');
        }
    }
    kind
}

/// Distinct failure reasons counted by name.
pub const REASONS_KEPT: usize = 32;
/// The key the reasons beyond [`REASONS_KEPT`] are counted under.
pub const OTHER_REASONS: &str = "(other reasons)";
/// Reasons the end of a run prints.
const REASONS_SHOWN: usize = 3;

impl HostState {
    /// Counts a failed training call of `proposal` with its planner's `message`.
    pub fn count_failure(&mut self, proposal: u64, message: &str) {
        self.failed_calls += 1;
        if self.failures.len() < FAILURES_KEPT {
            self.failures.push((proposal, message.to_string()));
        }
        self.failure_reasons.count(message);
    }

    /// One line on the failed training calls, with the most frequent reasons; `None`
    /// when none failed.
    pub fn failure_report(&self) -> Option<String> {
        if self.failed_calls == 0 {
            return None;
        }
        Some(format!(
            "{} of {} training calls failed; most often: {}",
            self.failed_calls,
            self.calls,
            self.failure_reasons.summary()
        ))
    }
}

/// Where the learner's time went during training segments, over every session: what
/// is not counted here it spent proposing and learning from results.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LearnerTime {
    /// Seconds it waited with nothing to do for a result or an ask.
    #[serde(deserialize_with = "number::f64_or_nan")]
    pub waiting_s: f64,
    /// Seconds it spent on the algorithm's idle work (`Algorithm::idle`) while calls
    /// ran.
    #[serde(deserialize_with = "number::f64_or_nan")]
    pub idle_work_s: f64,
}

/// Reading numbers back from JSON, which has no NaN or infinity: serde_json writes
/// them as `null`, and these read `null` as NaN, so that every file the host writes
/// (an algorithm's diagnostics may be NaN) is readable by the host.
pub mod number {
    use std::collections::BTreeMap;

    use serde::{Deserialize, Deserializer};

    /// A number, or `null` as NaN.
    pub fn f64_or_nan<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
    }

    /// Named numbers, `null` as NaN.
    pub fn pairs_or_nan<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<(String, f64)>, D::Error> {
        let pairs = Vec::<(String, Option<f64>)>::deserialize(d)?;
        Ok(pairs
            .into_iter()
            .map(|(k, v)| (k, v.unwrap_or(f64::NAN)))
            .collect())
    }

    /// A map of numbers, `null` as NaN.
    pub fn map_or_nan<'de, D: Deserializer<'de>>(d: D) -> Result<BTreeMap<String, f64>, D::Error> {
        let map = BTreeMap::<String, Option<f64>>::deserialize(d)?;
        Ok(map
            .into_iter()
            .map(|(k, v)| (k, v.unwrap_or(f64::NAN)))
            .collect())
    }
}

/// How many failed calls a run keeps the message of.
pub const FAILURES_KEPT: usize = 10;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failures_are_counted_by_reason_and_reported_most_frequent_first() {
        let mut state = HostState {
            calls: 10,
            ..HostState::default()
        };
        assert_eq!(state.failure_report(), None);
        let reasons = [
            (1, "b on call 1"),
            (2, "a"),
            (3, "b on call 3"),
            (4, "c"),
            (5, "b on call 15"),
            (6, "a"),
        ];
        for (proposal, reason) in reasons {
            state.count_failure(proposal, reason);
        }
        assert_eq!(state.failed_calls, 6);
        // Messages that differ in a number are one kind, shown by its first message.
        assert_eq!(
            reason_kind("b on call 15 at x.rs:101"),
            "b on call # at x.rs:#"
        );
        assert_eq!(
            state.failure_reasons.frequent(2),
            vec![("b on call 1", 3), ("a", 2)]
        );
        assert_eq!(
            state.failure_report().unwrap(),
            "6 of 10 training calls failed; most often: 3 × b on call 1; 2 × a; 1 × c"
        );
        // Beyond the kinds kept, the rest share one count.
        for k in 0..REASONS_KEPT {
            state.count_failure(100, &format!("r{}", "x".repeat(k)));
        }
        assert_eq!(state.failure_reasons.len(), REASONS_KEPT + 1);
        assert_eq!(state.failure_reasons.0[OTHER_REASONS].0, 3);
        assert_eq!(state.failures.len(), FAILURES_KEPT);
        // Counts from elsewhere (a probe's workers) add up by kind.
        let mut other = FailureKinds::default();
        other.count("b on call 99");
        let mut merged = FailureKinds::default();
        merged.count("b on call 2");
        merged.merge(other);
        assert_eq!(merged.frequent(1), vec![("b on call 2", 2)]);
    }

    #[test]
    fn non_finite_numbers_written_as_null_read_back_as_nan() {
        let state = HostState {
            wall_s: 2.5,
            diagnostics: vec![("loss".into(), f64::NAN), ("alpha".into(), 0.5)],
            evals: vec![Evaluation {
                calls: 10,
                wall_s: 1.0,
                objective: f64::NEG_INFINITY,
                metrics: [("steps".to_string(), f64::NAN)].into(),
            }],
            ..HostState::default()
        };
        let json = serde_json::to_string(&state).unwrap();
        assert!(json.contains("[\"loss\",null]"), "{json}");
        let back: HostState = serde_json::from_str(&json).unwrap();
        assert!(back.diagnostics[0].1.is_nan());
        assert_eq!(back.diagnostics[1], ("alpha".to_string(), 0.5));
        assert!(back.evals[0].objective.is_nan());
        assert!(back.evals[0].metrics["steps"].is_nan());
        assert_eq!(back.wall_s, 2.5);
    }
}
