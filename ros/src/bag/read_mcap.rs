//! Reading an MCAP storage file in bounded memory: one record at a time
//! from the file, each checked before the `mcap` crate parses it.
//!
//! The crate reserves a field's length before reading it, so that a length
//! of 4 GB in a 1 kB file would abort the process (found by `fuzz/` target
//! `bag`; the regression file is `fuzz/regressions/bag_mcap_string_length_oom`).
//! [`Checked`] therefore passes a record on only once it has been read
//! whole, is at most [`RECORD_LIMIT`] long, and every length-prefixed field
//! in it (and in the records of an uncompressed chunk) fits in what
//! contains it. A compressed chunk's records are left to the crate, with its
//! decompressed size bounded by the same limit.

use std::fs::File;
use std::io::{self, BufReader, Read};
use std::path::{Path, PathBuf};

use super::{BagError, Message, Topic, io as io_error, topic_index};

/// The longest record read (a chunk counts its decompressed size too):
/// 256 MiB, beyond any rosbag2 chunk or pose message by far.
pub const RECORD_LIMIT: u64 = 256 << 20;

const MAGIC: &[u8; 8] = b"\x89MCAP0\r\n";

/// The messages of one MCAP file, in file order.
pub struct Messages {
    path: PathBuf,
    inner: mcap::io::MessageReader<Checked<BufReader<File>>>,
    /// Channel id to topic index, as channels are met.
    channels: Vec<(u16, usize)>,
    read: usize,
}

impl Messages {
    /// Opens the MCAP file at `path`.
    pub fn open(path: &Path) -> Result<Self, BagError> {
        let file = File::open(path).map_err(io_error(path))?;
        let options = mcap::sans_io::LinearReaderOptions::default().with_record_length_limit(RECORD_LIMIT as usize);
        Ok(Self {
            path: path.to_owned(),
            inner: mcap::io::MessageReader::new_with_options(Checked::new(BufReader::new(file)), options),
            channels: Vec::new(),
            read: 0,
        })
    }

    /// The next message, its topic added to `topics` if new.
    pub fn next(&mut self, topics: &mut Vec<Topic>) -> Option<Result<Message, BagError>> {
        let m = match self.inner.next()? {
            Ok(m) => m,
            Err(e) => {
                // A record [`Checked`] refused says why in its I/O error.
                let why = match e {
                    mcap::McapError::Io(e) => e.to_string(),
                    e => e.to_string(),
                };
                return Some(Err(BagError::Mcap {
                    path: self.path.clone(),
                    why: format!("{why} (after {} messages)", self.read),
                }));
            }
        };
        self.read += 1;
        let topic = match self.channels.iter().find(|(id, _)| *id == m.channel.id) {
            Some(&(_, topic)) => topic,
            None => {
                let ty = m.channel.schema.as_ref().map_or(String::new(), |s| s.name.clone());
                let topic = topic_index(
                    topics,
                    Topic {
                        name: m.channel.topic.clone(),
                        ty,
                        serialization_format: m.channel.message_encoding.clone(),
                    },
                );
                self.channels.push((m.channel.id, topic));
                topic
            }
        };
        Some(Ok(Message {
            log_time: m.log_time,
            topic,
            data: m.data.into_owned(),
        }))
    }
}

/// An MCAP byte stream that hands on whole, checked records (and the
/// magic at either end), and refuses with an [`io::ErrorKind::InvalidData`]
/// error naming the record what does not fit.
struct Checked<R> {
    source: R,
    /// The bytes checked and not yet handed on.
    record: Vec<u8>,
    handed: usize,
    /// Where in the file the next record starts.
    at: u64,
    started: bool,
}

impl<R: Read> Checked<R> {
    fn new(source: R) -> Self {
        Self {
            source,
            record: Vec::new(),
            handed: 0,
            at: 0,
            started: false,
        }
    }

    /// Reads the next magic or record into `self.record` (left empty at
    /// the end of the file).
    fn fill(&mut self) -> io::Result<()> {
        self.record.clear();
        self.handed = 0;
        let refuse = |why: String| io::Error::new(io::ErrorKind::InvalidData, why);
        let start = self.at;
        if !self.started {
            self.started = true;
            (&mut self.source).take(8).read_to_end(&mut self.record)?;
            if self.record != MAGIC {
                return Err(refuse("no MCAP magic at the start".into()));
            }
            self.at = 8;
            return Ok(());
        }
        (&mut self.source).take(9).read_to_end(&mut self.record)?;
        if self.record.is_empty() {
            return Ok(());
        }
        // The magic that ends the file (0x89 is no record's opcode).
        if self.record.starts_with(MAGIC) || (self.record.len() < 9 && MAGIC.starts_with(&self.record)) {
            self.at += self.record.len() as u64;
            return Ok(());
        }
        if self.record.len() < 9 {
            return Err(refuse(format!(
                "the file ends inside the record header at byte {start}"
            )));
        }
        let opcode = self.record[0];
        let len = u64::from_le_bytes(self.record[1..9].try_into().unwrap_or_default());
        if len > RECORD_LIMIT {
            return Err(refuse(format!(
                "record 0x{opcode:02x} at byte {start} claims {len} bytes, more than the reader's limit of {RECORD_LIMIT}"
            )));
        }
        // Read, not reserved: a length beyond the file costs nothing.
        (&mut self.source).take(len).read_to_end(&mut self.record)?;
        let body = &self.record[9..];
        if (body.len() as u64) < len {
            return Err(refuse(format!(
                "record 0x{opcode:02x} at byte {start} claims {len} bytes, more than the file holds"
            )));
        }
        record_fits(opcode, body, start).map_err(refuse)?;
        self.at += 9 + len;
        Ok(())
    }
}

impl<R: Read> Read for Checked<R> {
    fn read(&mut self, out: &mut [u8]) -> io::Result<usize> {
        if self.handed == self.record.len() {
            self.fill()?;
        }
        let n = out.len().min(self.record.len() - self.handed);
        out[..n].copy_from_slice(&self.record[self.handed..self.handed + n]);
        self.handed += n;
        Ok(n)
    }
}

/// The fields of a record, as far as the length check needs them.
#[derive(Clone, Copy)]
enum Field {
    U16,
    U32,
    U64,
    /// A `u32`-length-prefixed string or byte array.
    Prefixed32,
    /// A `u64`-length-prefixed byte array.
    Prefixed64,
}

/// The layout up to the last length-prefixed field of every record that
/// has one (MCAP specification, version 0).
fn layout(opcode: u8) -> &'static [Field] {
    use Field::*;
    match opcode {
        0x01 => &[Prefixed32, Prefixed32],                             // Header
        0x03 => &[U16, Prefixed32, Prefixed32, Prefixed32],            // Schema
        0x04 => &[U16, U16, Prefixed32, Prefixed32, Prefixed32],       // Channel
        0x06 => &[U64, U64, U64, U32, Prefixed32, Prefixed64],         // Chunk
        0x07 => &[U16, Prefixed32],                                    // MessageIndex
        0x08 => &[U64, U64, U64, U64, Prefixed32, U64, Prefixed32],    // ChunkIndex
        0x09 => &[U64, U64, Prefixed32, Prefixed32, Prefixed64],       // Attachment
        0x0A => &[U64, U64, U64, U64, U64, Prefixed32, Prefixed32],    // AttachmentIndex
        0x0B => &[U64, U16, U32, U32, U32, U32, U64, U64, Prefixed32], // Statistics
        0x0C => &[Prefixed32, Prefixed32],                             // Metadata
        0x0D => &[U64, U64, Prefixed32],                               // MetadataIndex
        _ => &[],
    }
}

/// The records of an uncompressed chunk, `at` the file offset of the first.
fn records_fit(mut rest: &[u8], mut at: u64) -> Result<(), String> {
    while !rest.is_empty() {
        let opcode = rest[0];
        let len = rest
            .get(1..9)
            .map_or(u64::MAX, |b| u64::from_le_bytes(b.try_into().unwrap_or_default()));
        let Some(body) = rest.get(9..).filter(|b| len <= b.len() as u64) else {
            return Err(format!(
                "record 0x{opcode:02x} at byte {at} claims {len} bytes, more than its chunk holds"
            ));
        };
        record_fits(opcode, &body[..len as usize], at)?;
        rest = &body[len as usize..];
        at += 9 + len;
    }
    Ok(())
}

/// Checks one record's length-prefixed fields against its `body`, `at` its
/// file offset (for the message).
fn record_fits(opcode: u8, body: &[u8], at: u64) -> Result<(), String> {
    let mut i = 0;
    let mut compression_empty = false;
    for (k, field) in layout(opcode).iter().enumerate() {
        let (width, prefixed) = match field {
            Field::U16 => (2, false),
            Field::U32 => (4, false),
            Field::U64 => (8, false),
            Field::Prefixed32 => (4, true),
            Field::Prefixed64 => (8, true),
        };
        let Some(raw) = body.get(i..i + width) else {
            return Err(format!("record 0x{opcode:02x} at byte {at} ends inside its field {k}"));
        };
        i += width;
        let n = raw.iter().rev().fold(0u64, |v, b| (v << 8) | u64::from(*b));
        // A chunk's decompressed size (field 2) is bounded like a record.
        if opcode == 0x06 && k == 2 && n > RECORD_LIMIT {
            return Err(format!(
                "chunk at byte {at} decompresses to {n} bytes, more than the reader's limit of {RECORD_LIMIT}"
            ));
        }
        if !prefixed {
            continue;
        }
        if n > (body.len() - i) as u64 {
            return Err(format!(
                "record 0x{opcode:02x} at byte {at}: field {k} claims {n} bytes, more than its record's {}",
                body.len() - i
            ));
        }
        let field = &body[i..i + n as usize];
        // The string maps of a channel (field 4) and of metadata (1).
        if (opcode == 0x04 && k == 4) || (opcode == 0x0C && k == 1) {
            strings_fit(field).map_err(|why| format!("record 0x{opcode:02x} at byte {at}: {why}"))?;
        }
        // A chunk's compression (field 4) and its records (5).
        if opcode == 0x06 && k == 4 {
            compression_empty = field.is_empty();
        }
        if opcode == 0x06 && k == 5 && compression_empty {
            records_fit(field, at + 9 + i as u64)?;
        }
        i += n as usize;
    }
    Ok(())
}

/// The `u32`-length-prefixed strings of a map, each within it.
fn strings_fit(mut map: &[u8]) -> Result<(), String> {
    while !map.is_empty() {
        let Some(raw) = map.get(..4) else {
            return Err("a map ends inside a string's length".into());
        };
        let n = u32::from_le_bytes(raw.try_into().unwrap_or_default()) as usize;
        if n > map.len() - 4 {
            return Err(format!(
                "a map's string claims {n} bytes, more than the map's {}",
                map.len() - 4
            ));
        }
        map = &map[4 + n..];
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What [`Checked`] makes of `bytes`: how many it handed on, or why not.
    fn checked(bytes: &[u8]) -> Result<u64, String> {
        io::copy(&mut Checked::new(bytes), &mut io::sink()).map_err(|e| e.to_string())
    }

    /// The fuzzer's file (its first byte chose the MCAP case): a string
    /// length of 4 GB in a 34 kB file is refused, where the `mcap` crate
    /// once tried to reserve it; a record longer than the file or than the
    /// limit is refused before it is read; the golden bags pass whole.
    #[test]
    fn lengths_that_do_not_fit_are_refused_before_the_crate_reads_them() {
        let found = include_bytes!("../../../fuzz/regressions/bag_mcap_string_length_oom");
        let e = checked(&found[1..]).unwrap_err();
        assert!(e.contains("claims"), "{e}");
        let golden: &[u8] = include_bytes!("../../../tests/data/formation3_2s/formation3_2s.mcap");
        assert_eq!(checked(golden), Ok(golden.len() as u64));
        let written: &[u8] = include_bytes!("../../../tests/data/formation3_2s_replay/formation3_2s_replay_0.mcap");
        assert_eq!(checked(written), Ok(written.len() as u64));
        let mut huge = MAGIC.to_vec();
        huge.push(0x03);
        huge.extend((RECORD_LIMIT + 1).to_le_bytes());
        let e = checked(&huge).unwrap_err();
        assert!(e.contains("more than the reader's limit"), "{e}");
        huge[9..17].copy_from_slice(&1000u64.to_le_bytes());
        let e = checked(&huge).unwrap_err();
        assert!(e.contains("more than the file holds"), "{e}");
    }

    /// The golden bag's file streams its 240 messages on its six topics.
    #[test]
    fn the_golden_file_streams_every_message() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/formation3_2s/formation3_2s.mcap");
        let mut file = Messages::open(&path).unwrap();
        let mut topics = Vec::new();
        let mut n = 0;
        let mut last = 0;
        while let Some(m) = file.next(&mut topics) {
            let m = m.unwrap();
            assert!(m.log_time >= last, "in log-time order");
            last = m.log_time;
            n += 1;
        }
        assert_eq!((n, topics.len()), (240, 6));
    }
}
