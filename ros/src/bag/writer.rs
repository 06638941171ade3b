//! Writing a rosbag2 bag: one MCAP file with a `ros2msg` schema per type
//! and a channel per topic, then `metadata.yaml`. The bag is written into
//! `<dir>.partial` and renamed to `<dir>` only when complete, so a failed
//! run never leaves a bag that looks whole.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::{BagError, Topic, cdr, metadata, schema};

/// A bag being written.
pub struct BagWriter {
    dir: PathBuf,
    partial: PathBuf,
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
        if partial.exists() {
            std::fs::remove_dir_all(&partial).map_err(|e| bad(format!("cannot clear {}: {e}", partial.display())))?;
        }
        std::fs::create_dir_all(&partial).map_err(|e| bad(e.to_string()))?;
        let stem = dir
            .file_name()
            .map_or("bag".into(), |n| n.to_string_lossy().into_owned());
        let file = format!("{stem}_0.mcap");
        let f = File::create(partial.join(&file)).map_err(|e| bad(e.to_string()))?;
        let mcap = mcap::WriteOptions::new()
            .profile("ros2")
            .create(BufWriter::new(f))
            .map_err(|e| bad(e.to_string()))?;
        Ok(BagWriter {
            dir: dir.to_owned(),
            partial,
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
                    .map_err(|e| self.bad(e))?;
                self.schemas.insert(ty.to_owned(), id);
                id
            }
        };
        let meta = BTreeMap::from([("offered_qos_profiles".to_string(), String::new())]);
        let id = self
            .mcap
            .add_channel(schema_id, topic, "cdr", &meta)
            .map_err(|e| self.bad(e))?;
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
            .map_err(|e| BagError::Write {
                path: self.dir.clone(),
                why: e.to_string(),
            })?;
        self.span = Some(self.span.map_or((t, t), |(a, b)| (a.min(t), b.max(t))));
        Ok(())
    }

    /// Completes the MCAP file and the metadata and moves the bag into
    /// place.
    pub fn finish(mut self) -> Result<PathBuf, BagError> {
        self.mcap.finish().map_err(|e| self.bad(e))?;
        let (start, end) = self.span.unwrap_or((0, 0));
        let topics: Vec<(Topic, u64)> = self.channels.iter().map(|(_, t, n)| (t.clone(), *n)).collect();
        let text = metadata::render(&self.file, &topics, start, end);
        std::fs::write(self.partial.join("metadata.yaml"), text).map_err(|e| self.bad(e))?;
        std::fs::rename(&self.partial, &self.dir).map_err(|e| self.bad(e))?;
        Ok(self.dir.clone())
    }

    /// Gives up: removes what was written.
    pub fn abandon(self) {
        let _ = std::fs::remove_dir_all(&self.partial);
    }
}
