//! Reading a sqlite3 storage file (rosbag2's `topics` and `messages`
//! tables), a page of messages at a time.

use std::collections::VecDeque;
use std::path::{Path, PathBuf};

use rusqlite::{Connection, OpenFlags};

use super::{BagError, Message, Topic, topic_index};

/// Messages read per query: memory stays at one page.
const PAGE: i64 = 1000;

/// The messages of one `.db3` file, in timestamp order.
pub struct Messages {
    path: PathBuf,
    db: Connection,
    /// Topic id to topic index.
    ids: Vec<(i64, usize)>,
    page: VecDeque<(i64, i64, i64, Vec<u8>)>,
    /// The (timestamp, id) of the last message read; the next page starts
    /// after it.
    after: Option<(i64, i64)>,
    done: bool,
}

impl Messages {
    /// Opens the `.db3` file at `path`, its topics added to `topics`.
    pub fn open(path: &Path, topics: &mut Vec<Topic>) -> Result<Self, BagError> {
        let bad = |e: rusqlite::Error| BagError::Sqlite {
            path: path.to_owned(),
            why: e.to_string(),
        };
        let db = Connection::open_with_flags(path, OpenFlags::SQLITE_OPEN_READ_ONLY).map_err(bad)?;
        let mut ids = Vec::new();
        {
            let mut q = db
                .prepare("SELECT id, name, type, serialization_format FROM topics ORDER BY id")
                .map_err(bad)?;
            let rows = q
                .query_map([], |r| {
                    Ok((
                        r.get::<_, i64>(0)?,
                        Topic {
                            name: r.get(1)?,
                            ty: r.get(2)?,
                            serialization_format: r.get(3)?,
                        },
                    ))
                })
                .map_err(bad)?;
            for row in rows {
                let (id, t) = row.map_err(bad)?;
                ids.push((id, topic_index(topics, t)));
            }
        }
        Ok(Self {
            path: path.to_owned(),
            db,
            ids,
            page: VecDeque::new(),
            after: None,
            done: false,
        })
    }

    fn error(&self, why: String) -> BagError {
        BagError::Sqlite {
            path: self.path.clone(),
            why,
        }
    }

    /// Reads the next page of messages.
    fn fill(&mut self) -> Result<(), rusqlite::Error> {
        let (t, id) = self.after.unwrap_or((i64::MIN, i64::MIN));
        let mut q = self.db.prepare_cached(
            "SELECT id, topic_id, timestamp, data FROM messages \
             WHERE timestamp > ?1 OR (timestamp = ?1 AND id > ?2) \
             ORDER BY timestamp, id LIMIT ?3",
        )?;
        let rows = q.query_map((t, id, PAGE), |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?, r.get(3)?)))?;
        for row in rows {
            self.page.push_back(row?);
        }
        self.done = (self.page.len() as i64) < PAGE;
        Ok(())
    }

    /// The next message.
    pub fn next(&mut self) -> Option<Result<Message, BagError>> {
        if self.page.is_empty()
            && !self.done
            && let Err(e) = self.fill()
        {
            self.done = true;
            return Some(Err(self.error(e.to_string())));
        }
        let (id, topic_id, t, data) = self.page.pop_front()?;
        self.after = Some((t, id));
        let Some(&(_, topic)) = self.ids.iter().find(|(i, _)| *i == topic_id) else {
            return Some(Err(self.error(format!(
                "a message of topic id {topic_id}, which the topics table lacks"
            ))));
        };
        let Ok(log_time) = u64::try_from(t) else {
            return Some(Err(self.error(format!("negative timestamp {t}"))));
        };
        Some(Ok(Message { log_time, topic, data }))
    }
}
