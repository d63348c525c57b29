//! The one error type of the description: which field, and why.

use std::fmt;

/// A rejected gearbox description. `field` is a dotted path such as `stage[0].sun_teeth`
/// (or the file name for I/O and syntax errors); `reason` says what is wrong with it.
#[derive(Debug, Clone, PartialEq)]
pub struct DescriptionError {
    pub field: String,
    pub reason: String,
}

impl DescriptionError {
    pub fn new(field: impl Into<String>, reason: impl Into<String>) -> Self {
        DescriptionError {
            field: field.into(),
            reason: reason.into(),
        }
    }

    /// A syntax or type error of the TOML text: the field path where serde was when it failed
    /// ("TOML" when it had not entered a table), the parser's message, the line and column.
    pub(super) fn parse(text: &str, path: String, e: &toml::de::Error) -> Self {
        let at = e
            .span()
            .map(|s| {
                let before = &text[..s.start.min(text.len())];
                let line = before.matches('\n').count() + 1;
                let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
                format!(" (line {line}, column {column})")
            })
            .unwrap_or_default();
        let message = shorten(e.message().trim_end());
        let field = if path.is_empty() || path == "." {
            "TOML".to_string()
        } else {
            shorten(&path)
        };
        DescriptionError::new(field, format!("{message}{at}"))
    }

    /// The same error, with a file name in front of the field.
    pub fn in_file(mut self, file: &std::path::Path) -> Self {
        self.field = format!("{}: {}", file.display(), self.field);
        self
    }
}

/// Longest key path or parser message kept, bytes: both quote the file's keys, which may be of
/// any length (a 900 kB unknown key, issue 14); the start names it well enough.
const MAX_QUOTED_BYTES: usize = 200;

/// `text` cut at a character boundary to at most `MAX_QUOTED_BYTES`, saying how long it was.
fn shorten(text: &str) -> String {
    if text.len() <= MAX_QUOTED_BYTES {
        return text.to_owned();
    }
    let mut end = MAX_QUOTED_BYTES;
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    format!("{}... ({} bytes in all)", &text[..end], text.len())
}

/// A number as the messages print it: `{}` for ordinary magnitudes, exponent form when
/// |x| >= 1e15 or 0 < |x| < 1e-5 (issue 14: 1e300 in 301 digits). The FMI layer has the same
/// rule (`fmi2::number::Num`); the two crates do not depend on each other.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x.is_finite() && x != 0.0 && !(1e-5..1e15).contains(&x.abs()) {
            write!(f, "{x:e}")
        } else {
            write!(f, "{x}")
        }
    }
}

impl fmt::Display for DescriptionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.field, self.reason)
    }
}

impl std::error::Error for DescriptionError {}
