//! The error type every SDK call and plugin method returns.

use std::fmt;

/// An error with a one-line, human-readable message.
///
/// Messages say what was wrong and, where possible, what to do about it. They cross
/// the plugin boundary as plain strings, so an error raised in a plugin reaches the
/// user unchanged.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    message: String,
}

/// `Result` with the SDK's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// Creates an error from a message.
    pub fn new(message: impl Into<String>) -> Self {
        Error {
            message: message.into(),
        }
    }

    /// The message.
    pub fn message(&self) -> &str {
        &self.message
    }

    /// Prefixes the message with context: `"{context}: {message}"`.
    pub fn context(self, context: impl fmt::Display) -> Self {
        Error::new(format!("{context}: {}", self.message))
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Error {}

impl From<String> for Error {
    fn from(message: String) -> Self {
        Error::new(message)
    }
}

impl From<&str> for Error {
    fn from(message: &str) -> Self {
        Error::new(message)
    }
}

/// Returns early with an [`Error`] built from a format string.
///
/// ```
/// fn check(size: usize) -> opof_sdk::Result<()> {
///     if size % 2 == 0 {
///         opof_sdk::bail!("size must be odd, got {size}");
///     }
///     Ok(())
/// }
/// assert!(check(4).is_err());
/// ```
#[macro_export]
macro_rules! bail {
    ($($arg:tt)*) => {
        return ::core::result::Result::Err($crate::Error::new(format!($($arg)*)))
    };
}
