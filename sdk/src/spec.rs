//! Spec strings: `Name[arg, key=value, [list]]`.
//!
//! Every domain and algorithm is named by a spec string: `RandomWalk2D[11]`,
//! `Maze2D[21]`, `random[batch=50]`. A [`Signature`] declares the parameters a name
//! takes, with their defaults (what `opof-host list` prints); [`Signature::bind`] checks
//! a parsed [`Spec`] against it and gives [`Args`] with typed access and the canonical
//! form: required parameters positionally, then the keyword parameters that differ
//! from their defaults, in the order of the signature (`RandomWalk2D[11]`,
//! `random[batch=20]`; a name with no argument shown has no brackets).

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::{Error, Result};

/// A value in a spec string.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Value {
    /// `none`: no value.
    None,
    /// `true` or `false`.
    Bool(bool),
    /// An integer.
    Int(i64),
    /// A number with a fraction or exponent.
    Float(f64),
    /// Any other word (`LightDark`, `path/to/file.jsonl`), or a `"quoted string"`.
    Str(String),
    /// `[a, b, c]`.
    List(Vec<Value>),
}

impl Value {
    /// Interprets an unquoted word: `none`, a boolean, an integer, a float, or a string.
    pub fn from_word(word: &str) -> Value {
        match word {
            "none" => Value::None,
            "true" => Value::Bool(true),
            "false" => Value::Bool(false),
            _ => {
                // Only words that start like a number are numbers: "nan" and "inf" are words.
                let numeric = word
                    .trim_start_matches(['-', '+'])
                    .starts_with(|c: char| c.is_ascii_digit() || c == '.');
                match (numeric, word.parse::<i64>(), word.parse::<f64>()) {
                    (true, Ok(i), _) => Value::Int(i),
                    (true, _, Ok(f)) if f.is_finite() => Value::Float(f),
                    _ => Value::Str(word.to_string()),
                }
            }
        }
    }

    fn kind(&self) -> &'static str {
        match self {
            Value::None => "none",
            Value::Bool(_) => "a boolean",
            Value::Int(_) => "an integer",
            Value::Float(_) => "a number",
            Value::Str(_) => "a string",
            Value::List(_) => "a list",
        }
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::None => f.write_str("none"),
            Value::Bool(b) => write!(f, "{b}"),
            Value::Int(i) => write!(f, "{i}"),
            Value::Float(x) => write!(f, "{x:?}"),
            Value::Str(s) => {
                let bare = !s.is_empty()
                    && s.chars().all(is_word_char)
                    && Value::from_word(s) == Value::Str(s.clone());
                if bare {
                    f.write_str(s)
                } else {
                    write!(f, "\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\""))
                }
            }
            Value::List(items) => {
                f.write_str("[")?;
                for (i, item) in items.iter().enumerate() {
                    if i > 0 {
                        f.write_str(", ")?;
                    }
                    write!(f, "{item}")?;
                }
                f.write_str("]")
            }
        }
    }
}

fn is_word_char(c: char) -> bool {
    !c.is_whitespace() && !matches!(c, '[' | ']' | ',' | '=' | '"')
}

fn is_name_char(c: char) -> bool {
    c.is_alphanumeric() || matches!(c, '_' | '-' | '.')
}

/// A malformed spec string, with the character position of the fault.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SpecError {
    /// The whole input.
    pub input: String,
    /// The 0-based character index where parsing failed (the input's length at its end).
    pub position: usize,
    /// What was expected or found there.
    pub message: String,
}

impl fmt::Display for SpecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let at = if self.position >= self.input.chars().count() {
            "at the end".to_string()
        } else {
            format!("at character {}", self.position + 1)
        };
        write!(
            f,
            "malformed spec '{}': {} {at} (write it as Name[arg, key=value])",
            self.input, self.message
        )
    }
}

impl std::error::Error for SpecError {}

impl From<SpecError> for Error {
    fn from(e: SpecError) -> Self {
        Error::new(e.to_string())
    }
}

/// One argument of a spec: positional (`11`) or keyword (`batch=50`).
#[derive(Clone, Debug, PartialEq)]
pub struct Arg {
    /// The keyword, if any.
    pub key: Option<String>,
    /// The value.
    pub value: Value,
}

impl fmt::Display for Arg {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.key {
            Some(key) => write!(f, "{key}={}", self.value),
            None => write!(f, "{}", self.value),
        }
    }
}

/// A parsed spec string, not yet checked against a signature.
#[derive(Clone, Debug, PartialEq)]
pub struct Spec {
    /// The name before the brackets.
    pub name: String,
    /// The arguments, in the order written.
    pub args: Vec<Arg>,
}

impl Spec {
    /// Parses `Name`, `Name[]` or `Name[arg, key=value, [list], "quoted"]`.
    pub fn parse(input: &str) -> Result<Spec, SpecError> {
        Parser::new(input).spec()
    }
}

impl std::str::FromStr for Spec {
    type Err = SpecError;
    fn from_str(s: &str) -> Result<Self, SpecError> {
        Spec::parse(s)
    }
}

/// The deepest nesting of lists a spec may have. The parser recurses once per level,
/// so without a bound a long run of `[` would overflow the stack; no domain or
/// algorithm takes more than a list of lists.
pub const MAX_SPEC_DEPTH: usize = 32;

struct Parser<'a> {
    input: &'a str,
    chars: Vec<char>,
    pos: usize,
    /// Lists open at `pos`.
    depth: usize,
}

impl<'a> Parser<'a> {
    fn new(input: &'a str) -> Self {
        Parser {
            input,
            chars: input.chars().collect(),
            pos: 0,
            depth: 0,
        }
    }

    fn fail<T>(&self, message: impl Into<String>) -> Result<T, SpecError> {
        Err(SpecError {
            input: self.input.to_string(),
            position: self.pos,
            message: message.into(),
        })
    }

    fn peek(&self) -> Option<char> {
        self.chars.get(self.pos).copied()
    }

    fn skip_space(&mut self) {
        while self.peek().is_some_and(char::is_whitespace) {
            self.pos += 1;
        }
    }

    fn spec(mut self) -> Result<Spec, SpecError> {
        self.skip_space();
        let start = self.pos;
        while self.peek().is_some_and(is_name_char) {
            self.pos += 1;
        }
        if self.pos == start {
            return match self.peek() {
                None => self.fail("expected a name"),
                Some(c) => self.fail(format!("expected a name, found '{c}'")),
            };
        }
        let name: String = self.chars[start..self.pos].iter().collect();
        self.skip_space();
        let mut args = Vec::new();
        if self.peek() == Some('[') {
            self.pos += 1;
            args = self.args()?;
        }
        self.skip_space();
        if let Some(c) = self.peek() {
            return self.fail(format!("unexpected '{c}' after the spec"));
        }
        Ok(Spec { name, args })
    }

    /// Arguments after the opening bracket, up to and including the closing one.
    fn args(&mut self) -> Result<Vec<Arg>, SpecError> {
        let mut args = Vec::new();
        loop {
            self.skip_space();
            if self.peek() == Some(']') {
                self.pos += 1;
                return Ok(args);
            }
            args.push(self.arg()?);
            self.skip_space();
            match self.peek() {
                Some(',') => self.pos += 1,
                Some(']') => {}
                Some(c) => return self.fail(format!("expected ',' or ']', found '{c}'")),
                None => return self.fail("missing ']'"),
            }
        }
    }

    fn arg(&mut self) -> Result<Arg, SpecError> {
        let start = self.pos;
        let value = self.value()?;
        self.skip_space();
        if self.peek() != Some('=') {
            return Ok(Arg { key: None, value });
        }
        let key = match value {
            Value::Str(ref s) if s.chars().all(is_name_char) => s.clone(),
            _ => {
                self.pos = start;
                return self.fail("a keyword must be a plain name");
            }
        };
        self.pos += 1;
        self.skip_space();
        let value = self.value()?;
        Ok(Arg {
            key: Some(key),
            value,
        })
    }

    fn value(&mut self) -> Result<Value, SpecError> {
        match self.peek() {
            Some('[') => {
                if self.depth == MAX_SPEC_DEPTH {
                    return self.fail(format!("lists nested deeper than {MAX_SPEC_DEPTH} levels"));
                }
                self.pos += 1;
                self.depth += 1;
                let args = self.args()?;
                self.depth -= 1;
                let mut items = Vec::new();
                for arg in args {
                    if arg.key.is_some() {
                        return self.fail("a list cannot hold key=value items");
                    }
                    items.push(arg.value);
                }
                Ok(Value::List(items))
            }
            Some('"') => {
                self.pos += 1;
                let mut s = String::new();
                loop {
                    match self.peek() {
                        None => return self.fail("unterminated string"),
                        Some('"') => {
                            self.pos += 1;
                            return Ok(Value::Str(s));
                        }
                        Some('\\') if self.pos + 1 < self.chars.len() => {
                            s.push(self.chars[self.pos + 1]);
                            self.pos += 2;
                        }
                        Some(c) => {
                            s.push(c);
                            self.pos += 1;
                        }
                    }
                }
            }
            _ => {
                let start = self.pos;
                while self.peek().is_some_and(is_word_char) {
                    self.pos += 1;
                }
                if self.pos == start {
                    return match self.peek() {
                        None => self.fail("missing ']'"),
                        Some(c) => self.fail(format!("expected a value, found '{c}'")),
                    };
                }
                let word: String = self.chars[start..self.pos].iter().collect();
                Ok(Value::from_word(&word))
            }
        }
    }
}

/// One declared parameter of a signature.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Param {
    /// Its name, used as the keyword.
    pub name: String,
    /// Its default; `None` makes it required.
    pub default: Option<Value>,
    /// One line on what it does.
    pub doc: String,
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
        });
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
                Some(key) => self.params.iter().any(|p| &p.name == key),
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
                Some(key) => match self.params.iter().position(|p| &p.name == key) {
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
    fn parses_nested_lists_keywords_and_strings() {
        let spec = Spec::parse(r#"Demo[11, rate=1e-3, list=[1, [2, x]], data="a b"]"#).unwrap();
        assert_eq!(spec.name, "Demo");
        assert_eq!(spec.args.len(), 4);
        assert_eq!(spec.args[1].value, Value::Float(1e-3));
        assert_eq!(
            spec.args[2].value,
            Value::List(vec![
                Value::Int(1),
                Value::List(vec![Value::Int(2), Value::Str("x".into())])
            ])
        );
        assert_eq!(spec.args[3].value, Value::Str("a b".into()));
        assert_eq!(Value::from_word("nan"), Value::Str("nan".into()));
        assert_eq!(Value::from_word("-.5"), Value::Float(-0.5));
        assert_eq!(Value::from_word("1e999"), Value::Str("1e999".into()));
    }

    #[test]
    fn errors_point_at_the_offending_character() {
        let e = Spec::parse("RandomWalk2D[11").unwrap_err();
        assert_eq!(e.position, 15);
        assert_eq!(
            e.to_string(),
            "malformed spec 'RandomWalk2D[11': missing ']' at the end (write it as Name[arg, key=value])"
        );
        let e = Spec::parse("Maze2D[5 7]").unwrap_err();
        assert_eq!(
            (e.position, e.message.as_str()),
            (9, "expected ',' or ']', found '7'")
        );
        assert_eq!(Spec::parse("Maze2D[5]]").unwrap_err().position, 9);
        assert_eq!(Spec::parse("[5]").unwrap_err().position, 0);
        assert_eq!(Spec::parse("X[a=]").unwrap_err().position, 4);
    }

    #[test]
    fn nesting_is_bounded() {
        let deep = |n: usize| format!("A[{}{}]", "[".repeat(n), "]".repeat(n));
        assert!(Spec::parse(&deep(MAX_SPEC_DEPTH)).is_ok());
        let err = Spec::parse(&deep(MAX_SPEC_DEPTH + 1)).unwrap_err();
        assert!(
            err.to_string()
                .contains("lists nested deeper than 32 levels"),
            "{err}"
        );
        // Deep enough to overflow the stack of an unbounded parser.
        assert!(Spec::parse(&deep(20_000)).is_err());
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
            "Demo[5, rate=2, data=x.jsonl]"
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
