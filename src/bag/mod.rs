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
