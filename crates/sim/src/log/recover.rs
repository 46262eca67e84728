//! Recovering a killed log: the records [`read_log`] can read, written again as a complete,
//! indexed MCAP file (summary, chunk and message indexes, statistics, footer), so every
//! standard reader opens it, the indexed ones too.
//!
//! Schemas and channels keep their ids, messages their channel, sequence and times, in file
//! order; the file-level metadata records are copied. Attachments (this crate's logs have none)
//! are not. The copy is written with the options of [`McapLog`](super::McapLog).

use std::io::Cursor;

use super::LogError;
use super::reader::{LogEnd, read_log};
use super::writer::write_options;

/// What [`recover`] read and wrote.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Recovered {
    /// Messages copied.
    pub messages: usize,
    /// Records copied: schemas, channels, metadata and messages (0: the input held none, so
    /// it was no log).
    pub records: usize,
    /// Whether the input was complete already (then the copy holds the same records).
    pub end: LogEnd,
    /// Log time of the last message copied, ns (0 without messages).
    pub last_log_time: u64,
}

/// The complete, indexed copy of the log `bytes` (finished or killed), and what it holds.
/// Fails as [`read_log`] does on bytes that are not a log, or on a corrupted one.
pub fn recover(bytes: &[u8]) -> Result<(Vec<u8>, Recovered), LogError> {
    let log = read_log(bytes)?;
    let mut writer = write_options().create(Cursor::new(Vec::new()))?;
    for m in &log.metadata {
        writer.write_metadata(m)?;
    }
    for s in log.schemas.values() {
        writer.add_schema_with_id(s.id, &s.name, &s.encoding, &s.data)?;
    }
    for c in log.channels.values() {
        writer.add_channel_with_id(
            c.id,
            c.schema_id,
            &c.topic,
            &c.message_encoding,
            &c.metadata,
        )?;
    }
    for m in &log.messages {
        let header = mcap::records::MessageHeader {
            channel_id: m.channel_id,
            sequence: m.sequence,
            log_time: m.log_time,
            publish_time: m.publish_time,
        };
        writer.write_to_known_channel(&header, &m.data)?;
    }
    writer.finish()?;
    let out = writer.into_inner().into_inner();
    Ok((
        out,
        Recovered {
            messages: log.messages.len(),
            records: log.schemas.len()
                + log.channels.len()
                + log.metadata.len()
                + log.messages.len(),
            end: log.end,
            last_log_time: log.messages.last().map_or(0, |m| m.log_time),
        },
    ))
}
