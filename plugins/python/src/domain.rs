//! `py[MODULE:CLASS, args...]`: the domain a Python class defines, its problems listed
//! once by a Python process, its planners each a Python process of their own.

use std::{sync::Arc, time::Duration};

use opof_sdk::{
    bail, spec::Param, util::ProblemList, Args, Domain, DomainFactory, DomainInfo, Error,
    FeatureSpec, Outcome, Parameters, Planner, PlannerCall, Problem, ProblemSet, Result, Signature,
    Spec, Split, Value,
};
use serde_json::{json, Value as Json};

use crate::{
    process::{interpreter, start_timeout, Late, PythonProcess},
    wire::{Frame, Plan, PROTOCOL},
};

/// What every worker process of a domain is told: the class and its bound arguments.
struct Setup {
    class: String,
    args: Json,
}

impl Setup {
    /// A worker that has imported the class and created the domain; `Err` with the
    /// Python error if either fails.
    fn start(&self) -> Result<(PythonProcess, Frame)> {
        let mut process = PythonProcess::start()?;
        let hello = process
            .call_within(
                &Frame::request(json!({"op": "hello", "protocol": PROTOCOL, "class": self.class})),
                start_timeout(),
            )
            .map_err(|e| self.load_error(e))?;
        process.pass_on_stderr();
        Ok((process, hello))
    }

    fn create(&self, process: &mut PythonProcess) -> Result<Frame> {
        process
            .call_within(
                &Frame::request(json!({"op": "create", "args": self.args})),
                start_timeout(),
            )
            .map_err(|e| e.context(format!("{}(...) failed", self.class)))
    }

    fn load_error(&self, e: Error) -> Error {
        let here = std::env::current_dir()
            .map(|d| d.display().to_string())
            .unwrap_or_default();
        Error::new(format!(
            "cannot load the Python domain {}: {e} (it is imported by {} from {here} and PYTHONPATH)",
            self.class,
            interpreter().display()
        ))
    }
}

/// A domain written in Python.
pub struct PythonDomain {
    info: DomainInfo,
    train: Vec<Problem>,
    test: Vec<Problem>,
    setup: Arc<Setup>,
}

impl DomainFactory for PythonDomain {
    fn signature() -> Signature {
        Signature::new(
            "py",
            "a domain written in Python: an opof_rs.Domain subclass, planned in Python worker processes",
        )
        .required(
            "class",
            "MODULE:CLASS of the opof_rs.Domain subclass, importable from the current folder or PYTHONPATH",
        )
        .rest("the class's own arguments, bound to its signature")
    }

    fn create(args: &Args) -> Result<Self> {
        let mut setup = Setup {
            class: args.get("class")?,
            args: Json::Null,
        };
        let (mut process, hello) = setup.start()?;
        let signature = signature_of(&hello.header["signature"])?;
        let bound = signature.bind(&Spec {
            name: signature.name.clone(),
            args: args.rest().to_vec(),
        })?;
        let mut kwargs = serde_json::Map::new();
        for param in &signature.params {
            kwargs.insert(
                param.name.clone(),
                json_of(&bound.get::<Value>(&param.name)?),
            );
        }
        setup.args = Json::Object(kwargs);
        let spec = args.canonical_with(bound.canonical_args());
        let created = setup.create(&mut process)?;
        let info = info_of(&created, spec, &signature)?;
        let mut list = |split: Split| -> Result<Vec<Problem>> {
            let reply = process
                .call_within(
                    &Frame::request(json!({"op": "problems", "split": split.as_str()})),
                    start_timeout(),
                )
                .map_err(|e| {
                    e.context(format!("create_problem_set(\"{}\") failed", split.as_str()))
                })?;
            let problems = (reply.header["problems"].as_array())
                .ok_or_else(|| Error::new("the Python worker sent no problem list"))?
                .iter()
                .map(|p| reply.read_problem(p))
                .collect::<Result<Vec<_>>>()?;
            check_problems(&problems, &info.features, split)?;
            Ok(problems)
        };
        let (train, test) = (list(Split::Train)?, list(Split::Test)?);
        Ok(PythonDomain {
            info,
            train,
            test,
            setup: Arc::new(setup),
        })
    }
}

impl Domain for PythonDomain {
    fn info(&self) -> DomainInfo {
        self.info.clone()
    }

    fn problem_set(&self, split: Split, seed: u64) -> Result<Box<dyn ProblemSet>> {
        let problems = match split {
            Split::Train => &self.train,
            Split::Test => &self.test,
        };
        Ok(Box::new(ProblemList::new(problems.clone(), split, seed)))
    }

    fn planner(&self) -> Result<Box<dyn Planner>> {
        let mut planner = PythonPlanner {
            process: None,
            setup: Arc::clone(&self.setup),
        };
        planner.process = Some(planner.start()?);
        Ok(Box::new(planner))
    }
}

/// The most calls a Python planner takes in one frame ([`Planner::plan_batch`]): enough
/// that a frame's fixed cost is a small share of each call's, few enough that a batch of
/// slow calls does not leave other workers idle at the end of an evaluation.
const CALLS_PER_FRAME: usize = 32;

/// A planner: a Python worker process that has called `create_planner()`. A process
/// that dies costs the call it was making; the next call starts a new one.
struct PythonPlanner {
    process: Option<PythonProcess>,
    setup: Arc<Setup>,
}

impl PythonPlanner {
    fn start(&self) -> Result<PythonProcess> {
        let (mut process, _) = self.setup.start()?;
        self.setup.create(&mut process)?;
        process
            .call_within(&Frame::request(json!({"op": "planner"})), start_timeout())
            .map_err(|e| e.context("create_planner() failed"))?;
        Ok(process)
    }
}

impl PythonPlanner {
    /// One call, killed after `limit` if given.
    fn call(
        &mut self,
        problem: &Problem,
        parameters: &Parameters,
        seed: u64,
        limit: Option<Duration>,
    ) -> Result<Outcome> {
        let mut process = match self.process.take() {
            Some(process) => process,
            None => self.start()?,
        };
        let request = Plan::one(problem, parameters, seed);
        let reply = match limit {
            None => process.call(&request),
            Some(limit) => process.call_killed_after(&request, limit).map_err(|late| match late {
                Late::Stopped => Error::new(format!(
                    "the planner took longer than the call timeout of {} s: its Python process was stopped and is restarted",
                    limit.as_secs_f64()
                )),
                Late::Failed(e) => e,
            }),
        };
        if process.is_alive() {
            self.process = Some(process);
        }
        reply?.read_outcome()
    }

    /// `calls` in one frame; `Err` where the frame as a whole failed.
    fn batch(&mut self, calls: &[PlannerCall]) -> Result<Vec<Result<Outcome>>> {
        let mut process = match self.process.take() {
            Some(process) => process,
            None => self.start()?,
        };
        let reply = process.call(&Plan::batch(calls));
        if process.is_alive() {
            self.process = Some(process);
        }
        Ok(reply?.read_outcomes(calls.len()))
    }
}

impl Planner for PythonPlanner {
    fn plan(&mut self, problem: &Problem, parameters: &Parameters, seed: u64) -> Result<Outcome> {
        self.call(problem, parameters, seed, None)
    }

    fn batch_size(&self) -> usize {
        CALLS_PER_FRAME
    }

    /// The calls in one frame each way: the process pays its wake-up and a frame's
    /// reading and writing once for the batch. Where the batch fails as a whole (its
    /// process died in one of its calls), its calls run again one by one, so that only
    /// the call that ended the process fails, as without batches.
    fn plan_batch(&mut self, calls: &[PlannerCall]) -> Vec<Result<Outcome>> {
        match self.batch(calls) {
            Ok(outcomes) => outcomes,
            Err(_) => (calls.iter())
                .map(|c| self.call(&c.problem, &c.parameters, c.seed, None))
                .collect(),
        }
    }

    /// Each call runs in this planner's own Python process, which a late call kills.
    fn keeps_time_limits(&self) -> bool {
        true
    }

    fn plan_within(
        &mut self,
        problem: &Problem,
        parameters: &Parameters,
        seed: u64,
        limit: Duration,
    ) -> Result<Outcome> {
        self.call(problem, parameters, seed, Some(limit))
    }
}

/// The SDK signature a worker's `hello` reply describes.
fn signature_of(wire: &Json) -> Result<Signature> {
    let bad = || Error::new(format!("the Python worker sent a bad signature: {wire}"));
    let mut signature = Signature::new(
        wire["name"].as_str().ok_or_else(bad)?,
        wire["doc"].as_str().unwrap_or_default(),
    );
    for param in wire["params"].as_array().ok_or_else(bad)? {
        signature.params.push(Param {
            name: param["name"].as_str().ok_or_else(bad)?.to_string(),
            default: match param["required"].as_bool() {
                Some(true) => None,
                _ => Some(value_of(&param["default"]).ok_or_else(bad)?),
            },
            doc: param["doc"].as_str().unwrap_or_default().to_string(),
            aliases: Vec::new(),
        });
    }
    Ok(signature)
}

/// The domain info a worker's `create` reply describes.
fn info_of(created: &Frame, spec: String, signature: &Signature) -> Result<DomainInfo> {
    let wire = &created.header["info"];
    let field = |name: &str| wire[name].clone();
    let bad = |what: &str, e: serde_json::Error| {
        Error::new(format!(
            "the domain's {what} are not understood ({e}): {}",
            field(what)
        ))
    };
    let parameters: Vec<opof_sdk::ParameterSpace> =
        serde_json::from_value(field("parameters")).map_err(|e| bad("parameters", e))?;
    if parameters.is_empty() {
        bail!("composite_parameter_space() returned no parameter space");
    }
    for space in &parameters {
        space.check()?;
    }
    let features = serde_json::from_value(field("features")).map_err(|e| bad("features", e))?;
    let objective_range: [f64; 2] =
        serde_json::from_value(field("objective_range")).map_err(|e| bad("objective_range", e))?;
    let defaults = match wire["defaults"].as_array() {
        None => None,
        Some(tensors) => Some(Parameters(
            tensors
                .iter()
                .map(|t| created.read_tensor(t))
                .collect::<Result<_>>()?,
        )),
    };
    let description = match wire["description"].as_str() {
        Some(d) if !d.is_empty() => d.to_string(),
        _ => signature.doc.clone(),
    };
    let info = DomainInfo {
        spec,
        description,
        parameters,
        features,
        objective_range,
        references: Vec::new(),
        defaults,
    };
    info.checked_defaults()?;
    Ok(info)
}

/// Refuses problems whose features do not have the shapes the domain declares.
fn check_problems(problems: &[Problem], features: &[FeatureSpec], split: Split) -> Result<()> {
    let declared: Vec<Vec<usize>> = features.iter().map(|f| f.kind.shape()).collect();
    for (index, problem) in problems.iter().enumerate() {
        let shapes: Vec<Vec<usize>> = problem.features.iter().map(|t| t.shape.clone()).collect();
        if shapes != declared {
            bail!(
                "problem {index} of the {} split has features of shapes {shapes:?}, but features() declares {declared:?}",
                split.as_str()
            );
        }
    }
    Ok(())
}

/// A spec value as the JSON the Python side reads.
fn json_of(value: &Value) -> Json {
    match value {
        Value::None => Json::Null,
        Value::Bool(b) => json!(b),
        Value::Int(i) => json!(i),
        Value::Float(x) => json!(x),
        Value::Str(s) => json!(s),
        Value::List(items) => Json::Array(items.iter().map(json_of).collect()),
    }
}

/// A JSON value from the Python side as a spec value.
fn value_of(json: &Json) -> Option<Value> {
    Some(match json {
        Json::Null => Value::None,
        Json::Bool(b) => Value::Bool(*b),
        Json::Number(n) => match n.as_i64() {
            Some(i) => Value::Int(i),
            None => Value::Float(n.as_f64()?),
        },
        Json::String(s) => Value::Str(s.clone()),
        Json::Array(items) => Value::List(items.iter().map(value_of).collect::<Option<_>>()?),
        Json::Object(_) => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spec_values_cross_as_json_and_back() {
        let values = [
            Value::None,
            Value::Bool(true),
            Value::Int(-3),
            Value::Float(0.25),
            Value::Str("a b".into()),
            Value::List(vec![
                Value::Int(1),
                Value::List(vec![Value::Str("x".into())]),
            ]),
        ];
        for v in values {
            assert_eq!(value_of(&json_of(&v)), Some(v));
        }
        assert_eq!(value_of(&json!({"a": 1})), None);
    }

    #[test]
    fn a_python_signature_binds_like_a_rust_one() {
        let wire = json!({"name": "Walk", "doc": "a walk", "params": [
            {"name": "size", "doc": "side", "required": true},
            {"name": "bounce", "doc": "", "required": false, "default": false},
        ]});
        let signature = signature_of(&wire).unwrap();
        assert_eq!(signature.to_string(), "Walk[size, bounce=false]");
        let e = signature
            .parse("Walk[bounce=true]")
            .unwrap_err()
            .to_string();
        assert!(e.contains("needs its parameter 'size'"), "{e}");
        assert!(signature_of(&json!({"name": 3})).is_err());
    }

    #[test]
    fn problems_must_have_the_declared_shapes() {
        let features = vec![FeatureSpec {
            name: "x".into(),
            kind: opof_sdk::FeatureKind::Flat { len: 2 },
        }];
        let problem = |n: usize| Problem {
            id: 0,
            features: vec![opof_sdk::Tensor::vector(vec![0.0; n])],
            payload: Vec::new(),
        };
        assert!(check_problems(&[problem(2)], &features, Split::Train).is_ok());
        let e = check_problems(&[problem(2), problem(3)], &features, Split::Test).unwrap_err();
        assert!(e.to_string().contains("problem 1 of the test split"), "{e}");
    }
}
