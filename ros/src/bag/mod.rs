//! rosbag2 bags: a directory with a `metadata.yaml` and its storage files,
//! MCAP or sqlite3. [`BagReader`] streams the messages in log-time order in
//! bounded memory; `writer::BagWriter` writes MCAP with `ros2msg` schemas
//! and a `metadata.yaml` that `ros2 bag info`, the `rosbags` package and
//! Foxglove read. Messages are CDR ([`cdr`]).

pub mod cdr;
pub(crate) mod metadata;
mod read_mcap;
mod read_sqlite;
pub(crate) mod schema;
pub(crate) mod writer;

use std::path::{Path, PathBuf};

/// A bag that cannot be read or written.
#[derive(Debug, thiserror::Error)]
pub enum BagError {
    /// A file cannot be opened, read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// `metadata.yaml` cannot be read, or is not a rosbag2 bag's.
    #[error("{path}: not a rosbag2 bag: {why}")]
    Metadata {
        /// The bag's `metadata.yaml`.
        path: PathBuf,
        /// What is wrong with it.
        why: String,
    },
    /// The metadata's storage identifier (first field) is neither `mcap`
    /// nor `sqlite3`; the second field is the bag's directory.
    #[error("{path}: storage `{0}` is not supported (mcap or sqlite3)", path = .1.display())]
    Storage(String, PathBuf),
    /// A storage file is not MCAP as it should be.
    #[error("{path}: corrupt or truncated MCAP: {why}")]
    Mcap {
        /// The MCAP file.
        path: PathBuf,
        /// What is wrong, and after how many messages.
        why: String,
    },
    /// A sqlite3 storage file cannot be read as a rosbag2 database.
    #[error("{path}: corrupt or unreadable sqlite3 bag: {why}")]
    Sqlite {
        /// The sqlite3 file.
        path: PathBuf,
        /// What is wrong with it.
        why: String,
    },
    /// The bag cannot be written.
    #[error("{path}: cannot write the bag: {why}")]
    Write {
        /// The bag's directory.
        path: PathBuf,
        /// What failed.
        why: String,
    },
    /// A message's log time is beyond [`MAX_LOG_TIME`].
    #[error(
        "{path}: a message's log time, {t} ns, is beyond the {MAX_LOG_TIME} ns a ROS time holds (i64, the year 2262)"
    )]
    LogTime {
        /// The bag's directory.
        path: PathBuf,
        /// The log time, ns since the epoch.
        t: u64,
    },
}

/// The latest log time a message may have, ns since the epoch: a ROS time
/// is an i64 of nanoseconds, and a later one would wrap to before 1970.
pub const MAX_LOG_TIME: u64 = i64::MAX as u64;

/// A topic as the bag declares it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Topic {
    /// The topic's name, as recorded, e.g. `/lead/pose`.
    pub name: String,
    /// `package/msg/Type`.
    pub ty: String,
    /// How its messages are serialized, `cdr` in a ROS 2 bag (the MCAP
    /// channel's message encoding, or the metadata's or database's
    /// `serialization_format`).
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

fn io(path: &Path) -> impl Fn(std::io::Error) -> BagError + '_ {
    move |source| BagError::Io {
        path: path.to_owned(),
        source,
    }
}

/// How far the reader looks ahead to put messages in log-time order: a
/// recorder writes them as they arrive, so a file is in log-time order but
/// for the jitter between topics, far inside this window.
const WINDOW_MESSAGES: usize = 10_000;
/// The window's bound in bytes, for bags of large messages.
const WINDOW_BYTES: usize = 64 << 20;

/// One storage file being read.
#[allow(clippy::large_enum_variant)] // one per reader, never moved in a loop
enum Storage {
    Mcap(read_mcap::Messages),
    Sqlite(read_sqlite::Messages),
}

/// A message waiting in the window: ordered by log time, then by the order
/// read.
struct Pending(u64, u64, Message);

impl PartialEq for Pending {
    fn eq(&self, other: &Self) -> bool {
        (self.0, self.1) == (other.0, other.1)
    }
}
impl Eq for Pending {}
impl PartialOrd for Pending {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Pending {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        (other.0, other.1).cmp(&(self.0, self.1))
    }
}

/// A bag opened for reading: its storage files one after the other, their
/// messages put in log-time order through a window of
/// `WINDOW_MESSAGES` messages (at most `WINDOW_BYTES`); memory stays
/// within the window and one storage record, whatever the bag's size.
///
/// A message that comes later than the window can reorder it (older than
/// one already handed on) is handed on as soon as it is read, and counted in
/// [`BagReader::late`]: the same bag gives the same messages in the same
/// order.
pub struct BagReader {
    dir: PathBuf,
    meta: metadata::Metadata,
    /// The metadata's topics, then those the files add.
    topics: Vec<Topic>,
    next_file: usize,
    storage: Option<Storage>,
    window: std::collections::BinaryHeap<Pending>,
    window_bytes: usize,
    read: u64,
    last: u64,
    late: usize,
    failed: bool,
}

impl BagReader {
    /// Opens the bag in directory `dir`.
    pub fn open(dir: &Path) -> Result<Self, BagError> {
        let meta = metadata::Metadata::read(dir)?;
        if !matches!(meta.storage.as_str(), "mcap" | "sqlite3") {
            return Err(BagError::Storage(meta.storage.clone(), dir.to_owned()));
        }
        Ok(Self {
            dir: dir.to_owned(),
            topics: meta.topics.clone(),
            meta,
            next_file: 0,
            storage: None,
            window: std::collections::BinaryHeap::new(),
            window_bytes: 0,
            read: 0,
            last: 0,
            late: 0,
            failed: false,
        })
    }

    /// The topics met so far: the metadata's first, then any a storage
    /// file adds. A message's `topic` indexes this list.
    pub fn topics(&self) -> &[Topic] {
        &self.topics
    }

    /// The number of messages the metadata declares.
    pub fn declared_messages(&self) -> u64 {
        self.meta.messages
    }

    /// Messages handed on out of log-time order (see [`BagReader`]).
    pub fn late(&self) -> usize {
        self.late
    }

    /// Opens the next storage file; `None` when there is none.
    fn open_next(&mut self) -> Option<Result<Storage, BagError>> {
        let file = self.meta.files.get(self.next_file)?;
        self.next_file += 1;
        let path = self.dir.join(file);
        let opened = match crate::bounded::regular_file(&path) {
            Err(e) => Err(io(&path)(e)),
            Ok(()) if self.meta.storage == "mcap" => read_mcap::Messages::open(&path).map(Storage::Mcap),
            Ok(()) => read_sqlite::Messages::open(&path, &mut self.topics).map(Storage::Sqlite),
        };
        Some(opened)
    }

    /// The next message in storage order, across the files.
    fn next_stored(&mut self) -> Option<Result<Message, BagError>> {
        loop {
            let next = match &mut self.storage {
                Some(Storage::Mcap(m)) => m.next(&mut self.topics),
                Some(Storage::Sqlite(m)) => m.next(),
                None => None,
            };
            if next.is_some() {
                return next;
            }
            match self.open_next()? {
                Ok(s) => self.storage = Some(s),
                Err(e) => return Some(Err(e)),
            }
        }
    }
}

impl Iterator for BagReader {
    type Item = Result<Message, BagError>;

    fn next(&mut self) -> Option<Self::Item> {
        while !self.failed && self.window.len() < WINDOW_MESSAGES && self.window_bytes < WINDOW_BYTES {
            match self.next_stored() {
                Some(Ok(m)) if m.log_time > MAX_LOG_TIME => {
                    self.failed = true;
                    return Some(Err(BagError::LogTime {
                        path: self.dir.clone(),
                        t: m.log_time,
                    }));
                }
                Some(Ok(m)) => {
                    self.window_bytes += m.data.len();
                    self.window.push(Pending(m.log_time, self.read, m));
                    self.read += 1;
                }
                Some(Err(e)) => {
                    self.failed = true;
                    return Some(Err(e));
                }
                None => break,
            }
        }
        let Pending(t, _, m) = self.window.pop()?;
        self.window_bytes -= m.data.len();
        if t < self.last {
            self.late += 1;
        }
        self.last = self.last.max(t);
        Some(Ok(m))
    }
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

    /// Every message of the bag in `dir`, or the first error.
    fn read_all(dir: &Path) -> Result<Vec<Message>, BagError> {
        BagReader::open(dir)?.collect()
    }

    fn refused(dir: &Path, says: &str) {
        let e = read_all(dir).map(|_| ()).unwrap_err().to_string();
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

    /// A log time beyond a ROS time (i64 ns) is refused as it is read,
    /// naming the bag and the time: it once wrapped to before 1970.
    #[test]
    fn log_times_beyond_ros_time_are_refused() {
        let late = |p: &Path| {
            let mut w = mcap::Writer::new(std::io::BufWriter::new(std::fs::File::create(p).unwrap())).unwrap();
            let meta = std::collections::BTreeMap::new();
            let channel = w.add_channel(0, "/lead/pose", "cdr", &meta).unwrap();
            for log_time in [5, MAX_LOG_TIME + 1] {
                let header = mcap::records::MessageHeader {
                    channel_id: channel,
                    sequence: 0,
                    log_time,
                    publish_time: log_time,
                };
                w.write_to_known_channel(&header, &[0, 1, 0, 0]).unwrap();
            }
            w.finish().unwrap();
        };
        let dir = bag_with("late", "data.mcap", "8", "2", late);
        let e = BagReader::open(&dir)
            .unwrap()
            .find_map(Result::err)
            .unwrap()
            .to_string();
        assert!(
            e.contains(&format!("{} ns", MAX_LOG_TIME + 1)) && e.contains("beyond"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Messages written out of log-time order come out in it, within the
    /// window; one older than the window can reach is handed on as soon as
    /// it is read, and counted, not lost.
    #[test]
    fn the_reader_puts_messages_in_log_time_order_and_loses_none() {
        let dir = std::env::temp_dir().join(format!("fd_bag_order_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let stamp = crate::node::msgs::Time::from_nanos(0);
        let mut w = writer::BagWriter::create(&dir).unwrap();
        let ty = "builtin_interfaces/msg/Time";
        for t in [30, 10, 20] {
            w.write("/a", ty, t, &stamp).unwrap();
        }
        for t in 100..100 + WINDOW_MESSAGES as u64 {
            w.write("/a", ty, t, &stamp).unwrap();
        }
        w.write("/a", ty, 50, &stamp).unwrap();
        let written = w.finish().unwrap();
        let mut reader = BagReader::open(&written).unwrap();
        let times: Vec<u64> = reader.by_ref().map(|m| m.unwrap().log_time).collect();
        assert_eq!(times.len(), WINDOW_MESSAGES + 4);
        // 50 is read when 100 has been handed on: it follows at once.
        assert_eq!(times[..5], [10, 20, 30, 100, 50]);
        assert!(times[5..].is_sorted());
        assert_eq!(reader.late(), 1);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
