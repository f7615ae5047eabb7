//! Scenario files (TOML).
//!
//! A scenario says everything a run needs: epoch, orbit, spacecraft, environment, sensors, actuators,
//! flight-software configuration, duration, log rate, seed, and (for Monte Carlo) dispersions. Units are in
//! key names. Unknown keys are errors (`deny_unknown_fields`), and every error names the file, the line,
//! the field and, for a value out of range, the allowed range.

use serde::Deserialize;
use std::path::{Path, PathBuf};

/// A scenario error: where and what.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}:{line}: {field}: {message}")]
pub struct ScenarioError {
    /// File name (or `<string>` for text passed directly).
    pub file: String,
    /// 1-based line, 0 when unknown.
    pub line: usize,
    /// Dotted field path, e.g. `actuators.magnetorquers.max_dipole_am2`.
    pub field: String,
    /// What is wrong, with the allowed range for out-of-range values.
    pub message: String,
}

/// Source text of a scenario with its name, for error messages.
#[derive(Debug, Clone)]
pub struct Source {
    /// File name shown in errors.
    pub file: String,
    /// The TOML text.
    pub text: String,
    /// Directory relative paths in the scenario are resolved against.
    pub dir: PathBuf,
}

impl Source {
    /// Reads a scenario file.
    pub fn from_path(path: &Path) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError {
            file: path.display().to_string(),
            line: 0,
            field: String::new(),
            message: format!("cannot read: {e}"),
        })?;
        Ok(Self {
            file: path.display().to_string(),
            text,
            dir: path.parent().map(Path::to_path_buf).unwrap_or_default(),
        })
    }

    /// A scenario given as a string.
    pub fn from_text(text: &str) -> Self {
        Self {
            file: "<string>".into(),
            text: text.into(),
            dir: PathBuf::from("."),
        }
    }

    /// 1-based line of a byte offset.
    pub fn line_of(&self, offset: usize) -> usize {
        self.text
            .get(..offset.min(self.text.len()))
            .map_or(0, |s| s.matches('\n').count() + 1)
    }

    /// Best-effort line of a dotted key path (`a.b.c`): the line of `c =` inside table `[a.b]`, or of
    /// the table header, or 0.
    pub fn line_of_field(&self, field: &str) -> usize {
        let parts: Vec<&str> = field.split('.').collect();
        let (key, table) = match parts.split_last() {
            Some((k, t)) => (*k, t.join(".")),
            None => return 0,
        };
        let mut current = String::new();
        let mut header_line = 0;
        for (i, raw) in self.text.lines().enumerate() {
            let line = raw.trim();
            if let Some(h) = line.strip_prefix('[') {
                current = h
                    .trim_start_matches('[')
                    .split(']')
                    .next()
                    .unwrap_or("")
                    .trim()
                    .to_owned();
                if current == table {
                    header_line = i + 1;
                }
                continue;
            }
            if current == table
                && let Some((k, _)) = line.split_once('=')
                && k.trim().trim_matches('"') == key
            {
                return i + 1;
            }
        }
        header_line
    }

    /// An error at `field`, located by [`Source::line_of_field`].
    pub fn error(&self, field: &str, message: impl Into<String>) -> ScenarioError {
        ScenarioError {
            file: self.file.clone(),
            line: self.line_of_field(field),
            field: field.to_owned(),
            message: message.into(),
        }
    }

    /// Parses the TOML into `T`, mapping syntax and type errors to [`ScenarioError`] with their line.
    pub fn parse<T: for<'de> Deserialize<'de>>(&self) -> Result<T, ScenarioError> {
        toml::from_str(&self.text).map_err(|e| {
            let line = e.span().map_or(0, |s| self.line_of(s.start));
            let msg = e.message().trim().to_owned();
            // serde names the offending key in backticks for unknown/missing fields.
            let field = msg
                .split('`')
                .nth(1)
                .filter(|_| msg.contains("field"))
                .unwrap_or("")
                .to_owned();
            ScenarioError {
                file: self.file.clone(),
                line,
                field,
                message: msg,
            }
        })
    }
}

/// Range checks that produce a [`ScenarioError`] naming the field and the allowed range.
#[derive(Debug)]
pub struct Checker<'a> {
    src: &'a Source,
    errors: Vec<ScenarioError>,
}

impl<'a> Checker<'a> {
    /// A checker for `src`.
    pub fn new(src: &'a Source) -> Self {
        Self {
            src,
            errors: Vec::new(),
        }
    }

    /// Requires `lo <= x <= hi` (finite).
    pub fn range(&mut self, field: &str, x: f64, lo: f64, hi: f64) {
        if !x.is_finite() || x < lo || x > hi {
            self.errors.push(
                self.src
                    .error(field, format!("{x} is out of range; allowed [{lo}, {hi}]")),
            );
        }
    }

    /// Requires `x > 0` and `x <= hi` (finite).
    pub fn positive(&mut self, field: &str, x: f64, hi: f64) {
        if !x.is_finite() || x <= 0.0 || x > hi {
            self.errors.push(
                self.src
                    .error(field, format!("{x} is out of range; allowed (0, {hi}]")),
            );
        }
    }

    /// Requires every component in `[lo, hi]`.
    pub fn range_all(&mut self, field: &str, xs: &[f64], lo: f64, hi: f64) {
        for &x in xs {
            if !x.is_finite() || x < lo || x > hi {
                self.errors.push(self.src.error(
                    field,
                    format!("component {x} is out of range; allowed [{lo}, {hi}]"),
                ));
                return;
            }
        }
    }

    /// Records a custom error.
    pub fn fail(&mut self, field: &str, message: impl Into<String>) {
        self.errors.push(self.src.error(field, message));
    }

    /// The first error, if any (all are kept; the first is what a user fixes first).
    pub fn finish(mut self) -> Result<(), ScenarioError> {
        if self.errors.is_empty() {
            Ok(())
        } else {
            Err(self.errors.remove(0))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct T {
        a: f64,
        sub: Sub,
    }
    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Sub {
        gain: f64,
    }

    #[test]
    fn unknown_field_names_line_and_field() {
        let src = Source::from_text("a = 1.0\n[sub]\ngain = 2.0\ngian = 3.0\n");
        let e = src.parse::<T>().unwrap_err();
        assert_eq!(e.line, 4, "{e}");
        assert_eq!(e.field, "gian", "{e}");
    }

    #[test]
    fn type_error_has_line() {
        let src = Source::from_text("a = 1.0\n[sub]\ngain = \"x\"\n");
        let e = src.parse::<T>().unwrap_err();
        assert_eq!(e.line, 3, "{e}");
    }

    #[test]
    fn range_error_names_field_line_and_range() {
        let src = Source::from_text("a = 1.0\n[sub]\ngain = -2.0\n");
        let t: T = src.parse().unwrap();
        let mut c = Checker::new(&src);
        c.positive("sub.gain", t.sub.gain, 10.0);
        let e = c.finish().unwrap_err();
        assert_eq!(
            e.to_string(),
            "<string>:3: sub.gain: -2 is out of range; allowed (0, 10]"
        );
    }
}
