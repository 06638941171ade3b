//! `metadata.yaml`, the rosbag2 bag description (format versions 4–9 read,
//! version 8 written, as rosbags writes it).

use std::path::Path;

use serde::{Deserialize, Serialize};
use serde_norway::Value;

use super::{BagError, Topic};

/// What a bag's metadata says, as far as reading needs.
#[derive(Clone, Debug, PartialEq)]
pub struct Metadata {
    /// `mcap` or `sqlite3`.
    pub storage: String,
    /// Storage files, relative to the bag directory.
    pub files: Vec<String>,
    /// The topics of `topics_with_message_count`, each with its type and
    /// serialization format.
    pub topics: Vec<Topic>,
    /// The messages the topics' `message_count`s add up to (what a
    /// progress bar expects; the files decide what is read).
    pub messages: u64,
}

impl Metadata {
    /// Reads `dir/metadata.yaml`.
    pub fn read(dir: &Path) -> Result<Self, BagError> {
        let path = dir.join("metadata.yaml");
        let bad = |why: String| BagError::Metadata {
            path: path.clone(),
            why,
        };
        let text = crate::bounded::read_text(&path).map_err(|e| bad(format!("cannot read metadata.yaml: {e}")))?;
        formation_drag::scene::check_yaml_depth(&text).map_err(bad)?;
        let doc: Value = serde_norway::from_str(&text).map_err(|e| bad(e.to_string()))?;
        let info = doc
            .get("rosbag2_bagfile_information")
            .ok_or_else(|| bad("no `rosbag2_bagfile_information`".into()))?;
        let version = info.get("version").and_then(Value::as_i64);
        if !version.is_some_and(|v| (4..=9).contains(&v)) {
            return Err(bad(format!(
                "`version` {} is not one of the metadata versions 4 to 9 read here",
                info.get("version")
                    .map_or("(none)".into(), |v| serde_norway::to_string(v)
                        .unwrap_or_default()
                        .trim()
                        .to_owned())
            )));
        }
        let storage = info
            .get("storage_identifier")
            .and_then(Value::as_str)
            .ok_or_else(|| bad("no `storage_identifier`".into()))?
            .to_owned();
        let files: Vec<String> = info
            .get("relative_file_paths")
            .and_then(Value::as_sequence)
            .ok_or_else(|| bad("no `relative_file_paths`".into()))?
            .iter()
            .map(|f| {
                f.as_str()
                    .map(String::from)
                    .ok_or_else(|| bad(format!("file path {f:?} is not a string")))
            })
            .collect::<Result<_, _>>()?;
        for f in &files {
            // A storage file is a plain name inside the bag's directory.
            let inside = !f.is_empty()
                && Path::new(f)
                    .components()
                    .all(|c| matches!(c, std::path::Component::Normal(_)));
            if !inside {
                return Err(bad(format!("file path `{f}` leaves the bag's directory")));
            }
        }
        if info
            .get("compression_mode")
            .and_then(Value::as_str)
            .is_some_and(|m| !m.is_empty())
        {
            return Err(bad(
                "compressed bags (compression_mode) are not supported; decompress it first".into(),
            ));
        }
        let mut topics = Vec::new();
        let mut messages = 0u64;
        // `topics_with_message_count`, as rosbag2 and rosbags spell it.
        for t in info
            .get("topics_with_message_count")
            .and_then(Value::as_sequence)
            .map(Vec::as_slice)
            .unwrap_or_default()
        {
            let m = t
                .get("topic_metadata")
                .ok_or_else(|| bad("a topic without `topic_metadata`".into()))?;
            let field = |k: &str| m.get(k).and_then(Value::as_str).map(String::from);
            let name = field("name").ok_or_else(|| bad("a topic without a name".into()))?;
            if let Some(count) = t.get("message_count") {
                let Some(n) = count.as_u64() else {
                    let count = serde_norway::to_string(count).unwrap_or_default();
                    return Err(bad(format!(
                        "topic `{name}`: message_count {} is not a count",
                        count.trim()
                    )));
                };
                messages = messages.saturating_add(n);
            }
            let serialization_format = field("serialization_format").unwrap_or_else(|| "cdr".into());
            if serialization_format != "cdr" {
                return Err(bad(format!(
                    "topic `{name}`: serialization_format `{serialization_format}` is not cdr"
                )));
            }
            topics.push(Topic {
                name,
                ty: field("type").ok_or_else(|| bad("a topic without a type".into()))?,
                serialization_format,
            });
        }
        Ok(Metadata {
            storage,
            files,
            topics,
            messages,
        })
    }
}

#[derive(Serialize, Deserialize)]
struct Nanoseconds {
    nanoseconds: u64,
}

#[derive(Serialize, Deserialize)]
struct SinceEpoch {
    nanoseconds_since_epoch: u64,
}

#[derive(Serialize)]
struct TopicMetadata<'a> {
    name: &'a str,
    r#type: &'a str,
    serialization_format: &'a str,
    offered_qos_profiles: &'a str,
    type_description_hash: &'a str,
}

#[derive(Serialize)]
struct TopicCount<'a> {
    topic_metadata: TopicMetadata<'a>,
    message_count: u64,
}

#[derive(Serialize)]
struct FileInfo<'a> {
    path: &'a str,
    starting_time: SinceEpoch,
    duration: Nanoseconds,
    message_count: u64,
}

#[derive(Serialize)]
struct Info<'a> {
    version: u32,
    storage_identifier: &'a str,
    relative_file_paths: Vec<&'a str>,
    duration: Nanoseconds,
    starting_time: SinceEpoch,
    message_count: u64,
    topics_with_message_count: Vec<TopicCount<'a>>,
    compression_format: &'a str,
    compression_mode: &'a str,
    files: Vec<FileInfo<'a>>,
    custom_data: Option<()>,
    ros_distro: &'a str,
}

#[derive(Serialize)]
struct Document<'a> {
    rosbag2_bagfile_information: Info<'a>,
}

/// The `metadata.yaml` of a one-file MCAP bag: its topics with their
/// message counts, and the span of log times `[start, end]`, ns.
pub fn render(file: &str, topics: &[(Topic, u64)], start: u64, end: u64) -> String {
    let count = topics.iter().map(|(_, n)| n).sum();
    let duration = end.saturating_sub(start);
    let doc = Document {
        rosbag2_bagfile_information: Info {
            version: 8,
            storage_identifier: "mcap",
            relative_file_paths: vec![file],
            duration: Nanoseconds { nanoseconds: duration },
            starting_time: SinceEpoch {
                nanoseconds_since_epoch: start,
            },
            message_count: count,
            topics_with_message_count: topics
                .iter()
                .map(|(t, n)| TopicCount {
                    topic_metadata: TopicMetadata {
                        name: &t.name,
                        r#type: &t.ty,
                        serialization_format: "cdr",
                        offered_qos_profiles: "",
                        type_description_hash: "",
                    },
                    message_count: *n,
                })
                .collect(),
            compression_format: "",
            compression_mode: "",
            files: vec![FileInfo {
                path: file,
                starting_time: SinceEpoch {
                    nanoseconds_since_epoch: start,
                },
                duration: Nanoseconds { nanoseconds: duration },
                message_count: count,
            }],
            custom_data: None,
            ros_distro: "jazzy",
        },
    };
    serde_norway::to_string(&doc).unwrap_or_default()
}
