//! Reading an MCAP storage file.

use std::path::Path;

use super::{Bag, BagError, Message, Topic, io, topic_index};

/// Appends the messages of the MCAP file at `path` to `bag`.
pub fn read(path: &Path, bag: &mut Bag) -> Result<(), BagError> {
    let bytes = std::fs::read(path).map_err(io(path))?;
    lengths_fit(&bytes).map_err(|why| BagError::Mcap {
        path: path.to_owned(),
        why,
    })?;
    let bad = |e: mcap::McapError, at: usize| BagError::Mcap {
        path: path.to_owned(),
        why: format!("{e} (after {at} messages)"),
    };
    let stream = mcap::MessageStream::new(&bytes).map_err(|e| bad(e, 0))?;
    for (read, m) in stream.enumerate() {
        let m = m.map_err(|e| bad(e, read))?;
        let ty = m.channel.schema.as_ref().map_or(String::new(), |s| s.name.clone());
        let topic = topic_index(
            &mut bag.topics,
            Topic {
                name: m.channel.topic.clone(),
                ty,
                serialization_format: m.channel.message_encoding.clone(),
            },
        );
        bag.messages.push(Message {
            log_time: m.log_time,
            topic,
            data: m.data.into_owned(),
        });
    }
    Ok(())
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

/// Checks that every record, and every length-prefixed field of one (and
/// of the records in an uncompressed chunk), fits in what contains it,
/// before the `mcap` crate reads the file: it reserves a field's length
/// before reading it, so that a length of 4 GB in a 1 kB file aborts the
/// process (found by `fuzz/` target `bag`; the regression file is
/// `fuzz/regressions/bag_mcap_string_length_oom`). Records inside
/// compressed chunks are left to the crate.
fn lengths_fit(bytes: &[u8]) -> Result<(), String> {
    const MAGIC: &[u8] = b"\x89MCAP0\r\n";
    if !bytes.starts_with(MAGIC) {
        return Err("no MCAP magic at the start".into());
    }
    records_fit(&bytes[MAGIC.len()..], MAGIC.len())
}

fn records_fit(mut rest: &[u8], mut at: usize) -> Result<(), String> {
    let u64_at = |b: &[u8], i: usize| -> Option<u64> { Some(u64::from_le_bytes(b.get(i..i + 8)?.try_into().ok()?)) };
    while rest.len() >= 9 {
        let opcode = rest[0];
        let len = u64_at(rest, 1).unwrap_or(u64::MAX);
        let body = rest.get(9..).filter(|b| len <= b.len() as u64);
        let Some(body) = body.map(|b| &b[..len as usize]) else {
            // The trailing magic ends a file; anything else is truncated.
            if rest.starts_with(b"\x89MCAP0\r\n") {
                return Ok(());
            }
            return Err(format!(
                "record 0x{opcode:02x} at byte {at} claims {len} bytes, more than the file holds"
            ));
        };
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
            if prefixed {
                let n = raw.iter().rev().fold(0u64, |v, b| (v << 8) | u64::from(*b));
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
                    records_fit(field, at + 9 + i)?;
                }
                i += n as usize;
            }
        }
        rest = &rest[9 + len as usize..];
        at += 9 + len as usize;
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

    /// The fuzzer's file (its first byte chose the MCAP case): a
    /// string length of 4 GB in a 34 kB file is refused, where the `mcap`
    /// crate once tried to reserve it; the golden bag's file passes.
    #[test]
    fn lengths_that_do_not_fit_are_refused_before_the_crate_reads_them() {
        let found = include_bytes!("../../fuzz/regressions/bag_mcap_string_length_oom");
        let e = lengths_fit(&found[1..]).unwrap_err();
        assert!(e.contains("claims"), "{e}");
        let golden = include_bytes!("../../tests/data/formation3_2s/formation3_2s.mcap");
        assert_eq!(lengths_fit(golden), Ok(()));
        let written = include_bytes!("../../tests/data/formation3_2s_replay/formation3_2s_replay_0.mcap");
        assert_eq!(lengths_fit(written), Ok(()));
    }
}
