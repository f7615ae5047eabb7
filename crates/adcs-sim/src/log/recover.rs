//! Recovery of a cut MCAP log, and the check of whether a log is complete.
//!
//! A run killed by `SIGKILL` or a power loss, or stopped by a failed write (full disk), leaves a file
//! without its summary section, readable only by a linear reader and only up to its last complete
//! record. [`recover`] reads such a file linearly as far as it is valid (every chunk that was completely
//! written and passes its CRC) and writes a complete MCAP with the same header, schemas, channels and
//! messages (same ids, sequence numbers, times and payloads). [`file_state`] tells a complete file (one
//! whose footer and summary parse) from a cut one.

use super::{CHUNK_SIZE_BYTES, ZSTD_LEVEL};
use mcap::records::Record;
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
use std::collections::{BTreeMap, BTreeSet};
use std::fs::File;
use std::io::{BufWriter, Read};
use std::path::{Path, PathBuf};

/// Errors of [`recover`].
#[derive(Debug, thiserror::Error)]
pub enum RecoverError {
    /// The input could not be opened or read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The path.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The input holds no byte (its writer was killed before the header was written).
    #[error("{path} is empty: nothing to recover")]
    Empty {
        /// The path.
        path: PathBuf,
    },
    /// The input does not start like an MCAP file.
    #[error("{path} is not an MCAP file (no valid header): {message}")]
    NotMcap {
        /// The path.
        path: PathBuf,
        /// What the reader said.
        message: String,
    },
    /// The output could not be written.
    #[error("cannot write {path}: {message}")]
    Write {
        /// The path.
        path: PathBuf,
        /// What failed.
        message: String,
    },
}

/// What [`recover`] rebuilt.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Recovered {
    /// Messages copied.
    pub messages: u64,
    /// Channels copied.
    pub channels: usize,
    /// Log time of the first and the last message copied, ns since the Unix epoch.
    pub log_time_ns: Option<(u64, u64)>,
    /// The input held a complete data section (it was not cut).
    pub input_complete: bool,
    /// Why reading stopped before the end of the data section, when it did.
    pub stopped_at: Option<String>,
    /// Messages dropped because their channel record was not recovered.
    pub orphan_messages: u64,
}

impl std::fmt::Display for Recovered {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "recovered {} messages on {} channels",
            self.messages, self.channels
        )?;
        if let Some((a, b)) = self.log_time_ns {
            write!(
                f,
                ", log time {}.{:09} to {}.{:09} s since 1970 ({:.3} s)",
                a / 1_000_000_000,
                a % 1_000_000_000,
                b / 1_000_000_000,
                b % 1_000_000_000,
                (b - a) as f64 * 1e-9
            )?;
        }
        if self.input_complete {
            write!(f, "; the input's data section was complete")?;
        } else if let Some(why) = &self.stopped_at {
            write!(f, "; the rest of the input was unreadable ({why})")?;
        } else {
            write!(
                f,
                "; the input ended between two records, before its data section's end"
            )?;
        }
        if self.orphan_messages > 0 {
            write!(
                f,
                "; {} messages without a channel record dropped",
                self.orphan_messages
            )?;
        }
        Ok(())
    }
}

/// Whether a log file is complete.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FileState {
    /// No such file.
    Missing,
    /// Footer and summary parse; the statistics' message count.
    Complete {
        /// Messages, from the summary's statistics (0 if it has none).
        messages: u64,
    },
    /// The file exists but has no valid summary (cut, or not an MCAP file).
    Incomplete,
    /// Not a regular file (a device such as `/dev/null`): not read.
    NotAFile,
}

/// Reads `path` and tells whether it is a complete MCAP file.
pub fn file_state(path: &Path) -> FileState {
    match std::fs::metadata(path) {
        Err(_) => return FileState::Missing,
        Ok(m) if !m.is_file() => return FileState::NotAFile,
        Ok(_) => {}
    }
    let Ok(bytes) = std::fs::read(path) else {
        return if path.exists() {
            FileState::Incomplete
        } else {
            FileState::Missing
        };
    };
    match mcap::Summary::read(&bytes) {
        Ok(Some(s)) => FileState::Complete {
            messages: s.stats.map_or(0, |st| st.message_count),
        },
        _ => FileState::Incomplete,
    }
}

fn write_err(path: &Path) -> impl Fn(mcap::McapError) -> RecoverError + '_ {
    move |e| RecoverError::Write {
        path: path.to_owned(),
        message: e.to_string(),
    }
}

/// Largest record the reader accepts whatever the input's length, bytes: a chunk's decompressed
/// size is not bounded by the file's length (zstd inflates it several times over), and this writer's
/// chunks stay near [`CHUNK_SIZE_BYTES`]; the margin admits other writers' larger chunks while a
/// corrupt length field still cannot make the reader allocate more than this.
const MIN_RECORD_LENGTH_LIMIT: u64 = 64 * CHUNK_SIZE_BYTES;

/// The reader's record (and decompressed chunk) length limit for an input of `len` bytes: no
/// record stored in the file is longer than the file, and no chunk is refused for inflating past it.
fn record_length_limit(len: u64) -> usize {
    usize::try_from(len.max(MIN_RECORD_LENGTH_LIMIT)).unwrap_or(usize::MAX)
}

/// Copies every record of the valid prefix of `input` into a new, complete MCAP file `output`.
/// `output` must differ from `input` (checked by the caller); it is replaced if it exists.
pub fn recover(input: &Path, output: &Path) -> Result<Recovered, RecoverError> {
    let read_err = |source| RecoverError::Read {
        path: input.to_owned(),
        source,
    };
    let mut file = File::open(input).map_err(read_err)?;
    let len = file.metadata().map_err(read_err)?.len();
    if len == 0 {
        return Err(RecoverError::Empty {
            path: input.to_owned(),
        });
    }
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default()
            .with_skip_end_magic(true)
            // A chunk is checked whole before any of its records is used: a cut or damaged chunk
            // contributes nothing.
            .with_prevalidate_chunk_crcs(true)
            .with_record_length_limit(record_length_limit(len)),
    );
    let mut out: Option<mcap::Writer<BufWriter<File>>> = None;
    let mut rec = Recovered::default();
    let mut channels: BTreeSet<u16> = BTreeSet::new();
    let mut schemas: BTreeSet<u16> = BTreeSet::new();
    // Schemas seen, by id, for a channel naming one before its own record is read.
    let mut schema_records: BTreeMap<u16, (String, String, Vec<u8>)> = BTreeMap::new();
    let werr = write_err(output);
    loop {
        let event = match reader.next_event() {
            None => break,
            Some(Ok(e)) => e,
            Some(Err(e)) => {
                if out.is_none() {
                    return Err(RecoverError::NotMcap {
                        path: input.to_owned(),
                        message: e.to_string(),
                    });
                }
                rec.stopped_at = Some(e.to_string());
                break;
            }
        };
        let (opcode, data) = match event {
            LinearReadEvent::ReadRequest(n) => {
                let got = file.read(reader.insert(n)).map_err(read_err)?;
                reader.notify_read(got);
                continue;
            }
            LinearReadEvent::Record { opcode, data } => (opcode, data),
        };
        let record = match mcap::parse_record(opcode, data) {
            Ok(r) => r,
            Err(e) => {
                rec.stopped_at = Some(e.to_string());
                break;
            }
        };
        match record {
            Record::Header(h) => {
                let f = File::create(output).map_err(|e| RecoverError::Write {
                    path: output.to_owned(),
                    message: e.to_string(),
                })?;
                let w = mcap::WriteOptions::new()
                    .compression(Some(mcap::Compression::Zstd))
                    .compression_level(ZSTD_LEVEL)
                    .chunk_size(Some(CHUNK_SIZE_BYTES))
                    .profile(h.profile)
                    .library(h.library)
                    .create(BufWriter::new(f))
                    .map_err(&werr)?;
                out = Some(w);
            }
            Record::Schema { header, data } => {
                if let Some(w) = out.as_mut()
                    && schemas.insert(header.id)
                {
                    w.add_schema_with_id(header.id, &header.name, &header.encoding, &data)
                        .map_err(&werr)?;
                    schema_records.insert(header.id, (header.name, header.encoding, data.into()));
                }
            }
            Record::Channel(c) => {
                if let Some(w) = out.as_mut()
                    && (c.schema_id == 0 || schema_records.contains_key(&c.schema_id))
                    && channels.insert(c.id)
                {
                    w.add_channel_with_id(
                        c.id,
                        c.schema_id,
                        &c.topic,
                        &c.message_encoding,
                        &c.metadata,
                    )
                    .map_err(&werr)?;
                }
            }
            Record::Message { header, data } => {
                let Some(w) = out.as_mut() else { continue };
                if !channels.contains(&header.channel_id) {
                    rec.orphan_messages += 1;
                    continue;
                }
                w.write_to_known_channel(&header, &data).map_err(&werr)?;
                rec.messages += 1;
                let t = header.log_time;
                rec.log_time_ns = Some(
                    rec.log_time_ns
                        .map_or((t, t), |(a, b)| (a.min(t), b.max(t))),
                );
            }
            Record::Metadata(m) => {
                if let Some(w) = out.as_mut() {
                    w.write_metadata(&m).map_err(&werr)?;
                }
            }
            Record::Attachment { header, data, .. } => {
                if let Some(w) = out.as_mut() {
                    w.attach(&mcap::Attachment {
                        log_time: header.log_time,
                        create_time: header.create_time,
                        name: header.name,
                        media_type: header.media_type,
                        data,
                    })
                    .map_err(&werr)?;
                }
            }
            // The end of the data section: what follows (summary, footer) is rebuilt by the writer.
            Record::DataEnd(_) => {
                rec.input_complete = true;
                break;
            }
            // Indexes and statistics are rebuilt by the writer; chunks arrive already opened.
            _ => {}
        }
    }
    let Some(mut w) = out else {
        return Err(RecoverError::NotMcap {
            path: input.to_owned(),
            message: "no header record".into(),
        });
    };
    w.finish().map_err(&werr)?;
    rec.channels = channels.len();
    Ok(rec)
}

#[cfg(test)]
mod tests {
    use super::super::{McapLog, object_schema};
    use super::*;

    fn dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("adcs-recover-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// A finished log with `n` ticks of 0.5 s, two channels, one message each per tick.
    fn write_log(path: &Path, n: u32) {
        let mut log = McapLog::create(path, 7_000_000_000, 3600.0).unwrap();
        let a = log
            .add_channel("/a", "A", &object_schema("A", &[("t_s", "number")]))
            .unwrap();
        let b = log
            .add_channel("/b", "B", &object_schema("B", &[("k", "integer")]))
            .unwrap();
        for k in 0..n {
            let t = f64::from(k) * 0.5;
            log.write(a, t, &serde_json::json!({ "t_s": t })).unwrap();
            log.write(b, t, &serde_json::json!({ "k": k })).unwrap();
        }
        log.finish().unwrap();
    }

    fn messages(path: &Path) -> Vec<(String, u32, u64, Vec<u8>)> {
        let bytes = std::fs::read(path).unwrap();
        mcap::MessageStream::new(&bytes)
            .unwrap()
            .map(|m| {
                let m = m.unwrap();
                (
                    m.channel.topic.clone(),
                    m.sequence,
                    m.log_time,
                    m.data.into_owned(),
                )
            })
            .collect()
    }

    #[test]
    fn a_complete_log_is_copied_message_for_message() {
        let d = dir("complete");
        let (src, dst) = (d.join("a.mcap"), d.join("b.mcap"));
        write_log(&src, 100);
        let r = recover(&src, &dst).unwrap();
        assert!(r.input_complete && r.stopped_at.is_none(), "{r}");
        assert_eq!((r.messages, r.channels), (200, 2));
        assert_eq!(
            r.log_time_ns,
            Some((7_000_000_000, 7_000_000_000 + 49_500_000_000))
        );
        assert_eq!(messages(&src), messages(&dst));
        assert_eq!(file_state(&dst), FileState::Complete { messages: 200 });
        std::fs::remove_dir_all(d).ok();
    }

    #[test]
    fn a_cut_log_keeps_every_whole_chunk_and_nothing_else() {
        // 100 s of ticks: chunks of FLUSH_SIM_S (10 s) each, so cutting the file anywhere leaves a
        // prefix of whole chunks, which is a prefix of the messages ending at a tick boundary.
        let d = dir("cut");
        let (src, cut, dst) = (d.join("a.mcap"), d.join("cut.mcap"), d.join("r.mcap"));
        write_log(&src, 200);
        let full = messages(&src);
        let bytes = std::fs::read(&src).unwrap();
        // Cuts inside the data section (a cut inside the summary loses no message).
        let data_len = mcap::read::footer(&bytes).unwrap().summary_start as f64;
        let mut last_count = usize::MAX;
        for frac in [0.95, 0.7, 0.5, 0.3, 0.12] {
            let n = (data_len * frac) as usize;
            std::fs::write(&cut, &bytes[..n]).unwrap();
            assert_eq!(file_state(&cut), FileState::Incomplete);
            let r = recover(&cut, &dst).unwrap();
            assert!(!r.input_complete && r.stopped_at.is_some(), "{r}");
            let got = messages(&dst);
            assert_eq!(got.len() as u64, r.messages);
            assert_eq!(&full[..got.len()], &got[..], "cut at {frac}");
            // Whole ticks only: both channels have the same number of messages.
            assert_eq!(got.len() % 2, 0);
            // The loss is one chunk at most: 10 s of ticks = 20 ticks = 40 messages, plus what lies
            // past the cut.
            let past_cut = full.len() - got.len();
            assert!(got.len() < last_count);
            // Messages are of near-equal size, so the cut removes about (1 - frac) of them; the slack
            // is the 40 of the cut chunk and 2 % of the messages for the unequal compressed sizes.
            assert!(
                past_cut as f64 <= full.len() as f64 * (1.02 - frac) + 40.0,
                "cut at {frac}: lost {past_cut}"
            );
            last_count = got.len();
            assert_eq!(
                file_state(&dst),
                FileState::Complete {
                    messages: r.messages
                }
            );
        }
        std::fs::remove_dir_all(d).ok();
    }

    #[test]
    fn a_small_cut_log_whose_chunks_inflate_past_its_length_is_recovered_whole() {
        // A chunk's uncompressed size exceeds the whole cut file's length: the reader's record limit
        // must not be the file length, or no chunk is opened.
        let d = dir("small");
        let (src, cut, dst) = (d.join("a.mcap"), d.join("cut.mcap"), d.join("r.mcap"));
        // Compressible payloads, so a chunk inflates to several times its stored length.
        let mut log = McapLog::create(&src, 7_000_000_000, 3600.0).unwrap();
        let a = log
            .add_channel("/a", "A", &object_schema("A", &[("pad", "string")]))
            .unwrap();
        let b = log
            .add_channel("/b", "B", &object_schema("B", &[("k", "integer")]))
            .unwrap();
        let pad = "x".repeat(500);
        for k in 0..80u32 {
            let t = f64::from(k) * 0.5;
            log.write(a, t, &serde_json::json!({ "pad": pad })).unwrap();
            log.write(b, t, &serde_json::json!({ "k": k })).unwrap();
        }
        log.finish().unwrap();
        let bytes = std::fs::read(&src).unwrap();
        let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
        let mut chunks = summary.chunk_indexes.clone();
        chunks.sort_by_key(|c| c.chunk_start_offset);
        assert!(chunks.len() >= 4, "{} chunks", chunks.len());
        // Cut inside the last chunk: every earlier chunk is whole.
        let last = chunks.last().unwrap();
        let n = usize::try_from(last.chunk_start_offset + last.chunk_length / 2).unwrap();
        let biggest = chunks.iter().map(|c| c.uncompressed_size).max().unwrap();
        assert!(
            biggest > n as u64,
            "premise: a chunk inflates to {biggest} > {n} bytes"
        );
        std::fs::write(&cut, &bytes[..n]).unwrap();
        let r = recover(&cut, &dst).unwrap();
        let whole: u64 = chunks[..chunks.len() - 1]
            .iter()
            .map(|c| {
                let t0 = c.message_start_time;
                let t1 = c.message_end_time;
                // Two messages per tick of 0.5 s, both ends included.
                2 * ((t1 - t0) / 500_000_000 + 1)
            })
            .sum();
        assert_eq!(r.messages, whole, "{r}");
        assert_eq!(messages(&dst), messages(&src)[..whole as usize]);
        std::fs::remove_dir_all(d).ok();
    }

    #[test]
    fn an_empty_file_is_reported_as_empty() {
        let d = dir("empty");
        let (src, dst) = (d.join("e.mcap"), d.join("r.mcap"));
        std::fs::write(&src, b"").unwrap();
        let e = recover(&src, &dst).unwrap_err();
        assert!(matches!(e, RecoverError::Empty { .. }), "{e}");
        assert!(e.to_string().contains("is empty"), "{e}");
        assert!(!dst.exists());
        std::fs::remove_dir_all(d).ok();
    }

    #[test]
    fn a_file_that_is_not_mcap_is_refused_with_its_name() {
        let d = dir("junk");
        let (src, dst) = (d.join("junk.mcap"), d.join("r.mcap"));
        std::fs::write(&src, b"this is not an mcap file at all").unwrap();
        let e = recover(&src, &dst).unwrap_err();
        assert!(matches!(e, RecoverError::NotMcap { .. }), "{e}");
        assert!(e.to_string().contains("junk.mcap"), "{e}");
        assert_eq!(file_state(&src), FileState::Incomplete);
        assert_eq!(file_state(&d.join("none.mcap")), FileState::Missing);
        assert_eq!(file_state(Path::new("/dev/zero")), FileState::NotAFile);
        std::fs::remove_dir_all(d).ok();
    }
}
