//! The error type of the description: which file or field, and why.

use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A rejected gearbox description. Every variant names what is wrong: the file, or the field
/// as a dotted path such as `stage[0].sun_teeth`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DescriptionError {
    /// A value breaks a rule of the description (or cannot mesh, see `geometry`).
    #[error("{field}: {reason}")]
    Invalid { field: String, reason: String },
    /// A stage index beyond the description's stages (a caller's index, not a field of the file).
    #[error("stage: there is no stage {index} ({stages} stages)")]
    NoSuchStage { index: usize, stages: usize },
    /// The TOML text does not parse, or a value has the wrong type: the field path where the
    /// reader was when it failed ("TOML" when it had not entered a table), the parser's
    /// message, and the place in the text.
    #[error("{field}: {message}{}", at.map(|(l, c)| format!(" (line {l}, column {c})")).unwrap_or_default())]
    Syntax {
        field: String,
        message: String,
        /// Line and column (from 1) where the parser stopped, when it says.
        at: Option<(usize, usize)>,
    },
    /// The file's metadata or its bytes cannot be read.
    #[error("{}: cannot be read: {source}", file.display())]
    Unreadable {
        file: PathBuf,
        #[source]
        source: IoError,
    },
    /// The path names a directory, a device or a FIFO rather than a TOML file.
    #[error("{}: is {found}, not a regular file", file.display())]
    NotAFile { file: PathBuf, found: &'static str },
    /// The file is larger than a gearbox description can be.
    #[error("{}: is at least {size} bytes; a gearbox description is at most {limit}", file.display())]
    TooLarge {
        file: PathBuf,
        /// The size the metadata reported, or what was read before the reading stopped.
        size: u64,
        limit: u64,
    },
    #[error("{}: is not UTF-8 text", file.display())]
    NotUtf8 { file: PathBuf },
    /// A syntax error or a broken rule in the text of a file.
    #[error("{}: {source}", file.display())]
    InFile {
        file: PathBuf,
        #[source]
        source: Box<DescriptionError>,
    },
}

/// An I/O error that can be cloned and compared (by kind and text), so that the description's
/// error stays a plain value like the rest of it.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{0}")]
pub struct IoError(Arc<std::io::Error>);

impl IoError {
    /// The operating system's error.
    pub fn io(&self) -> &std::io::Error {
        &self.0
    }
}

impl PartialEq for IoError {
    fn eq(&self, other: &Self) -> bool {
        self.0.kind() == other.0.kind() && self.0.to_string() == other.0.to_string()
    }
}

impl DescriptionError {
    pub fn new(field: impl Into<String>, reason: impl Into<String>) -> Self {
        DescriptionError::Invalid {
            field: field.into(),
            reason: reason.into(),
        }
    }

    /// A syntax or type error of the TOML text at field path `path`.
    pub(super) fn parse(text: &str, path: String, e: &toml::de::Error) -> Self {
        let at = e.span().map(|s| {
            let before = &text[..s.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
            (line, column)
        });
        let field = if path.is_empty() || path == "." {
            "TOML".to_string()
        } else {
            path
        };
        DescriptionError::Syntax {
            field,
            message: e.message().trim_end().to_owned(),
            at,
        }
    }

    pub(super) fn unreadable(file: &Path, e: std::io::Error) -> Self {
        DescriptionError::Unreadable {
            file: file.to_owned(),
            source: IoError(Arc::new(e)),
        }
    }

    /// The same error, found in the text of `file`.
    pub fn in_file(self, file: &Path) -> Self {
        DescriptionError::InFile {
            file: file.to_owned(),
            source: Box::new(self),
        }
    }

    /// The field at fault: a dotted path (`stage[0].sun_teeth`), "TOML" for text that does not
    /// parse, or "file" when the file itself cannot be used.
    pub fn field(&self) -> &str {
        match self {
            DescriptionError::Invalid { field, .. } | DescriptionError::Syntax { field, .. } => {
                field
            }
            DescriptionError::InFile { source, .. } => source.field(),
            DescriptionError::NoSuchStage { .. } => "stage",
            DescriptionError::Unreadable { .. }
            | DescriptionError::NotAFile { .. }
            | DescriptionError::TooLarge { .. }
            | DescriptionError::NotUtf8 { .. } => "file",
        }
    }

    /// The file the error was found in, when it came from a file.
    pub fn file(&self) -> Option<&Path> {
        match self {
            DescriptionError::Invalid { .. }
            | DescriptionError::NoSuchStage { .. }
            | DescriptionError::Syntax { .. } => None,
            DescriptionError::Unreadable { file, .. }
            | DescriptionError::NotAFile { file, .. }
            | DescriptionError::TooLarge { file, .. }
            | DescriptionError::NotUtf8 { file }
            | DescriptionError::InFile { file, .. } => Some(file),
        }
    }
}
