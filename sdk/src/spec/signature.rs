//! Signatures: the parameters a name takes, binding a parsed spec to them, and typed
//! access to the bound values.

use std::fmt;

use serde::{Deserialize, Serialize};

use super::{Arg, Spec, Value};
use crate::{Error, Result};

/// One declared parameter of a signature.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Param {
    /// Its name, used as the keyword.
    pub name: String,
    /// Its default; `None` makes it required.
    pub default: Option<Value>,
    /// One line on what it does.
    pub doc: String,
    /// Older names it is still bound by ([`Signature::alias`]); the canonical form
    /// writes [`name`](Self::name).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub aliases: Vec<String>,
}

impl Param {
    /// Whether `key` names this parameter (its name or an alias).
    fn is_named(&self, key: &str) -> bool {
        self.name == key || self.aliases.iter().any(|a| a == key)
    }
}

/// The parameters a domain or algorithm name takes, in order.
///
/// ```
/// use opof_sdk::{Signature, Spec, Value};
/// let sig = Signature::new("RandomWalk2D", "a random walk on a grid")
///     .required("size", "side of the board")
///     .optional("bounce", Value::Bool(false), "stay in place on an illegal move");
/// assert_eq!(sig.to_string(), "RandomWalk2D[size, bounce=false]");
/// let args = sig.bind(&Spec::parse("RandomWalk2D[ 11 ]").unwrap()).unwrap();
/// assert_eq!(args.get::<usize>("size").unwrap(), 11);
/// assert_eq!(args.canonical(), "RandomWalk2D[11]");
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Signature {
    /// The name.
    pub name: String,
    /// One line on what it is.
    pub doc: String,
    /// The parameters, in positional order.
    pub params: Vec<Param>,
    /// What further arguments are, if the signature takes them ([`Signature::rest`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rest: Option<String>,
}

impl Signature {
    /// A signature with no parameters yet.
    pub fn new(name: impl Into<String>, doc: impl Into<String>) -> Self {
        Signature {
            name: name.into(),
            doc: doc.into(),
            params: Vec::new(),
            rest: None,
        }
    }

    /// Adds a required parameter.
    pub fn required(mut self, name: impl Into<String>, doc: impl Into<String>) -> Self {
        self.params.push(Param {
            name: name.into(),
            default: None,
            doc: doc.into(),
            aliases: Vec::new(),
        });
        self
    }

    /// Adds a parameter with a default.
    pub fn optional(
        mut self,
        name: impl Into<String>,
        default: Value,
        doc: impl Into<String>,
    ) -> Self {
        self.params.push(Param {
            name: name.into(),
            default: Some(default),
            doc: doc.into(),
            aliases: Vec::new(),
        });
        self
    }

    /// Lets the parameter added last also be given by `old`, a name it had before, so
    /// that specs written with it (a run's `config.json`) still bind; the canonical form
    /// writes the current name.
    ///
    /// # Panics
    /// If no parameter has been added yet: a signature is built once, by its plugin.
    pub fn alias(mut self, old: impl Into<String>) -> Self {
        let last = (self.params.last_mut()).expect("Signature::alias follows a parameter");
        last.aliases.push(old.into());
        self
    }

    /// Takes further arguments after the declared ones, positional or keyword, which
    /// [`Args::rest`] hands on unbound: for a domain that runs another's code with its
    /// own signature (`py[module:Class, 11, bounce=true]`). `doc` says what they are.
    pub fn rest(mut self, doc: impl Into<String>) -> Self {
        self.rest = Some(doc.into());
        self
    }

    /// Checks `spec` against this signature: the name, positional arguments in
    /// order, keywords by name, required ones present, none twice. With
    /// [`rest`](Self::rest), arguments beyond the declared ones are kept, in order, in
    /// [`Args::rest`].
    pub fn bind(&self, spec: &Spec) -> Result<Args> {
        if spec.name != self.name {
            crate::bail!("expected a spec for {}, got '{}'", self.name, spec.name);
        }
        let mut values: Vec<Option<Value>> = vec![None; self.params.len()];
        let mut rest = Vec::new();
        let mut positional = 0;
        for arg in &spec.args {
            let declared = match &arg.key {
                None => positional < self.params.len(),
                Some(key) => self.params.iter().any(|p| p.is_named(key)),
            };
            if !declared && self.rest.is_some() {
                rest.push(arg.clone());
                continue;
            }
            let index = match &arg.key {
                None => {
                    if positional >= self.params.len() {
                        crate::bail!(
                            "{} takes at most {} argument(s), got more: the signature is {self}",
                            self.name,
                            self.params.len()
                        );
                    }
                    positional += 1;
                    positional - 1
                }
                Some(key) => match self.params.iter().position(|p| p.is_named(key)) {
                    Some(i) => i,
                    None => crate::bail!(
                        "{} has no parameter '{key}': the signature is {self}",
                        self.name
                    ),
                },
            };
            if values[index].is_some() {
                crate::bail!(
                    "parameter '{}' of {} is given twice",
                    self.params[index].name,
                    self.name
                );
            }
            values[index] = Some(arg.value.clone());
        }
        let mut bound = Vec::with_capacity(self.params.len());
        for (param, value) in self.params.iter().zip(values) {
            let value = match (value, &param.default) {
                (Some(v), _) => v,
                (None, Some(d)) => d.clone(),
                (None, None) => crate::bail!(
                    "{} needs its parameter '{}' ({}): the signature is {self}",
                    self.name,
                    param.name,
                    param.doc
                ),
            };
            // A whole number for a parameter whose default is a float is that float:
            // `rate=1` binds, prints and compares as `rate=1.0`.
            let value = match (value, &param.default) {
                (Value::Int(i), Some(Value::Float(_))) => Value::Float(i as f64),
                (v, _) => v,
            };
            bound.push(BoundArg {
                name: param.name.clone(),
                required: param.default.is_none(),
                differs: param.default.as_ref().is_some_and(|d| d != &value),
                value,
            });
        }
        Ok(Args {
            name: self.name.clone(),
            args: bound,
            rest,
        })
    }

    /// Parses `input` and binds it.
    pub fn parse(&self, input: &str) -> Result<Args> {
        self.bind(&Spec::parse(input)?)
    }
}

impl fmt::Display for Signature {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name)?;
        if self.params.is_empty() && self.rest.is_none() {
            return Ok(());
        }
        let mut parts: Vec<String> = (self.params.iter())
            .map(|p| match &p.default {
                None => p.name.clone(),
                Some(d) => format!("{}={d}", p.name),
            })
            .collect();
        if self.rest.is_some() {
            parts.push("...".into());
        }
        write!(f, "[{}]", parts.join(", "))
    }
}

#[derive(Clone, Debug, PartialEq)]
struct BoundArg {
    name: String,
    value: Value,
    required: bool,
    differs: bool,
}

/// A spec checked against its signature: every parameter has a value.
#[derive(Clone, Debug, PartialEq)]
pub struct Args {
    name: String,
    args: Vec<BoundArg>,
    rest: Vec<Arg>,
}

impl Args {
    /// The name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The value of a parameter, converted to `T`.
    pub fn get<T: FromValue>(&self, param: &str) -> Result<T> {
        let arg =
            self.args.iter().find(|a| a.name == param).ok_or_else(|| {
                Error::new(format!("{} declares no parameter '{param}'", self.name))
            })?;
        T::from_value(&arg.value).ok_or_else(|| {
            Error::new(format!(
                "parameter '{param}' of {} must be {}, got {} '{}'",
                self.name,
                T::EXPECTED,
                arg.value.kind(),
                arg.value
            ))
        })
    }

    /// The arguments beyond the declared ones, as written, for a signature that takes
    /// them ([`Signature::rest`]); empty otherwise.
    pub fn rest(&self) -> &[Arg] {
        &self.rest
    }

    /// The canonical form: required parameters positionally, then the keyword
    /// parameters that differ from their defaults, in signature order, then the
    /// [`rest`](Self::rest) as written.
    pub fn canonical(&self) -> String {
        self.canonical_with(self.rest.iter().map(Arg::to_string).collect())
    }

    /// The canonical form with `rest` in place of the further arguments: for a domain
    /// that binds them to a signature of its own and writes that binding's canonical
    /// arguments instead ([`Args::canonical_args`]).
    pub fn canonical_with(&self, rest: Vec<String>) -> String {
        let mut parts = self.canonical_args();
        parts.extend(rest);
        if parts.is_empty() {
            self.name.clone()
        } else {
            format!("{}[{}]", self.name, parts.join(", "))
        }
    }

    /// The declared parameters whose values differ between `self` and `other`, bound
    /// to the same signature: each name with its value here and in `other`, in
    /// signature order. A parameter one of them lacks counts as differing only if the
    /// other has it.
    pub fn differences<'a>(&'a self, other: &'a Args) -> Vec<(&'a str, &'a Value, &'a Value)> {
        (self.args.iter())
            .filter_map(|a| {
                let b = other.args.iter().find(|b| b.name == a.name)?;
                (a.value != b.value).then_some((a.name.as_str(), &a.value, &b.value))
            })
            .collect()
    }

    /// The declared arguments of the canonical form, each as written there.
    pub fn canonical_args(&self) -> Vec<String> {
        let mut parts = Vec::new();
        for a in &self.args {
            if a.required {
                parts.push(a.value.to_string());
            } else if a.differs {
                parts.push(format!("{}={}", a.name, a.value));
            }
        }
        parts
    }
}

/// Conversion from a spec [`Value`] to a Rust type, for [`Args::get`].
pub trait FromValue: Sized {
    /// What the error message says was expected ("an integer").
    const EXPECTED: &'static str;
    /// Converts, or `None` if the value has the wrong kind or range.
    fn from_value(value: &Value) -> Option<Self>;
}

macro_rules! from_value_int {
    ($($t:ty),*) => {$(
        impl FromValue for $t {
            const EXPECTED: &'static str = concat!("an integer (", stringify!($t), ")");
            fn from_value(value: &Value) -> Option<Self> {
                match value {
                    Value::Int(i) => <$t>::try_from(*i).ok(),
                    _ => None,
                }
            }
        }
    )*};
}
from_value_int!(i32, i64, u32, u64, usize);

impl FromValue for f64 {
    const EXPECTED: &'static str = "a number";
    fn from_value(value: &Value) -> Option<Self> {
        match value {
            Value::Int(i) => Some(*i as f64),
            Value::Float(x) => Some(*x),
            _ => None,
        }
    }
}

impl FromValue for f32 {
    const EXPECTED: &'static str = "a number";
    fn from_value(value: &Value) -> Option<Self> {
        f64::from_value(value).map(|x| x as f32)
    }
}

impl FromValue for bool {
    const EXPECTED: &'static str = "true or false";
    fn from_value(value: &Value) -> Option<Self> {
        match value {
            Value::Bool(b) => Some(*b),
            _ => None,
        }
    }
}

impl FromValue for Value {
    const EXPECTED: &'static str = "a value";
    fn from_value(value: &Value) -> Option<Self> {
        Some(value.clone())
    }
}

impl FromValue for String {
    const EXPECTED: &'static str = "a string";
    fn from_value(value: &Value) -> Option<Self> {
        match value {
            Value::Str(s) => Some(s.clone()),
            Value::Int(_) | Value::Float(_) | Value::Bool(_) => Some(value.to_string()),
            _ => None,
        }
    }
}

impl<T: FromValue> FromValue for Option<T> {
    const EXPECTED: &'static str = T::EXPECTED;
    fn from_value(value: &Value) -> Option<Self> {
        match value {
            Value::None => Some(None),
            v => T::from_value(v).map(Some),
        }
    }
}

impl<T: FromValue> FromValue for Vec<T> {
    const EXPECTED: &'static str = "a list";
    fn from_value(value: &Value) -> Option<Self> {
        match value {
            Value::List(items) => items.iter().map(T::from_value).collect(),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sig() -> Signature {
        Signature::new("Demo", "a demo")
            .required("size", "side")
            .optional("rate", Value::Float(0.5), "a rate")
            .optional("data", Value::None, "a file")
            .optional("list", Value::List(vec![]), "a list")
    }

    #[test]
    fn a_whole_number_for_a_float_parameter_is_that_float() {
        let s = sig();
        assert_eq!(
            s.parse("Demo[5, rate=1]").unwrap().canonical(),
            "Demo[5, rate=1.0]"
        );
        assert_eq!(
            s.parse("Demo[5, rate=1]").unwrap(),
            s.parse("Demo[5, rate=1.0]").unwrap()
        );
        let halfway = Signature::new("Half", "h").optional("rate", Value::Float(1.0), "r");
        assert_eq!(halfway.parse("Half[rate=1]").unwrap().canonical(), "Half");
    }

    #[test]
    fn differences_name_each_parameter_whose_values_differ() {
        let s = sig();
        let (a, b) = (
            s.parse("Demo[5, rate=0.5]").unwrap(),
            s.parse("Demo[5, rate=2, data=x]").unwrap(),
        );
        let names: Vec<String> = (a.differences(&b).iter())
            .map(|(name, here, there)| format!("{name}: {here} / {there}"))
            .collect();
        assert_eq!(names, ["rate: 0.5 / 2.0", "data: none / x"]);
        assert!(a.differences(&a).is_empty());
    }

    #[test]
    fn canonical_form_drops_defaults_and_spaces() {
        let s = sig();
        assert_eq!(s.parse("Demo[ 11 ]").unwrap().canonical(), "Demo[11]");
        assert_eq!(
            s.parse("Demo[11, rate=0.5]").unwrap().canonical(),
            "Demo[11]"
        );
        assert_eq!(
            s.parse("Demo[data=x.jsonl, size=5, rate=2]")
                .unwrap()
                .canonical(),
            "Demo[5, rate=2.0, data=x.jsonl]"
        );
        assert_eq!(
            s.parse(r#"Demo[5, data="a b"]"#).unwrap().canonical(),
            r#"Demo[5, data="a b"]"#
        );
        let no_args = Signature::new("random", "r");
        assert_eq!(no_args.parse("random[]").unwrap().canonical(), "random");
        assert_eq!(s.to_string(), "Demo[size, rate=0.5, data=none, list=[]]");
    }

    #[test]
    fn canonical_form_parses_back_to_itself() {
        let s = sig();
        for input in [
            "Demo[3, rate=0.25, list=[1, \"x y\", true]]",
            "Demo[-4, data=\"1\"]",
        ] {
            let canonical = s.parse(input).unwrap().canonical();
            assert_eq!(s.parse(&canonical).unwrap().canonical(), canonical);
        }
    }

    #[test]
    fn a_renamed_parameter_binds_by_its_old_name_and_writes_the_new() {
        let s = Signature::new("gc", "g")
            .optional("replay_batch", Value::Int(64), "rows per step")
            .alias("batch");
        let old = s.parse("gc[batch=32]").unwrap();
        assert_eq!(old.get::<usize>("replay_batch").unwrap(), 32);
        assert_eq!(old.canonical(), "gc[replay_batch=32]");
        assert_eq!(s.parse("gc[replay_batch=32]").unwrap(), old);
        let twice = s.parse("gc[batch=32, replay_batch=16]").unwrap_err();
        assert!(twice
            .to_string()
            .contains("'replay_batch' of gc is given twice"));
        let back: Signature = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
        assert_eq!(back, s);
    }

    #[test]
    fn signatures_survive_json() {
        let s = sig();
        let back: Signature = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
        assert_eq!(back, s);
    }

    #[test]
    fn binding_reports_what_is_wrong() {
        let s = sig();
        let msg = |input: &str| s.parse(input).unwrap_err().to_string();
        assert!(msg("Demo").contains("needs its parameter 'size'"));
        assert!(msg("Demo[1, 2, none, [], 5]").contains("at most 4"));
        assert!(msg("Demo[1, speed=2]").contains("no parameter 'speed'"));
        assert!(msg("Demo[1, size=2]").contains("given twice"));
        let args = s.parse("Demo[abc]").unwrap();
        assert_eq!(
            args.get::<usize>("size").unwrap_err().to_string(),
            "parameter 'size' of Demo must be an integer (usize), got a string 'abc'"
        );
        assert!(s.parse("Demo[-1]").unwrap().get::<usize>("size").is_err());
        assert_eq!(
            s.parse("Demo[1]")
                .unwrap()
                .get::<Option<String>>("data")
                .unwrap(),
            None
        );
    }

    #[test]
    fn a_signature_with_a_rest_keeps_what_it_does_not_declare() {
        let s = Signature::new("py", "a Python domain")
            .required("class", "MODULE:CLASS")
            .rest("the class's own arguments");
        assert_eq!(s.to_string(), "py[class, ...]");
        let args = s.parse("py[grid:Walk, 11, bounce=true]").unwrap();
        assert_eq!(args.get::<String>("class").unwrap(), "grid:Walk");
        let rest: Vec<String> = args.rest().iter().map(|a| a.to_string()).collect();
        assert_eq!(rest, ["11", "bounce=true"]);
        assert_eq!(args.canonical(), "py[grid:Walk, 11, bounce=true]");
        assert_eq!(args.canonical_with(vec!["12".into()]), "py[grid:Walk, 12]");
        let json = serde_json::to_string(&s).unwrap();
        assert_eq!(serde_json::from_str::<Signature>(&json).unwrap(), s);
        // Without a rest, the same arguments are refused.
        let plain = Signature::new("py", "").required("class", "");
        assert!(plain.parse("py[grid:Walk, 11]").is_err());
        assert!(plain.parse("py[grid:Walk, bounce=true]").is_err());
        assert!(plain.to_string() == "py[class]");
    }
}
