//! rosbag2 bags: a directory with a `metadata.yaml` and its storage files,
//! MCAP or sqlite3. [`read`] loads every message in log-time order;
//! [`writer::BagWriter`] writes MCAP with `ros2msg` schemas and a
//! `metadata.yaml` that `ros2 bag info`, the `rosbags` package and Foxglove
//! read. Messages are CDR ([`cdr`]).

pub mod cdr;
pub mod metadata;
mod read_mcap;
mod read_sqlite;
pub mod schema;
pub mod writer;

use std::path::{Path, PathBuf};

/// A bag that cannot be read or written.
#[derive(Debug, thiserror::Error)]
pub enum BagError {
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{path}: not a rosbag2 bag: {why}")]
    Metadata { path: PathBuf, why: String },
    #[error("{path}: storage `{0}` is not supported (mcap or sqlite3)", path = .1.display())]
    Storage(String, PathBuf),
    #[error("{path}: corrupt or truncated MCAP: {why}")]
    Mcap { path: PathBuf, why: String },
    #[error("{path}: corrupt or unreadable sqlite3 bag: {why}")]
    Sqlite { path: PathBuf, why: String },
    #[error("{path}: cannot write the bag: {why}")]
    Write { path: PathBuf, why: String },
}

/// A topic as the bag declares it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Topic {
    pub name: String,
    /// `package/msg/Type`.
    pub ty: String,
    pub serialization_format: String,
}

/// One recorded message.
#[derive(Clone, Debug, PartialEq)]
pub struct Message {
    /// When the recorder received it, ns since the epoch.
    pub log_time: u64,
    /// Index into the bag's topics.
    pub topic: usize,
    /// The serialized message (CDR with its encapsulation header).
    pub data: Vec<u8>,
}

/// A whole bag in memory.
#[derive(Clone, Debug, PartialEq)]
pub struct Bag {
    pub topics: Vec<Topic>,
    /// Sorted by log time; ties keep the storage's order.
    pub messages: Vec<Message>,
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> BagError + '_ {
    move |source| BagError::Io {
        path: path.to_owned(),
        source,
    }
}

/// Reads the bag in directory `dir`: every storage file its metadata
/// lists, in order.
pub fn read(dir: &Path) -> Result<Bag, BagError> {
    let meta = metadata::Metadata::read(dir)?;
    let mut bag = Bag {
        topics: Vec::new(),
        messages: Vec::new(),
    };
    for file in &meta.files {
        let path = dir.join(file);
        // A regular file, also through a link (never a device, a pipe or a
        // directory, which would be read without end).
        let kind = std::fs::metadata(&path).map_err(io(&path))?;
        if !kind.is_file() {
            return Err(BagError::Metadata {
                path: path.clone(),
                why: "the storage file is not a regular file".into(),
            });
        }
        match meta.storage.as_str() {
            "mcap" => read_mcap::read(&path, &mut bag)?,
            "sqlite3" => read_sqlite::read(&path, &mut bag)?,
            other => return Err(BagError::Storage(other.to_owned(), dir.to_owned())),
        }
    }
    // Topics the metadata declares but no file carried still exist.
    for t in meta.topics {
        if !bag.topics.iter().any(|b| b.name == t.name) {
            bag.topics.push(t);
        }
    }
    bag.messages.sort_by_key(|m| m.log_time);
    Ok(bag)
}

/// The index of topic `t` in `topics`, added if new.
fn topic_index(topics: &mut Vec<Topic>, t: Topic) -> usize {
    match topics.iter().position(|x| *x == t) {
        Some(i) => i,
        None => {
            topics.push(t);
            topics.len() - 1
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bag directory holding `metadata` (a `metadata.yaml` with `FILE`
    /// and `VERSION` and `COUNT` to fill in) and a file `data.mcap` that is
    /// whatever `data` makes it.
    fn bag_with(name: &str, file: &str, version: &str, count: &str, data: impl FnOnce(&Path)) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("fd_bag_{name}_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let yaml = format!(
            "rosbag2_bagfile_information:\n  version: {version}\n  storage_identifier: mcap\n  relative_file_paths: [{file}]\n  topics_with_message_count:\n    - topic_metadata: {{name: /lead/pose, type: geometry_msgs/msg/PoseStamped, serialization_format: cdr}}\n      message_count: {count}\n"
        );
        std::fs::write(dir.join("metadata.yaml"), yaml).unwrap();
        data(&dir.join("data.mcap"));
        dir
    }

    fn refused(dir: &Path, says: &str) {
        let e = read(dir).map(|_| ()).unwrap_err().to_string();
        assert!(e.contains(says), "{e}");
        std::fs::remove_dir_all(dir).unwrap();
    }

    /// What once made the replay read outside the bag or without end is
    /// refused, naming the file: a path that leaves the directory, a storage
    /// file that is a link to a device; and metadata the reader does not
    /// know.
    #[test]
    fn a_bag_cannot_make_the_reader_read_outside_itself() {
        let nothing = |_: &Path| ();
        refused(
            &bag_with("abs", "/dev/zero", "8", "1", nothing),
            "leaves the bag's directory",
        );
        refused(
            &bag_with("up", "../data.mcap", "8", "1", nothing),
            "leaves the bag's directory",
        );
        let device = |p: &Path| std::os::unix::fs::symlink("/dev/zero", p).unwrap();
        refused(&bag_with("dev", "data.mcap", "8", "1", device), "not a regular file");
        refused(&bag_with("v99", "data.mcap", "99", "1", nothing), "`version` 99");
        refused(&bag_with("neg", "data.mcap", "8", "-3", nothing), "message_count");
    }
}
