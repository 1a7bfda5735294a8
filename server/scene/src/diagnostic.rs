//! What validation reports: a stable code, a severity, a byte range and a message.

#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub enum Severity {
    Error,
    Warning,
    Info,
}

impl Severity {
    pub fn as_str(self) -> &'static str {
        match self {
            Severity::Error => "error",
            Severity::Warning => "warning",
            Severity::Info => "info",
        }
    }
}

#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Diagnostic {
    /// Byte range in the (decompressed) text.
    pub start: u32,
    pub end: u32,
    pub severity: Severity,
    /// Stable, kebab-case code, e.g. `unknown-field`; the list is in `docs/diagnostics.md`.
    pub code: &'static str,
    pub message: String,
    /// A replacement for the range that fixes the problem, when there is an obvious one.
    pub suggestion: Option<String>,
}

impl Diagnostic {
    pub fn error(
        code: &'static str,
        start: u32,
        end: u32,
        message: impl Into<String>,
    ) -> Diagnostic {
        Diagnostic {
            start,
            end,
            severity: Severity::Error,
            code,
            message: message.into(),
            suggestion: None,
        }
    }

    pub fn warning(
        code: &'static str,
        start: u32,
        end: u32,
        message: impl Into<String>,
    ) -> Diagnostic {
        Diagnostic {
            severity: Severity::Warning,
            ..Diagnostic::error(code, start, end, message)
        }
    }

    pub fn with_suggestion(mut self, suggestion: Option<String>) -> Diagnostic {
        self.suggestion = suggestion;
        self
    }
}
