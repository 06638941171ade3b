//! Writing a rosbag2 bag: one MCAP file with a `ros2msg` schema per type
//! and a channel per topic, then `metadata.yaml`. The bag is written into
//! `<dir>.partial` and renamed to `<dir>` only when complete, so a failed
//! run never leaves a bag that looks whole.
//!
//! `<dir>.partial` is made afresh and locked (an exclusive lock on its
//! `.lock` file, held until the bag is in place): a second writer to the
//! same bag is refused while the first runs, and a `<dir>.partial` that
//! holds anything but what an interrupted writer leaves is refused, never
//! emptied. A full disk is said as such.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::{BagError, MAX_LOG_TIME, Topic, cdr, metadata, schema};

/// The lock file inside `<dir>.partial`.
const LOCK: &str = ".lock";

/// `e` said plainly: a full disk (ENOSPC) as such, not as an I/O error.
pub fn io_why(e: &std::io::Error) -> String {
    if e.kind() == std::io::ErrorKind::StorageFull {
        format!("the disk is full ({e})")
    } else {
        e.to_string()
    }
}

/// An MCAP writer's error with its cause (its own message for I/O is just
/// "I/O error").
fn mcap_why(e: mcap::McapError) -> String {
    match e {
        mcap::McapError::Io(e) => io_why(&e),
        e => e.to_string(),
    }
}

/// Makes and locks `partial` for writing `stem`'s bag; what an interrupted
/// writer left there (only its lock, MCAP file and metadata) is cleared,
/// anything else refused.
fn claim(partial: &Path, stem: &str) -> Result<File, String> {
    let mine = [LOCK.to_string(), format!("{stem}_0.mcap"), "metadata.yaml".into()];
    if let Some(parent) = partial.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|e| io_why(&e))?;
    }
    let fresh = match std::fs::create_dir(partial) {
        Ok(()) => true,
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => false,
        Err(e) => return Err(io_why(&e)),
    };
    let foreign = || {
        format!(
            "{} exists and is not a bag this writer left: remove it or choose another output",
            partial.display()
        )
    };
    if !fresh && !std::fs::symlink_metadata(partial).is_ok_and(|m| m.is_dir()) {
        return Err(foreign());
    }
    let lock = std::fs::OpenOptions::new()
        .write(true)
        .create(fresh)
        .truncate(false)
        .open(partial.join(LOCK))
        .map_err(|_| foreign())?;
    match lock.try_lock() {
        Ok(()) => {}
        Err(std::fs::TryLockError::WouldBlock) => {
            return Err(format!("another writer is writing it now (into {})", partial.display()));
        }
        Err(std::fs::TryLockError::Error(e)) => return Err(io_why(&e)),
    }
    if !fresh {
        let entries = std::fs::read_dir(partial).map_err(|e| io_why(&e))?;
        let names: Vec<String> = entries
            .map(|e| e.map(|e| e.file_name().to_string_lossy().into_owned()))
            .collect::<Result<_, _>>()
            .map_err(|e| io_why(&e))?;
        if names.iter().any(|n| !mine.contains(n)) {
            return Err(foreign());
        }
        for n in names.iter().filter(|n| *n != LOCK) {
            std::fs::remove_file(partial.join(n)).map_err(|e| io_why(&e))?;
        }
    }
    Ok(lock)
}

/// A bag being written.
pub struct BagWriter {
    dir: PathBuf,
    partial: PathBuf,
    /// The lock on `partial`, held while the bag is written.
    lock: File,
    file: String,
    mcap: mcap::Writer<BufWriter<File>>,
    /// Per topic: channel id, the topic, messages written.
    channels: Vec<(u16, Topic, u64)>,
    schemas: BTreeMap<String, u16>,
    span: Option<(u64, u64)>,
}

impl BagWriter {
    /// Starts the bag `dir`, which must not exist yet.
    pub fn create(dir: &Path) -> Result<Self, BagError> {
        let bad = |why: String| BagError::Write {
            path: dir.to_owned(),
            why,
        };
        if dir.exists() {
            return Err(bad("it exists already; choose a new directory".into()));
        }
        let mut partial = dir.as_os_str().to_owned();
        partial.push(".partial");
        let partial = PathBuf::from(partial);
        let stem = dir
            .file_name()
            .map_or("bag".into(), |n| n.to_string_lossy().into_owned());
        let lock = claim(&partial, &stem).map_err(bad)?;
        let file = format!("{stem}_0.mcap");
        let f = File::create(partial.join(&file)).map_err(|e| bad(io_why(&e)))?;
        let mcap = mcap::WriteOptions::new()
            .profile("ros2")
            .create(BufWriter::new(f))
            .map_err(|e| bad(mcap_why(e)))?;
        Ok(BagWriter {
            dir: dir.to_owned(),
            partial,
            lock,
            file,
            mcap,
            channels: Vec::new(),
            schemas: BTreeMap::new(),
            span: None,
        })
    }

    fn bad(&self, why: impl std::fmt::Display) -> BagError {
        BagError::Write {
            path: self.dir.clone(),
            why: why.to_string(),
        }
    }

    /// The channel of `topic` of type `ty`, made on first use.
    fn channel(&mut self, topic: &str, ty: &str) -> Result<usize, BagError> {
        if let Some(i) = self.channels.iter().position(|(_, t, _)| t.name == topic) {
            return Ok(i);
        }
        let schema_id = match self.schemas.get(ty) {
            Some(id) => *id,
            None => {
                let def = schema::ros2msg(ty).ok_or_else(|| self.bad(format!("no schema for {ty}")))?;
                let id = self
                    .mcap
                    .add_schema(ty, "ros2msg", def.as_bytes())
                    .map_err(|e| self.bad(mcap_why(e)))?;
                self.schemas.insert(ty.to_owned(), id);
                id
            }
        };
        let meta = BTreeMap::from([("offered_qos_profiles".to_string(), String::new())]);
        let id = self
            .mcap
            .add_channel(schema_id, topic, "cdr", &meta)
            .map_err(|e| self.bad(mcap_why(e)))?;
        self.channels.push((
            id,
            Topic {
                name: topic.to_owned(),
                ty: ty.to_owned(),
                serialization_format: "cdr".into(),
            },
            0,
        ));
        Ok(self.channels.len() - 1)
    }

    /// Writes `msg` on `topic` (type `ty`, `package/msg/Type`) at log time
    /// `t` ns.
    pub fn write<M: Serialize>(&mut self, topic: &str, ty: &str, t: u64, msg: &M) -> Result<(), BagError> {
        if t > MAX_LOG_TIME {
            return Err(BagError::LogTime {
                path: self.dir.clone(),
                t,
            });
        }
        let c = self.channel(topic, ty)?;
        let (id, _, n) = &mut self.channels[c];
        let header = mcap::records::MessageHeader {
            channel_id: *id,
            sequence: *n as u32,
            log_time: t,
            publish_time: t,
        };
        *n += 1;
        let data = cdr::encode(msg).map_err(|e| BagError::Write {
            path: self.dir.clone(),
            why: format!("{topic}: {e}"),
        })?;
        self.mcap
            .write_to_known_channel(&header, &data)
            .map_err(|e| self.bad(mcap_why(e)))?;
        self.span = Some(self.span.map_or((t, t), |(a, b)| (a.min(t), b.max(t))));
        Ok(())
    }

    /// Completes the MCAP file and the metadata and moves the bag into
    /// place.
    /// The bag is moved into place, if `dir` is still free (else it is
    /// left whole in `<dir>.partial`, and the error says so); any other
    /// failure (a full disk) removes what was written.
    pub fn finish(self) -> Result<PathBuf, BagError> {
        let BagWriter {
            dir,
            partial,
            lock,
            file,
            mut mcap,
            channels,
            span,
            ..
        } = self;
        let bad = |why: String| BagError::Write { path: dir.clone(), why };
        let written = (|| {
            mcap.finish().map_err(mcap_why)?;
            // The buffered writer's last bytes, and their error.
            let f = mcap.into_inner().into_inner().map_err(|e| io_why(e.error()))?;
            f.sync_all().map_err(|e| io_why(&e))?;
            let (start, end) = span.unwrap_or((0, 0));
            let topics: Vec<(Topic, u64)> = channels.iter().map(|(_, t, n)| (t.clone(), *n)).collect();
            let text = metadata::render(&file, &topics, start, end);
            std::fs::write(partial.join("metadata.yaml"), text).map_err(|e| io_why(&e))
        })();
        if let Err(why) = written {
            remove(&partial, &file);
            return Err(bad(why));
        }
        if dir.exists() {
            return Err(bad(format!(
                "it appeared while the bag was written; the bag is left in {}",
                partial.display()
            )));
        }
        std::fs::remove_file(partial.join(LOCK)).map_err(|e| bad(io_why(&e)))?;
        std::fs::rename(&partial, &dir).map_err(|e| bad(io_why(&e)))?;
        drop(lock);
        Ok(dir)
    }

    /// Gives up: removes what this writer wrote, and `<dir>.partial` once
    /// empty.
    pub fn abandon(self) {
        remove(&self.partial, &self.file);
    }
}

/// Removes a writer's files from `partial` (its MCAP `file`, the metadata,
/// the lock), and `partial` once empty: never anything else.
fn remove(partial: &Path, file: &str) {
    for name in [file, "metadata.yaml", LOCK] {
        let _ = std::fs::remove_file(partial.join(name));
    }
    let _ = std::fs::remove_dir(partial);
}
#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("fd_writer_{name}_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir.join("out")
    }

    /// A full disk is named: the MCAP writer's own message is "I/O error".
    #[test]
    fn a_full_disk_is_said_as_such() {
        let full = std::io::Error::from_raw_os_error(28);
        assert!(mcap_why(mcap::McapError::Io(full)).starts_with("the disk is full"));
        let other = std::io::Error::from_raw_os_error(5);
        assert!(!mcap_why(mcap::McapError::Io(other)).contains("full"));
    }

    /// A foreign file in `OUT.partial` is refused and left; a second
    /// writer to one bag is refused while the first runs, and gets in once
    /// it is done; what an interrupted writer left is cleared.
    #[test]
    fn partial_bags_are_locked_and_foreign_ones_kept() {
        let out = scratch("lock");
        let partial = out.with_extension("partial");
        std::fs::create_dir_all(&partial).unwrap();
        std::fs::write(partial.join("thesis.tex"), "mine").unwrap();
        let e = BagWriter::create(&out).err().unwrap().to_string();
        assert!(e.contains("not a bag this writer left"), "{e}");
        assert_eq!(std::fs::read_to_string(partial.join("thesis.tex")).unwrap(), "mine");
        std::fs::remove_dir_all(&partial).unwrap();

        let first = BagWriter::create(&out).unwrap();
        let e = BagWriter::create(&out).err().unwrap().to_string();
        assert!(e.contains("another writer is writing it now"), "{e}");
        // Interrupted (never finished, never abandoned): its lock is gone
        // with it, and its files are cleared by the next writer.
        drop(first);
        let mut second = BagWriter::create(&out).unwrap();
        second
            .write(
                "/a",
                "builtin_interfaces/msg/Time",
                5,
                &crate::node::msgs::Time::from_nanos(0),
            )
            .unwrap();
        let e = second
            .write(
                "/a",
                "builtin_interfaces/msg/Time",
                u64::MAX,
                &crate::node::msgs::Time::from_nanos(0),
            )
            .unwrap_err()
            .to_string();
        assert!(e.contains("beyond"), "{e}");
        let bag = second.finish().unwrap();
        assert!(bag.join("out_0.mcap").is_file() && !bag.join(LOCK).exists() && !partial.exists());
        std::fs::remove_dir_all(out.parent().unwrap()).unwrap();
    }
}
