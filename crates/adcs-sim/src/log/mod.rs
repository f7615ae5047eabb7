//! MCAP logging of a simulation run.
//!
//! One channel per stream, JSON-encoded messages with a JSON schema per channel, so Foxglove opens and
//! plots the file directly (and a `foxglove.FrameTransform` channel drives its 3D view). Chunks are zstd
//! compressed. The writer flushes a chunk at least every `flush_interval_s` of wall-clock time (checked every
//! [`FLUSH_CHECK_EVERY`] messages), so a
//! killed run loses at most the last that-many seconds of work (flushing by simulated time instead would
//! make thousands of tiny chunks per second on a fast run); every orderly exit path (end of run, error, Ctrl-C) calls
//! [`McapLog::finish`], and `Drop` finishes as a last resort (the `mcap` writer's own drop ignores write
//! errors, so nothing panics).

pub(crate) mod channels;

use serde::Serialize;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// zstd level of the chunks.
pub const ZSTD_LEVEL: u32 = 1;

/// The wall-clock flush interval is checked once per this many messages.
pub const FLUSH_CHECK_EVERY: u64 = 64;

/// Errors of the log writer, with the file they concern.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// The file could not be created.
    #[error("cannot create log file {path}: {source}")]
    Create {
        /// The path.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The MCAP writer failed.
    #[error("MCAP write to {path} failed: {source}")]
    Mcap {
        /// The path.
        path: PathBuf,
        /// The writer's error.
        source: mcap::McapError,
    },
    /// A message could not be serialised.
    #[error("cannot serialise a message for {topic}: {source}")]
    Serialize {
        /// The channel topic.
        topic: String,
        /// The serde error.
        source: serde_json::Error,
    },
    /// The log was already finished.
    #[error("log {0} is already finished")]
    Finished(PathBuf),
}

/// Handle of a channel added to a [`McapLog`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Channel(u16);

/// What a finished log holds.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct LogStats {
    /// Messages written.
    pub messages: u64,
    /// Channels registered.
    pub channels: usize,
}

/// An MCAP file being written.
pub struct McapLog {
    writer: Option<mcap::Writer<BufWriter<File>>>,
    path: PathBuf,
    topics: Vec<String>,
    sequence: u32,
    epoch_unix_ns: u64,
    flush_interval: std::time::Duration,
    last_flush: std::time::Instant,
    messages: u64,
    buf: Vec<u8>,
}

impl std::fmt::Debug for McapLog {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("McapLog")
            .field("path", &self.path)
            .field("topics", &self.topics)
            .field("messages", &self.messages)
            .finish()
    }
}

impl McapLog {
    /// Creates `path` (parent directories too). Message times are `epoch_unix_ns` plus simulated time, so
    /// Foxglove shows the scenario's UTC time. A chunk is flushed at least every `flush_interval_s` of
    /// wall-clock time.
    pub fn create(
        path: &Path,
        epoch_unix_ns: u64,
        flush_interval_s: f64,
    ) -> Result<Self, LogError> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|source| LogError::Create {
                path: path.to_owned(),
                source,
            })?;
        }
        let file = File::create(path).map_err(|source| LogError::Create {
            path: path.to_owned(),
            source,
        })?;
        let writer = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            // zstd level 1: 2× faster than the default 3 for ~10 % larger chunks on these JSON messages
            // (compression was a quarter of a logged detumble run at level 3).
            .compression_level(ZSTD_LEVEL)
            .chunk_size(Some(1 << 20))
            .profile("")
            .library(concat!("adcs-sim ", env!("CARGO_PKG_VERSION")))
            .create(BufWriter::new(file))
            .map_err(|source| LogError::Mcap {
                path: path.to_owned(),
                source,
            })?;
        Ok(Self {
            writer: Some(writer),
            path: path.to_owned(),
            topics: Vec::new(),
            sequence: 0,
            epoch_unix_ns,
            flush_interval: std::time::Duration::from_secs_f64(flush_interval_s.clamp(0.0, 3600.0)),
            last_flush: std::time::Instant::now(),
            messages: 0,
            buf: Vec::with_capacity(512),
        })
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn writer(&mut self) -> Result<&mut mcap::Writer<BufWriter<File>>, LogError> {
        let path = &self.path;
        self.writer
            .as_mut()
            .ok_or_else(|| LogError::Finished(path.clone()))
    }

    fn mcap_err(&self, source: mcap::McapError) -> LogError {
        LogError::Mcap {
            path: self.path.clone(),
            source,
        }
    }

    /// Adds a JSON channel `topic` whose messages follow `schema` (a JSON Schema object) named
    /// `schema_name`.
    pub fn add_channel(
        &mut self,
        topic: &str,
        schema_name: &str,
        schema: &serde_json::Value,
    ) -> Result<Channel, LogError> {
        let schema_bytes = serde_json::to_vec(schema).map_err(|source| LogError::Serialize {
            topic: topic.to_owned(),
            source,
        })?;
        let w = self.writer()?;
        let res = w
            .add_schema(schema_name, "jsonschema", &schema_bytes)
            .and_then(|sid| w.add_channel(sid, topic, "json", &BTreeMap::new()));
        let id = res.map_err(|e| self.mcap_err(e))?;
        self.topics.push(topic.to_owned());
        Ok(Channel(id))
    }

    /// Writes `msg` on `channel` at simulated time `t_s` (seconds from the epoch).
    pub fn write<S: Serialize>(
        &mut self,
        channel: Channel,
        t_s: f64,
        msg: &S,
    ) -> Result<(), LogError> {
        self.buf.clear();
        if let Err(source) = serde_json::to_writer(&mut self.buf, msg) {
            let topic = self
                .topics
                .get(channel.0 as usize)
                .cloned()
                .unwrap_or_default();
            return Err(LogError::Serialize { topic, source });
        }
        let t_ns = (t_s.max(0.0) * 1e9) as u64;
        let header = mcap::records::MessageHeader {
            channel_id: channel.0,
            sequence: self.sequence,
            log_time: self.epoch_unix_ns.saturating_add(t_ns),
            publish_time: self.epoch_unix_ns.saturating_add(t_ns),
        };
        self.sequence = self.sequence.wrapping_add(1);
        let buf = std::mem::take(&mut self.buf);
        let res = self.writer().and_then(|w| {
            w.write_to_known_channel(&header, &buf)
                .map_err(|source| LogError::Mcap {
                    path: PathBuf::new(),
                    source,
                })
        });
        self.buf = buf;
        res.map_err(|e| match e {
            LogError::Mcap { source, .. } => self.mcap_err(source),
            other => other,
        })?;
        self.messages += 1;
        // The clock is read every FLUSH_CHECK_EVERY messages only (a clock read per message was ~1 % of a
        // logged run): the flush comes at most that many messages late.
        if self.messages.is_multiple_of(FLUSH_CHECK_EVERY)
            && self.last_flush.elapsed() >= self.flush_interval
        {
            self.last_flush = std::time::Instant::now();
            let res = self.writer()?.flush();
            res.map_err(|e| self.mcap_err(e))?;
        }
        Ok(())
    }

    /// Writes the summary and footer. Idempotent in effect: a second call returns [`LogError::Finished`].
    pub fn finish(&mut self) -> Result<LogStats, LogError> {
        let mut w = self
            .writer
            .take()
            .ok_or_else(|| LogError::Finished(self.path.clone()))?;
        w.finish().map_err(|e| self.mcap_err(e))?;
        Ok(LogStats {
            messages: self.messages,
            channels: self.topics.len(),
        })
    }
}

impl Drop for McapLog {
    fn drop(&mut self) {
        if let Some(mut w) = self.writer.take() {
            let _ = w.finish();
        }
    }
}

/// JSON Schema of an object whose properties are numbers, booleans, strings or fixed-length arrays, for
/// Foxglove. `fields` are `(name, kind)` with kind `"number"`, `"integer"`, `"boolean"`, `"string"`,
/// `"array<N>"` for a number array or `"array<N, T>"` for an array of `T` (e.g. `"array<3, boolean>"`).
///
/// ```
/// let s = adcs_sim::log::object_schema("m", &[("v", "array<3>"), ("f", "array<3, boolean>")]);
/// assert_eq!(s["properties"]["v"]["items"]["type"], "number");
/// assert_eq!(s["properties"]["f"]["items"]["type"], "boolean");
/// assert_eq!(s["properties"]["f"]["maxItems"], 3);
/// ```
pub fn object_schema(title: &str, fields: &[(&str, &str)]) -> serde_json::Value {
    let mut props = serde_json::Map::new();
    for (name, kind) in fields {
        let v = if let Some(spec) = kind.strip_prefix("array") {
            let spec = spec.trim_matches(|c| c == '<' || c == '>');
            let (n, item) = spec.split_once(',').unwrap_or((spec, "number"));
            let n: usize = n.trim().parse().unwrap_or(3);
            serde_json::json!({"type": "array", "items": {"type": item.trim()}, "minItems": n, "maxItems": n})
        } else {
            serde_json::json!({ "type": kind })
        };
        props.insert((*name).to_owned(), v);
    }
    serde_json::json!({"title": title, "type": "object", "properties": props})
}

/// The `foxglove.FrameTransform` JSON schema (Foxglove's well-known schema for its 3D panel).
pub fn frame_transform_schema() -> serde_json::Value {
    let vec3 = serde_json::json!({"type": "object", "properties": {
        "x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}}});
    serde_json::json!({
        "title": "foxglove.FrameTransform",
        "type": "object",
        "properties": {
            "timestamp": {"type": "object", "properties": {
                "sec": {"type": "integer", "minimum": 0}, "nsec": {"type": "integer", "minimum": 0}}},
            "parent_frame_id": {"type": "string"},
            "child_frame_id": {"type": "string"},
            "translation": vec3,
            "rotation": {"type": "object", "properties": {
                "x": {"type": "number"}, "y": {"type": "number"},
                "z": {"type": "number"}, "w": {"type": "number"}}}
        }
    })
}

/// `foxglove.FrameTransform` time stamp.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Timestamp {
    /// Seconds.
    pub sec: u64,
    /// Nanoseconds.
    pub nsec: u64,
}

/// `foxglove.FrameTransform` vector.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Xyz {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

/// `foxglove.FrameTransform` quaternion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Xyzw {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

/// A typed `foxglove.FrameTransform` message (serialises like [`frame_transform`] without building a
/// `serde_json::Value`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FrameTransform {
    /// Time stamp.
    pub timestamp: Timestamp,
    /// Parent frame.
    pub parent_frame_id: &'static str,
    /// Child frame.
    pub child_frame_id: &'static str,
    /// Translation, m.
    pub translation: Xyz,
    /// Rotation `q_parent_child`.
    pub rotation: Xyzw,
}

impl FrameTransform {
    /// Same arguments as [`frame_transform`].
    ///
    /// ```
    /// use adcs_sim::log::{frame_transform, FrameTransform};
    /// let a = serde_json::to_value(FrameTransform::new(5, 1.5, "eci", "body", [0.0; 3], [1.0, 0.0, 0.0, 0.0])).unwrap();
    /// assert_eq!(a, frame_transform(5, 1.5, "eci", "body", [0.0; 3], [1.0, 0.0, 0.0, 0.0]));
    /// ```
    pub fn new(
        epoch_unix_ns: u64,
        t_s: f64,
        parent: &'static str,
        child: &'static str,
        translation_m: [f64; 3],
        q_wxyz: [f64; 4],
    ) -> Self {
        let ns = epoch_unix_ns.saturating_add((t_s.max(0.0) * 1e9) as u64);
        Self {
            timestamp: Timestamp {
                sec: ns / 1_000_000_000,
                nsec: ns % 1_000_000_000,
            },
            parent_frame_id: parent,
            child_frame_id: child,
            translation: Xyz {
                x: translation_m[0],
                y: translation_m[1],
                z: translation_m[2],
            },
            rotation: Xyzw {
                x: q_wxyz[1],
                y: q_wxyz[2],
                z: q_wxyz[3],
                w: q_wxyz[0],
            },
        }
    }
}

/// A `foxglove.FrameTransform` message: `child` (body) relative to `parent` (inertial), translation in
/// metres, rotation `q_parent_child`.
pub fn frame_transform(
    epoch_unix_ns: u64,
    t_s: f64,
    parent: &str,
    child: &str,
    translation_m: [f64; 3],
    q_wxyz: [f64; 4],
) -> serde_json::Value {
    let ns = epoch_unix_ns.saturating_add((t_s.max(0.0) * 1e9) as u64);
    serde_json::json!({
        "timestamp": {"sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000},
        "parent_frame_id": parent,
        "child_frame_id": child,
        "translation": {"x": translation_m[0], "y": translation_m[1], "z": translation_m[2]},
        "rotation": {"w": q_wxyz[0], "x": q_wxyz[1], "y": q_wxyz[2], "z": q_wxyz[3]},
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Sample {
        t_s: f64,
        v: [f64; 3],
    }

    fn read_back(path: &Path) -> Vec<(String, u64, serde_json::Value)> {
        let bytes = std::fs::read(path).unwrap();
        mcap::MessageStream::new(&bytes)
            .unwrap()
            .map(|m| {
                let m = m.unwrap();
                (
                    m.channel.topic.clone(),
                    m.log_time,
                    serde_json::from_slice(&m.data).unwrap(),
                )
            })
            .collect()
    }

    #[test]
    fn writes_readable_chunked_file() {
        let dir = std::env::temp_dir().join(format!("adcs-log-test-{}", std::process::id()));
        let path = dir.join("a.mcap");
        let mut log = McapLog::create(&path, 1_000_000_000, 1.0).unwrap();
        let ch = log
            .add_channel(
                "/x",
                "Sample",
                &object_schema("Sample", &[("t_s", "number"), ("v", "array<3>")]),
            )
            .unwrap();
        let tf = log
            .add_channel("/tf", "foxglove.FrameTransform", &frame_transform_schema())
            .unwrap();
        for k in 0..50 {
            let t = k as f64 * 0.1;
            log.write(
                ch,
                t,
                &Sample {
                    t_s: t,
                    v: [t, 2.0 * t, -t],
                },
            )
            .unwrap();
            log.write(
                tf,
                t,
                &frame_transform(
                    1_000_000_000,
                    t,
                    "eci",
                    "body",
                    [0.0; 3],
                    [1.0, 0.0, 0.0, 0.0],
                ),
            )
            .unwrap();
        }
        let stats = log.finish().unwrap();
        assert_eq!(
            stats,
            LogStats {
                messages: 100,
                channels: 2
            }
        );
        assert!(matches!(log.finish(), Err(LogError::Finished(_))));
        let msgs = read_back(&path);
        assert_eq!(msgs.len(), 100);
        let last = msgs.iter().rev().find(|m| m.0 == "/x").unwrap();
        assert_eq!(last.1, 1_000_000_000 + 4_900_000_000);
        assert!((last.2["v"][1].as_f64().unwrap() - 9.8).abs() < 1e-12);
        std::fs::remove_dir_all(dir).ok();
    }

    #[test]
    fn dropped_log_is_still_readable() {
        let dir = std::env::temp_dir().join(format!("adcs-log-drop-{}", std::process::id()));
        let path = dir.join("b.mcap");
        {
            let mut log = McapLog::create(&path, 0, 0.5).unwrap();
            let ch = log
                .add_channel(
                    "/x",
                    "Sample",
                    &object_schema("Sample", &[("t_s", "number")]),
                )
                .unwrap();
            for k in 0..10 {
                log.write(
                    ch,
                    k as f64,
                    &Sample {
                        t_s: k as f64,
                        v: [0.0; 3],
                    },
                )
                .unwrap();
            }
        }
        assert_eq!(read_back(&path).len(), 10);
        std::fs::remove_dir_all(dir).ok();
    }

    #[test]
    fn create_error_names_the_path() {
        let e = McapLog::create(Path::new("/proc/definitely/not/here.mcap"), 0, 1.0).unwrap_err();
        assert!(
            e.to_string().contains("/proc/definitely/not/here.mcap"),
            "{e}"
        );
    }
}
