//! Bounded reads and echoes, defined once for every reader and printer.
//!
//! Every file this project reads (parameters, scenes, a bag's
//! `metadata.yaml`, an enclave's certificates) must be a regular file, also
//! through a link, and is read up to a limit: `/dev/zero`, a pipe or a
//! directory would otherwise be read until memory runs out. Every string an
//! input brings (a frame id, a decoder's complaint, an id in a forged
//! advice) is repeated in messages, `/diagnostics`, logs and terminals at
//! most [`ECHO_LIMIT`] bytes, its control and bidirectional-format
//! characters escaped, so that it can neither flood nor drive a terminal.

use std::io::{Error, ErrorKind, Read};
use std::path::Path;

/// The largest text file read (a parameters file, a scene, a bag's
/// `metadata.yaml`), bytes: the largest real one is a few kB.
pub const TEXT_LIMIT: u64 = 16 << 20;

/// The most bytes of an input string repeated anywhere, the ellipsis
/// included.
pub const ECHO_LIMIT: usize = 256;

/// `Ok` when `path` is a regular file, also through a link; checked
/// before a file is opened, since opening a pipe blocks. A bag's storage
/// files, streamed in bounded memory, are checked with it too.
pub fn regular_file(path: &Path) -> std::io::Result<()> {
    if std::fs::metadata(path)?.is_file() {
        Ok(())
    } else {
        Err(Error::new(
            ErrorKind::InvalidInput,
            "not a regular file (a device, a pipe or a directory is not read)",
        ))
    }
}

/// The bytes of the regular file `path`, refused when it is anything else
/// or longer than `limit` bytes. The errors are `std::io::Error`s, so that
/// each reader names its file as it always has.
pub fn read(path: &Path, limit: u64) -> std::io::Result<Vec<u8>> {
    regular_file(path)?;
    let file = std::fs::File::open(path)?;
    let too_large = || {
        Error::new(
            ErrorKind::FileTooLarge,
            format!("larger than the {limit} bytes this reader takes"),
        )
    };
    if file.metadata()?.len() > limit {
        return Err(too_large());
    }
    let mut bytes = Vec::new();
    // One byte more than the limit: a file that grew since it was measured.
    file.take(limit.saturating_add(1)).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(too_large());
    }
    Ok(bytes)
}

/// [`read`] as UTF-8 text, at most [`TEXT_LIMIT`] bytes.
pub fn read_text(path: &Path) -> std::io::Result<String> {
    String::from_utf8(read(path, TEXT_LIMIT)?).map_err(|_| Error::new(ErrorKind::InvalidData, "not UTF-8 text"))
}

/// Whether `c` would act on a terminal or reorder the text around it.
fn unsafe_to_print(c: char) -> bool {
    c.is_control() || matches!(c, '\u{200b}'..='\u{200f}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}')
}

/// `s` fit to be repeated: control characters escaped (`\u{1b}`, `\n`),
/// cut at [`ECHO_LIMIT`] bytes with an ellipsis.
pub fn echo(s: &str) -> String {
    echo_within(s, ECHO_LIMIT)
}

/// [`echo`] with a limit of `limit` bytes.
pub fn echo_within(s: &str, limit: usize) -> String {
    const MORE: &str = "…";
    let mut out = String::with_capacity(s.len().min(limit + 16));
    for c in s.chars() {
        if unsafe_to_print(c) {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
        if out.len() > limit {
            let mut cut = limit.saturating_sub(MORE.len());
            while !out.is_char_boundary(cut) {
                cut -= 1;
            }
            out.truncate(cut);
            out.push_str(MORE);
            break;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A device, a directory and a file over the limit are refused before
    /// they are read whole; a small regular file is read.
    #[test]
    fn reads_regular_files_up_to_a_limit() {
        let e = read(Path::new("/dev/zero"), 1 << 20).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::InvalidInput, "{e}");
        let e = read(Path::new("/tmp"), 1 << 20).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::InvalidInput, "{e}");
        let dir = std::env::temp_dir().join(format!("fd_bounded_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("ten");
        std::fs::write(&f, b"0123456789").unwrap();
        assert_eq!(read(&f, 10).unwrap(), b"0123456789");
        let e = read(&f, 9).unwrap_err();
        assert_eq!(e.kind(), ErrorKind::FileTooLarge, "{e}");
        assert!(e.to_string().contains("9 bytes"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Escapes and bidi overrides come back as text; a long string is cut
    /// at the limit, on a character boundary, with an ellipsis.
    #[test]
    fn echoes_are_escaped_and_bounded() {
        assert_eq!(echo("world"), "world");
        assert_eq!(echo("a\u{1b}[2Jb\nc\u{202e}"), "a\\u{1b}[2Jb\\nc\\u{202e}");
        let long = "é".repeat(30_000);
        let e = echo(&long);
        assert!(e.len() <= ECHO_LIMIT, "{}", e.len());
        assert!(e.ends_with('…') && e.starts_with("éé"), "{e}");
        // Exactly at the limit: whole, no ellipsis.
        let fit = "x".repeat(ECHO_LIMIT);
        assert_eq!(echo(&fit), fit);
        assert_eq!(echo_within("abcdef", 5), "ab…");
    }
}
