//! Reading a scenario file and locating errors in it.
//!
//! [`Source`] reads a file (a regular file of at most [`MAX_SCENARIO_BYTES`], UTF-8) and parses its TOML
//! into the schema; every failure becomes a [`ScenarioError`] naming the file, the 1-based line and the
//! dotted field (`spacecraft.inertia_kgm2`; the message names an array's element), so
//! `file:line: field: message (allowed ...)` always points at what to fix.

use serde::de::DeserializeOwned;
use std::io::Read;
use std::path::{Path, PathBuf};

/// Largest scenario accepted, bytes (the shipped ones are a few kB; the bound keeps a mistaken
/// `/dev/zero` or log file from exhausting memory).
pub const MAX_SCENARIO_BYTES: usize = 1 << 20;

/// The `field` of an error about the file as a whole (it cannot be read, or is no TOML file at all).
pub const FILE_FIELD: &str = "(file)";

/// A scenario error: where and what.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}:{line}: {field}: {message}")]
pub struct ScenarioError {
    /// File name (or `<string>` for text passed directly).
    pub file: String,
    /// 1-based line, 0 when unknown.
    pub line: usize,
    /// Dotted field path, e.g. `actuators.magnetorquers.max_dipole_am2`; never empty ([`FILE_FIELD`]
    /// for the file as a whole).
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
    /// Reads a scenario file: a regular file (not a directory, FIFO or device) of at most
    /// [`MAX_SCENARIO_BYTES`] of UTF-8 text.
    pub fn from_path(path: &Path) -> Result<Self, ScenarioError> {
        let file = path.display().to_string();
        let fail = |message: String| ScenarioError {
            file: file.clone(),
            line: 0,
            field: FILE_FIELD.into(),
            message,
        };
        let meta = std::fs::metadata(path).map_err(|e| fail(format!("cannot read: {e}")))?;
        if meta.is_dir() {
            return Err(fail("is a directory; give a scenario file (.toml)".into()));
        }
        if !meta.is_file() {
            return Err(fail(
                "is not a regular file (a FIFO, socket or device); give a scenario file (.toml)"
                    .into(),
            ));
        }
        let too_big = |n: String| {
            fail(format!(
                "is {n} bytes; allowed at most {MAX_SCENARIO_BYTES} bytes"
            ))
        };
        if meta.len() > MAX_SCENARIO_BYTES as u64 {
            return Err(too_big(meta.len().to_string()));
        }
        let mut bytes = Vec::new();
        std::fs::File::open(path)
            .and_then(|f| {
                f.take(MAX_SCENARIO_BYTES as u64 + 1)
                    .read_to_end(&mut bytes)
            })
            .map_err(|e| fail(format!("cannot read: {e}")))?;
        if bytes.len() > MAX_SCENARIO_BYTES {
            // The file grew after `metadata`.
            return Err(too_big(format!("more than {MAX_SCENARIO_BYTES}")));
        }
        let text = String::from_utf8(bytes).map_err(|e| {
            let at = e.utf8_error().valid_up_to();
            let line = e.as_bytes()[..at].iter().filter(|&&b| b == b'\n').count() + 1;
            ScenarioError {
                line,
                ..fail(format!("is not UTF-8 text (invalid byte at offset {at})"))
            }
        })?;
        Ok(Self {
            file,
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
        let end = offset.min(self.text.len());
        self.text.as_bytes()[..end]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1
    }

    /// Best-effort line of a dotted key path (`a.b.c`, array indices ignored): the line of `c =` inside
    /// table `[a.b]`; for a key the file leaves out (its default applies), the header of the nearest
    /// table of the path the file has; else 1.
    pub fn line_of_field(&self, field: &str) -> usize {
        let mut path = field.split('[').next().unwrap_or(field);
        loop {
            let line = self.line_in_table(path);
            if line > 0 {
                return line;
            }
            match path.rsplit_once('.') {
                Some((parent, _)) => path = parent,
                None => return 1,
            }
        }
    }

    /// The line of `field` (`a.b.c`) inside table `[a.b]`, of that table's header when the key is
    /// absent, or 0.
    fn line_in_table(&self, field: &str) -> usize {
        let parts: Vec<&str> = field.split('.').collect();
        let (key, table) = match parts.split_last() {
            Some((k, t)) => (*k, t.join(".")),
            None => return 0,
        };
        let mut current = String::new();
        let mut header_line = 0;
        for (i, raw) in self.text.lines().enumerate() {
            let line = raw.trim();
            if let Some(h) = table_header(line) {
                current = h;
                if current == table {
                    header_line = i + 1;
                }
                if current == field {
                    // The path names a table: its header.
                    return i + 1;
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

    /// The dotted key at a byte offset, from the text: the key of the assignment on that line (or of
    /// the nearest one above it in the same table, for a value spanning lines) inside the table that
    /// encloses it; the table itself on a header line; [`FILE_FIELD`] when neither is known.
    pub fn field_at(&self, offset: usize) -> String {
        let line_no = self.line_of(offset);
        let mut table = String::new();
        let mut key: Option<String> = None;
        for raw in self.text.lines().take(line_no) {
            let line = raw.trim();
            if let Some(h) = table_header(line) {
                table = h;
                key = None;
            } else if let Some((k, _)) = line.split_once('=')
                && !line.starts_with('#')
            {
                let k = k.trim().trim_matches('"');
                if !k.is_empty()
                    && k.chars()
                        .all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c))
                {
                    key = Some(k.to_owned());
                }
            }
        }
        match (table.is_empty(), key) {
            (true, Some(k)) => k,
            (false, Some(k)) => format!("{table}.{k}"),
            (false, None) => table,
            (true, None) => FILE_FIELD.into(),
        }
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

    /// Parses the TOML into `T`, mapping syntax and type errors to [`ScenarioError`] with their line and
    /// the dotted path of the offending key.
    pub fn parse<T: DeserializeOwned>(&self) -> Result<T, ScenarioError> {
        if self.text.len() > MAX_SCENARIO_BYTES {
            return Err(ScenarioError {
                file: self.file.clone(),
                line: 0,
                field: FILE_FIELD.into(),
                message: format!(
                    "is {} bytes; allowed at most {MAX_SCENARIO_BYTES} bytes",
                    self.text.len()
                ),
            });
        }
        let de = toml::Deserializer::parse(&self.text).map_err(|e| {
            // A syntax error (or a duplicated key): located by its span only.
            let at = e.span().map_or(0, |s| s.start);
            ScenarioError {
                file: self.file.clone(),
                line: e.span().map_or(0, |_| self.line_of(at)),
                field: self.field_at(at),
                message: format!("TOML syntax: {}", e.message().trim()),
            }
        })?;
        serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner();
            let msg = inner.message().trim().to_owned();
            let path = if path == "." { String::new() } else { path };
            // serde names the key in backticks for a missing or unknown field, at the path of the table
            // that lacks or holds it.
            let named = msg
                .split('`')
                .nth(1)
                .filter(|_| msg.starts_with("missing field") || msg.starts_with("unknown field"));
            let field = match named {
                Some(k) if !path.ends_with(k) => join(&path, k),
                _ if path.is_empty() => inner
                    .span()
                    .map_or_else(|| FILE_FIELD.into(), |s| self.field_at(s.start)),
                _ => path,
            };
            let line = match inner.span() {
                // A missing key: its table's header (the span is the whole table).
                Some(_) if msg.starts_with("missing field") => {
                    let table = field.rsplit_once('.').map_or("", |(t, _)| t);
                    if table.is_empty() {
                        1
                    } else {
                        self.line_of_field(table)
                    }
                }
                Some(s) => self.line_of(s.start),
                None => self.line_of_field(&field),
            };
            // The element of an array is said in the message; the field stays the key.
            let (field, message) = match field.split_once('[') {
                Some((key, rest)) => {
                    let i = rest.split(']').next().unwrap_or("");
                    (
                        key.to_owned(),
                        format!("element {i}: {}", allowed_form(&msg)),
                    )
                }
                None => (field, allowed_form(&msg)),
            };
            ScenarioError {
                file: self.file.clone(),
                line,
                field,
                message,
            }
        })
    }
}

/// A serde message (`..., expected X`) in the project's form (`...; allowed: X`), the expected Rust
/// types said as scenario values.
fn allowed_form(msg: &str) -> String {
    let Some((what, expected)) = msg.split_once(", expected ") else {
        return msg.to_owned();
    };
    let expected = expected.strip_prefix("one of ").unwrap_or(expected);
    let expected = match expected {
        "f64" => "a number".to_owned(),
        "u32" => format!("an integer in [0, {}]", u32::MAX),
        "u64" | "usize" => format!("an integer in [0, {}]", u64::MAX),
        "a sequence" => "an array".to_owned(),
        other => other.replace("` or `", "`, `"),
    };
    format!("{what}; allowed: {expected}")
}

/// `a.b` from a table path and a key (`b` at the top level).
fn join(table: &str, key: &str) -> String {
    if table.is_empty() {
        key.to_owned()
    } else {
        format!("{table}.{key}")
    }
}

/// The table name of a `[name]` or `[[name]]` header line.
fn table_header(line: &str) -> Option<String> {
    let h = line.strip_prefix('[')?;
    Some(
        h.trim_start_matches('[')
            .split(']')
            .next()
            .unwrap_or("")
            .trim()
            .to_owned(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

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
        #[serde(default)]
        v: Vec<f64>,
    }

    #[test]
    fn unknown_field_names_line_and_field() {
        let src = Source::from_text("a = 1.0\n[sub]\ngain = 2.0\ngian = 3.0\n");
        let e = src.parse::<T>().unwrap_err();
        assert_eq!(e.line, 4, "{e}");
        assert_eq!(e.field, "sub.gian", "{e}");
    }

    #[test]
    fn type_error_names_line_and_field() {
        let src = Source::from_text("a = 1.0\n[sub]\ngain = \"x\"\n");
        let e = src.parse::<T>().unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (3, "sub.gain"), "{e}");
        let src = Source::from_text("a = 1.0\n[sub]\ngain = 1.0\nv = [1.0,\n  2.0, true]\n");
        let e = src.parse::<T>().unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (5, "sub.v"), "{e}");
        assert!(e.message.starts_with("element 2: "), "{e}");
    }

    #[test]
    fn missing_field_names_its_table() {
        let src = Source::from_text("a = 1.0\n[sub]\n");
        let e = src.parse::<T>().unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (2, "sub.gain"), "{e}");
        let src = Source::from_text("[sub]\ngain = 1.0\n");
        let e = src.parse::<T>().unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (1, "a"), "{e}");
    }

    #[test]
    fn syntax_errors_name_the_key_of_their_line() {
        let src = Source::from_text("a = 1.0\n[sub]\ngain = 2.0.0\n");
        let e = src.parse::<T>().unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (3, "sub.gain"), "{e}");
        let src = Source::from_text("a = 1.0\na = 2.0\n[sub]\ngain = 1.0\n");
        let e = src.parse::<T>().unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (2, "a"), "{e}");
        let src = Source::from_text("[[[\n");
        let e = src.parse::<T>().unwrap_err();
        assert_eq!(e.line, 1, "{e}");
        assert!(!e.field.is_empty(), "{e}");
    }

    #[test]
    fn oversized_text_is_refused() {
        let src = Source::from_text(&"#".repeat(MAX_SCENARIO_BYTES + 1));
        let e = src.parse::<T>().unwrap_err();
        assert_eq!(e.field, FILE_FIELD);
        assert!(e.message.contains("allowed at most"), "{e}");
    }

    #[test]
    fn directories_devices_and_missing_files_are_refused_clearly() {
        let dir = std::env::temp_dir();
        let e = Source::from_path(&dir).unwrap_err();
        assert!(e.message.contains("directory"), "{e}");
        if Path::new("/dev/zero").exists() {
            let e = Source::from_path(Path::new("/dev/zero")).unwrap_err();
            assert!(e.message.contains("not a regular file"), "{e}");
        }
        let e = Source::from_path(Path::new("/nonexistent/x.toml")).unwrap_err();
        assert!(e.message.starts_with("cannot read"), "{e}");
        assert_eq!(e.field, FILE_FIELD);
    }

    #[test]
    fn oversized_and_non_utf8_files_are_refused() {
        let p = std::env::temp_dir().join(format!("adcs-scenario-big-{}.toml", std::process::id()));
        std::fs::write(&p, vec![b'#'; MAX_SCENARIO_BYTES + 10]).unwrap();
        let e = Source::from_path(&p).unwrap_err();
        assert!(e.message.contains("allowed at most"), "{e}");
        std::fs::write(&p, b"a = 1\n\xff\n").unwrap();
        let e = Source::from_path(&p).unwrap_err();
        assert!(e.message.contains("UTF-8"), "{e}");
        assert_eq!(e.line, 2, "{e}");
        std::fs::remove_file(&p).unwrap();
    }
}
