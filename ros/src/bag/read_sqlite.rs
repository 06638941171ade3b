//! Reading a sqlite3 storage file (rosbag2's `topics` and `messages`
//! tables), a page of messages at a time.
//!
//! Pages follow the rowid, the order rosbag2 inserted the messages in
//! (their arrival order): each page is a search of the table's own B-tree,
//! so a bag reads in linear time with or without rosbag2's timestamp
//! index. (Paged by timestamp, a bag without that index was sorted whole
//! for every page: a million rows never finished.) The reader's window puts
//! them in log-time order ([`super::BagReader`]).

use std::collections::VecDeque;
use std::path::{Path, PathBuf};

use rusqlite::{Connection, OpenFlags};

use super::{BagError, Message, Topic, topic_index};

/// Messages read per query: memory stays at one page.
const PAGE: i64 = 1000;

/// The page after rowid `?1`, at most `?2` messages.
const PAGE_QUERY: &str =
    "SELECT rowid, topic_id, timestamp, data FROM messages WHERE rowid > ?1 ORDER BY rowid LIMIT ?2";

/// The messages of one `.db3` file, in rowid (insertion) order.
pub struct Messages {
    path: PathBuf,
    db: Connection,
    /// Topic id to topic index.
    ids: Vec<(i64, usize)>,
    page: VecDeque<(i64, i64, i64, Vec<u8>)>,
    /// The rowid of the last message read; the next page starts after it.
    after: i64,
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
            after: i64::MIN,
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
        let mut q = self.db.prepare_cached(PAGE_QUERY)?;
        let rows = q.query_map((self.after, PAGE), |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?, r.get(3)?)))?;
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
        self.after = id;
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A page is a search of the rowid B-tree, without rosbag2's timestamp
    /// index: no scan of the table, no sort (paging by timestamp scanned and
    /// sorted the whole table for every page).
    #[test]
    fn a_page_is_a_search_not_a_scan_and_sort() {
        let db = Connection::open_in_memory().unwrap();
        db.execute_batch(
            "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, \
             timestamp INTEGER NOT NULL, data BLOB NOT NULL);",
        )
        .unwrap();
        let mut q = db.prepare(&format!("EXPLAIN QUERY PLAN {PAGE_QUERY}")).unwrap();
        let plan: Vec<String> = q
            .query_map((0, PAGE), |r| r.get::<_, String>(3))
            .unwrap()
            .map(Result::unwrap)
            .collect();
        assert!(
            plan.iter().all(|p| !p.contains("SCAN") && !p.contains("TEMP B-TREE")),
            "{plan:?}"
        );
        assert!(plan.iter().any(|p| p.starts_with("SEARCH messages")), "{plan:?}");
    }
}
