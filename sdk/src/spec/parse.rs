//! The parser of spec strings: a recursive descent over characters, with positions
//! for its messages and a bound on the depth of nested lists.

use super::{is_name_char, is_word_char, Arg, Spec, SpecError, Value, MAX_SPEC_DEPTH};

pub(super) struct Parser<'a> {
    input: &'a str,
    chars: Vec<char>,
    pos: usize,
    /// Lists open at `pos`.
    depth: usize,
}

impl<'a> Parser<'a> {
    pub(super) fn new(input: &'a str) -> Self {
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

    pub(super) fn spec(mut self) -> Result<Spec, SpecError> {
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
