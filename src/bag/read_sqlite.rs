//! Reading a sqlite3 storage file (rosbag2's `topics` and `messages`
//! tables).

use std::path::Path;

use rusqlite::{Connection, OpenFlags};

use super::{Bag, BagError, Message, Topic, topic_index};

/// Appends the messages of the `.db3` file at `path` to `bag`.
pub fn read(path: &Path, bag: &mut Bag) -> Result<(), BagError> {
    let bad = |e: rusqlite::Error| BagError::Sqlite {
        path: path.to_owned(),
        why: e.to_string(),
    };
    if !path.is_file() {
        return Err(BagError::Sqlite {
            path: path.to_owned(),
            why: "no such file".into(),
        });
    }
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
            ids.push((id, topic_index(&mut bag.topics, t)));
        }
    }
    let mut q = db
        .prepare("SELECT topic_id, timestamp, data FROM messages ORDER BY timestamp, id")
        .map_err(bad)?;
    let rows = q
        .query_map([], |r| {
            Ok((r.get::<_, i64>(0)?, r.get::<_, i64>(1)?, r.get::<_, Vec<u8>>(2)?))
        })
        .map_err(bad)?;
    for row in rows {
        let (topic_id, t, data) = row.map_err(bad)?;
        let topic = ids
            .iter()
            .find(|(id, _)| *id == topic_id)
            .map(|(_, i)| *i)
            .ok_or_else(|| BagError::Sqlite {
                path: path.to_owned(),
                why: format!("a message of topic id {topic_id}, which the topics table lacks"),
            })?;
        bag.messages.push(Message {
            log_time: u64::try_from(t).map_err(|_| BagError::Sqlite {
                path: path.to_owned(),
                why: format!("negative timestamp {t}"),
            })?,
            topic,
            data,
        });
    }
    Ok(())
}
