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

use crate::Error;

mod parse;
mod signature;

pub use signature::{Args, FromValue, Param, Signature};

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
        parse::Parser::new(input).spec()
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
