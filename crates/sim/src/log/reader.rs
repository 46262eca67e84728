//! Reading logs back: every record of a finished or killed file ([`read_log`]), its messages
//! ([`read_messages_tolerant`]), and the messages of one topic as the types the writer wrote
//! them with ([`read_topic`]).
//!
//! Invariants of [`read_log`], for any bytes:
//! - it never allocates more than [`MAX_RECORD_LEN`] for one record or one decompressed chunk,
//!   whatever sizes the file declares, and never panics;
//! - every chunk's CRC, the data section's CRC and the summary's CRC are checked where the file
//!   has them: a changed byte that a CRC covers is an error, never a silently wrong message;
//! - a file that ends without its footer and end magic (a killed writer) is read up to its last
//!   complete record and reported as [`LogEnd::Truncated`]; the same structural error in a file
//!   that does end with the magic is corruption, an error.

use std::collections::BTreeMap;

use mcap::McapError;
use mcap::records::{Metadata, Record, op};
use mcap::sans_io::linear_reader::{LinearReadEvent, LinearReader, LinearReaderOptions};
use serde::de::DeserializeOwned;

use super::LogError;

/// Largest record (and largest decompressed chunk) a log may hold, bytes. The writer's chunks
/// are 1 MiB; a message larger than a chunk (a robot description) gets a chunk of its own.
pub const MAX_RECORD_LEN: usize = 64 << 20;

/// A schema record of a log.
#[derive(Debug, Clone, PartialEq)]
pub struct SchemaRecord {
    /// Schema id.
    pub id: u16,
    /// Schema name (e.g. `foxglove.PoseInFrame`).
    pub name: String,
    /// Schema encoding (e.g. `jsonschema`).
    pub encoding: String,
    /// The schema itself.
    pub data: Vec<u8>,
}

/// A channel record of a log.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelRecord {
    /// Channel id.
    pub id: u16,
    /// Id of its schema (0: none).
    pub schema_id: u16,
    /// Topic.
    pub topic: String,
    /// Message encoding (e.g. `json`).
    pub message_encoding: String,
    /// Channel metadata.
    pub metadata: BTreeMap<String, String>,
}

/// A message record of a log.
#[derive(Debug, Clone, PartialEq)]
pub struct MessageRecord {
    /// Id of its channel (a key of [`LogRecords::channels`]).
    pub channel_id: u16,
    /// Sequence number on its channel.
    pub sequence: u32,
    /// Log time, ns.
    pub log_time: u64,
    /// Publish time, ns.
    pub publish_time: u64,
    /// The payload.
    pub data: Vec<u8>,
}

/// How a log ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogEnd {
    /// With its data end record, summary, footer and end magic, every CRC matching.
    Complete,
    /// Without its footer (a killed writer, or a file cut short): read up to the last complete
    /// record before the end.
    Truncated,
}

/// Everything of a log that a reader or a rewrite needs, in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct LogRecords {
    /// Schemas by id.
    pub schemas: BTreeMap<u16, SchemaRecord>,
    /// Channels by id.
    pub channels: BTreeMap<u16, ChannelRecord>,
    /// File-level metadata records.
    pub metadata: Vec<Metadata>,
    /// Messages, in file order.
    pub messages: Vec<MessageRecord>,
    /// Whether the file was complete.
    pub end: LogEnd,
}

impl LogRecords {
    /// The topic of a message (every message's channel is known: [`read_log`] checks it).
    pub fn topic(&self, m: &MessageRecord) -> &str {
        self.channels
            .get(&m.channel_id)
            .map_or("", |c| c.topic.as_str())
    }
}

/// Reads every record of an MCAP log, finished or killed (see the module docs for what is
/// checked).
///
/// Fails with [`LogError::NotMcap`] if `bytes` do not start with the MCAP magic (an empty file,
/// or one cut inside the magic, reads as an empty truncated log), and with [`LogError::Mcap`]
/// on a CRC mismatch, a message on an unknown channel, a record larger than
/// [`MAX_RECORD_LEN`], or a broken record in a file that ends with its footer.
pub fn read_log(bytes: &[u8]) -> Result<LogRecords, LogError> {
    let mut out = LogRecords {
        schemas: BTreeMap::new(),
        channels: BTreeMap::new(),
        metadata: Vec::new(),
        messages: Vec::new(),
        end: LogEnd::Complete,
    };
    if bytes.len() < mcap::MAGIC.len() {
        return if mcap::MAGIC.starts_with(bytes) {
            out.end = LogEnd::Truncated;
            Ok(out)
        } else {
            Err(LogError::NotMcap)
        };
    }
    if !bytes.starts_with(mcap::MAGIC) {
        return Err(LogError::NotMcap);
    }
    // A writer that finished wrote the end magic last; one that was killed did not.
    let finished = bytes.len() >= 2 * mcap::MAGIC.len() && bytes.ends_with(mcap::MAGIC);
    let options = LinearReaderOptions::default()
        .with_prevalidate_chunk_crcs(true)
        .with_validate_data_section_crc(true)
        .with_validate_summary_section_crc(true)
        .with_check_finishes_after_end_magic(true)
        .with_record_length_limit(MAX_RECORD_LEN);
    let mut reader = LinearReader::new_with_options(options);
    let mut fed = 0usize;
    let mut past_data_end = false;
    while let Some(event) = reader.next_event() {
        let event = match event {
            Ok(e) => e,
            Err(e) if !finished && is_truncation(&e) => {
                out.end = LogEnd::Truncated;
                break;
            }
            Err(e) => return Err(e.into()),
        };
        match event {
            LinearReadEvent::ReadRequest(n) => {
                let n = n.min(bytes.len() - fed);
                reader.insert(n).copy_from_slice(&bytes[fed..fed + n]);
                reader.notify_read(n);
                fed += n;
            }
            LinearReadEvent::Record { opcode, data } => {
                // Only the data section's schemas, channels, messages and metadata are read; the
                // summary repeats them (its CRC is still checked by the reader).
                if past_data_end || !WANTED.contains(&opcode) {
                    continue;
                }
                if !lengths_fit(opcode, data) {
                    return Err(LogError::BadRecord { opcode });
                }
                let record = mcap::parse_record(opcode, data)?;
                past_data_end = matches!(record, Record::DataEnd(_));
                keep(&mut out, record)?;
            }
        }
    }
    Ok(out)
}

/// The records [`read_log`] parses.
const WANTED: [u8; 5] = [
    op::SCHEMA,
    op::CHANNEL,
    op::MESSAGE,
    op::METADATA,
    op::DATA_END,
];

/// Whether every length prefix of a schema, channel or metadata record (its strings, schema
/// bytes and string maps) fits inside the record. The `mcap` crate's parser reserves a
/// string's declared length before reading it, so a corrupted prefix would ask for up to 4 GiB
/// whatever the record's size; these records are checked here first. (Message records have no
/// length prefix: their payload is the rest of the record.)
fn lengths_fit(opcode: u8, body: &[u8]) -> bool {
    let mut f = Fields(body);
    match opcode {
        op::SCHEMA => f.skip(2) && f.prefixed() && f.prefixed() && f.prefixed(),
        op::CHANNEL => f.skip(4) && f.prefixed() && f.prefixed() && f.map(),
        op::METADATA => f.prefixed() && f.map(),
        _ => true,
    }
}

/// The unread rest of a record body.
struct Fields<'a>(&'a [u8]);

impl Fields<'_> {
    fn skip(&mut self, n: usize) -> bool {
        match self.0.get(n..) {
            Some(rest) => {
                self.0 = rest;
                true
            }
            None => false,
        }
    }

    /// A `u32` length and that many bytes (a string, or the bytes of a schema).
    fn prefixed(&mut self) -> bool {
        let Some(len) = self.0.get(..4) else {
            return false;
        };
        let n = u32::from_le_bytes([len[0], len[1], len[2], len[3]]) as usize;
        self.skip(4) && self.skip(n)
    }

    /// A string map: a `u32` length in bytes, then key and value strings filling it exactly.
    fn map(&mut self) -> bool {
        let Some(len) = self.0.get(..4) else {
            return false;
        };
        let n = u32::from_le_bytes([len[0], len[1], len[2], len[3]]) as usize;
        if !self.skip(4) {
            return false;
        }
        let Some(entries) = self.0.get(..n) else {
            return false;
        };
        let mut m = Fields(entries);
        while !m.0.is_empty() {
            if !(m.prefixed() && m.prefixed()) {
                return false;
            }
        }
        self.skip(n)
    }
}

/// Adds one record of the data section to `out`.
fn keep(out: &mut LogRecords, record: Record<'_>) -> Result<(), LogError> {
    match record {
        Record::Schema { header, data } => {
            out.schemas.insert(
                header.id,
                SchemaRecord {
                    id: header.id,
                    name: header.name,
                    encoding: header.encoding,
                    data: data.into_owned(),
                },
            );
        }
        Record::Channel(c) => {
            if c.schema_id != 0 && !out.schemas.contains_key(&c.schema_id) {
                return Err(McapError::UnknownSchema(c.topic, c.schema_id).into());
            }
            out.channels.insert(
                c.id,
                ChannelRecord {
                    id: c.id,
                    schema_id: c.schema_id,
                    topic: c.topic,
                    message_encoding: c.message_encoding,
                    metadata: c.metadata,
                },
            );
        }
        Record::Message { header, data } => {
            if !out.channels.contains_key(&header.channel_id) {
                return Err(McapError::UnknownChannel(header.sequence, header.channel_id).into());
            }
            out.messages.push(MessageRecord {
                channel_id: header.channel_id,
                sequence: header.sequence,
                log_time: header.log_time,
                publish_time: header.publish_time,
                data: data.into_owned(),
            });
        }
        Record::Metadata(m) => out.metadata.push(m),
        _ => {}
    }
    Ok(())
}

/// Reads the messages of an MCAP file, finished or not, as `(topic, log_time, data)` in file
/// order ([`read_log`] without the schemas, and without saying whether the file was complete).
pub fn read_messages_tolerant(bytes: &[u8]) -> Result<Vec<(String, u64, Vec<u8>)>, LogError> {
    let log = read_log(bytes)?;
    let topics: BTreeMap<u16, &str> = log
        .channels
        .iter()
        .map(|(id, c)| (*id, c.topic.as_str()))
        .collect();
    Ok(log
        .messages
        .iter()
        .map(|m| {
            (
                topics.get(&m.channel_id).copied().unwrap_or("").to_string(),
                m.log_time,
                m.data.clone(),
            )
        })
        .collect())
}

/// Whether a reader error is what a file cut at an arbitrary byte produces (a killed writer
/// leaves its last chunk with the placeholder length `u64::MAX`).
fn is_truncation(e: &McapError) -> bool {
    match e {
        McapError::UnexpectedEof
        | McapError::UnexpectedEoc
        | McapError::RecordTooLarge { .. }
        | McapError::ChunkTooLarge(_)
        | McapError::BadChunkLength { .. } => true,
        McapError::Io(io) => io.kind() == std::io::ErrorKind::UnexpectedEof,
        _ => false,
    }
}

/// The messages of `topic` in a log (finished or killed, as [`read_messages_tolerant`]),
/// deserialised as the type the writer wrote them with, with their log times (ns). A message
/// that does not parse is an error that names its index among the topic's messages.
pub fn read_topic<T: DeserializeOwned>(
    messages: &[(String, u64, Vec<u8>)],
    topic: &str,
) -> Result<Vec<(u64, T)>, LogError> {
    messages
        .iter()
        .filter(|(t, _, _)| t == topic)
        .enumerate()
        .map(|(index, (_, ns, data))| {
            serde_json::from_slice(data)
                .map(|m| (*ns, m))
                .map_err(|error| LogError::Message {
                    topic: topic.to_string(),
                    index,
                    error,
                })
        })
        .collect()
}
