//! Reading an MCAP storage file.

use std::path::Path;

use super::{Bag, BagError, Message, Topic, io, topic_index};

/// Appends the messages of the MCAP file at `path` to `bag`.
pub fn read(path: &Path, bag: &mut Bag) -> Result<(), BagError> {
    let bytes = std::fs::read(path).map_err(io(path))?;
    let bad = |e: mcap::McapError, at: usize| BagError::Mcap {
        path: path.to_owned(),
        why: format!("{e} (after {at} messages)"),
    };
    let stream = mcap::MessageStream::new(&bytes).map_err(|e| bad(e, 0))?;
    for (read, m) in stream.enumerate() {
        let m = m.map_err(|e| bad(e, read))?;
        let ty = m.channel.schema.as_ref().map_or(String::new(), |s| s.name.clone());
        let topic = topic_index(
            &mut bag.topics,
            Topic {
                name: m.channel.topic.clone(),
                ty,
                serialization_format: m.channel.message_encoding.clone(),
            },
        );
        bag.messages.push(Message {
            log_time: m.log_time,
            topic,
            data: m.data.into_owned(),
        });
    }
    Ok(())
}
