//! `metadata.yaml`, the rosbag2 bag description (format versions 4–9 read,
//! version 8 written, as rosbags writes it).

use std::borrow::Cow;
use std::path::Path;

use serde::{Deserialize, Serialize};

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
        let doc: Document = serde_norway::from_str(&text).map_err(|e| bad(e.to_string()))?;
        let info = doc.rosbag2_bagfile_information;
        if !(4..=9).contains(&info.version) {
            return Err(bad(format!(
                "`version` {} is not one of the metadata versions 4 to 9 read here",
                info.version
            )));
        }
        for f in &info.relative_file_paths {
            // A storage file is a plain name inside the bag's directory.
            let inside = !f.is_empty()
                && Path::new(f.as_ref())
                    .components()
                    .all(|c| matches!(c, std::path::Component::Normal(_)));
            if !inside {
                return Err(bad(format!("file path `{f}` leaves the bag's directory")));
            }
        }
        if !info.compression_mode.is_empty() {
            return Err(bad(
                "compressed bags (compression_mode) are not supported; decompress it first".into(),
            ));
        }
        let mut topics = Vec::new();
        let mut messages = 0u64;
        for t in info.topics_with_message_count {
            let m = t.topic_metadata;
            if m.serialization_format != "cdr" {
                return Err(bad(format!(
                    "topic `{}`: serialization_format `{}` is not cdr",
                    m.name, m.serialization_format
                )));
            }
            messages = messages.saturating_add(t.message_count);
            topics.push(Topic {
                name: m.name.into_owned(),
                ty: m.r#type.into_owned(),
                serialization_format: m.serialization_format.into_owned(),
            });
        }
        Ok(Metadata {
            storage: info.storage_identifier.into_owned(),
            files: info.relative_file_paths.into_iter().map(Cow::into_owned).collect(),
            topics,
            messages,
        })
    }
}

// `metadata.yaml` in one shape, written (version 8, every field rosbags
// writes) and read (versions 4 to 9: what reading needs, the other fields
// ignored, absent ones defaulted as rosbag2 does).

#[derive(Serialize, Deserialize, Default)]
struct Nanoseconds {
    nanoseconds: u64,
}

#[derive(Serialize, Deserialize, Default)]
struct SinceEpoch {
    nanoseconds_since_epoch: u64,
}

#[derive(Serialize, Deserialize)]
struct TopicMetadata<'a> {
    name: Cow<'a, str>,
    r#type: Cow<'a, str>,
    #[serde(default = "cdr")]
    serialization_format: Cow<'a, str>,
    #[serde(skip_deserializing)]
    offered_qos_profiles: &'a str,
    #[serde(skip_deserializing)]
    type_description_hash: &'a str,
}

/// rosbag2's default serialization format.
fn cdr() -> Cow<'static, str> {
    Cow::Borrowed("cdr")
}

#[derive(Serialize, Deserialize)]
struct TopicCount<'a> {
    topic_metadata: TopicMetadata<'a>,
    /// Absent in some writers' metadata: no messages counted.
    #[serde(default)]
    message_count: u64,
}

#[derive(Serialize)]
struct FileInfo<'a> {
    path: &'a str,
    starting_time: SinceEpoch,
    duration: Nanoseconds,
    message_count: u64,
}

#[derive(Serialize, Deserialize)]
struct Info<'a> {
    version: u32,
    storage_identifier: Cow<'a, str>,
    relative_file_paths: Vec<Cow<'a, str>>,
    #[serde(skip_deserializing)]
    duration: Nanoseconds,
    #[serde(skip_deserializing)]
    starting_time: SinceEpoch,
    #[serde(skip_deserializing)]
    message_count: u64,
    /// As rosbag2 and rosbags spell it.
    #[serde(default)]
    topics_with_message_count: Vec<TopicCount<'a>>,
    #[serde(skip_deserializing)]
    compression_format: &'a str,
    #[serde(default)]
    compression_mode: Cow<'a, str>,
    #[serde(skip_deserializing)]
    files: Vec<FileInfo<'a>>,
    #[serde(skip_deserializing)]
    custom_data: Option<()>,
    #[serde(skip_deserializing)]
    ros_distro: &'a str,
}

#[derive(Serialize, Deserialize)]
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
            storage_identifier: "mcap".into(),
            relative_file_paths: vec![file.into()],
            duration: Nanoseconds { nanoseconds: duration },
            starting_time: SinceEpoch {
                nanoseconds_since_epoch: start,
            },
            message_count: count,
            topics_with_message_count: topics
                .iter()
                .map(|(t, n)| TopicCount {
                    topic_metadata: TopicMetadata {
                        name: t.name.as_str().into(),
                        r#type: t.ty.as_str().into(),
                        serialization_format: cdr(),
                        offered_qos_profiles: "",
                        type_description_hash: "",
                    },
                    message_count: *n,
                })
                .collect(),
            compression_format: "",
            compression_mode: "".into(),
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
