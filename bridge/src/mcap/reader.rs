//! Streaming reader for recordings, whole or damaged. It yields every whole
//! message up to the first damage (a truncation, a bad length, a failed
//! CRC) and then says where and why it stopped, as a value, not a panic.

use std::collections::HashMap;
use std::fmt;
use std::fs::File;
use std::io::{BufReader, ErrorKind, Read};
use std::path::Path;
use std::sync::Arc;

use mcap::records::Record;
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
use mcap::McapError;

use super::{decode_cdr, RosMessage};
use crate::BridgeError;

/// One message as recorded, with its topic and type.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordedMessage {
    /// The topic, e.g. `/left/wrench`.
    pub topic: Arc<str>,
    /// The schema name, e.g. `geometry_msgs/msg/WrenchStamped`.
    pub type_name: Arc<str>,
    /// Per-channel sequence number.
    pub sequence: u32,
    /// When it was received, ns.
    pub log_time_ns: u64,
    /// When it was sent, ns.
    pub publish_time_ns: u64,
    /// The CDR bytes, encapsulation header included.
    pub data: Vec<u8>,
}

impl RecordedMessage {
    /// Decodes the message as `T`, refusing a topic of another type.
    pub fn decode<T: RosMessage>(&self) -> Result<T, BridgeError> {
        if &*self.type_name != T::DEFINITION.name {
            return Err(BridgeError::WrongType {
                topic: self.topic.to_string(),
                expected: T::DEFINITION.name,
                found: self.type_name.to_string(),
            });
        }
        decode_cdr(&self.data)
    }
}

/// Why reading stopped before the end of a whole recording.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum StopCause {
    /// The file ends inside a record or chunk, or before its footer: cut
    /// short by a crash or a partial copy.
    Truncated,
    /// A record is malformed or fails its CRC.
    Corrupt(String),
    /// The operating system failed a read.
    Io(String),
}

/// Where and why a read stopped early. Every message before it was read
/// whole.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ReadStop {
    /// Why.
    pub cause: StopCause,
    /// Bytes of the file consumed when the damage was found (the damage
    /// lies in the record or chunk ending there).
    pub byte_offset: u64,
    /// The file's size, when known.
    pub file_len: Option<u64>,
    /// Whole messages read before stopping.
    pub messages_read: u64,
    /// Log time of the last whole message, ns.
    pub last_log_time_ns: Option<u64>,
}

impl fmt::Display for ReadStop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "stopped at byte {}", self.byte_offset)?;
        if let Some(len) = self.file_len {
            write!(f, " of {len}")?;
        }
        write!(f, " after {} whole messages", self.messages_read)?;
        if let Some(t) = self.last_log_time_ns {
            write!(f, " (the last logged at {:.3} s)", t as f64 * 1e-9)?;
        }
        match &self.cause {
            StopCause::Truncated => write!(
                f,
                ": the file ends inside a record or before its footer (truncated, e.g. by a crash)"
            ),
            StopCause::Corrupt(why) => write!(f, ": corrupt data: {why}"),
            StopCause::Io(why) => write!(f, ": read error: {why}"),
        }
    }
}

#[derive(Debug)]
struct ChannelInfo {
    topic: Arc<str>,
    type_name: Arc<str>,
}

/// Reads a recording from start to end, one record at a time: memory is
/// one chunk, however long the file. Iterate for messages; afterwards
/// [`stop`](Self::stop) says whether the file ended cleanly.
pub struct RecordingReader<R: Read> {
    source: R,
    reader: LinearReader,
    schemas: HashMap<u16, Arc<str>>,
    channels: HashMap<u16, ChannelInfo>,
    metadata: Vec<(String, std::collections::BTreeMap<String, String>)>,
    profile: Option<String>,
    statistics_message_count: Option<u64>,
    bytes_consumed: u64,
    file_len: Option<u64>,
    messages_read: u64,
    last_log_time_ns: Option<u64>,
    stop: Option<ReadStop>,
    done: bool,
}

impl RecordingReader<BufReader<File>> {
    /// Opens the recording at `path`.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, BridgeError> {
        let path = path.as_ref();
        let io_error = |source| BridgeError::Io {
            action: "opening",
            path: path.to_path_buf(),
            source,
        };
        let file = File::open(path).map_err(io_error)?;
        let len = file.metadata().map_err(io_error)?.len();
        Ok(Self::new(
            BufReader::with_capacity(256 * 1024, file),
            Some(len),
        ))
    }
}

impl<'a> RecordingReader<&'a [u8]> {
    /// Reads a recording held in memory.
    pub fn from_bytes(bytes: &'a [u8]) -> Self {
        Self::new(bytes, Some(bytes.len() as u64))
    }
}

impl<R: Read> RecordingReader<R> {
    /// Reads from `source`; `file_len` (when known) bounds record lengths,
    /// so a corrupt length cannot ask for more memory than the file holds.
    pub fn new(source: R, file_len: Option<u64>) -> Self {
        let limit = file_len
            .map(|len| len.max(1 << 20))
            .unwrap_or(1 << 30)
            .min(usize::MAX as u64) as usize;
        let options = LinearReaderOptions::default()
            .with_validate_chunk_crcs(true)
            .with_validate_data_section_crc(true)
            .with_validate_summary_section_crc(true)
            .with_record_length_limit(limit);
        Self {
            source,
            reader: LinearReader::new_with_options(options),
            schemas: HashMap::new(),
            channels: HashMap::new(),
            metadata: Vec::new(),
            profile: None,
            statistics_message_count: None,
            bytes_consumed: 0,
            file_len,
            messages_read: 0,
            last_log_time_ns: None,
            stop: None,
            done: false,
        }
    }

    /// Why reading stopped early, once iteration has ended; `None` for a
    /// recording read whole to its end magic.
    pub fn stop(&self) -> Option<&ReadStop> {
        self.stop.as_ref()
    }

    /// The header's profile (`ros2` for handsight recordings), once read.
    pub fn profile(&self) -> Option<&str> {
        self.profile.as_deref()
    }

    /// The message count of the summary's statistics record, once read
    /// (it comes after every message, so only a whole file has it).
    pub fn statistics_message_count(&self) -> Option<u64> {
        self.statistics_message_count
    }

    /// Metadata records read so far, in file order.
    pub fn metadata(&self) -> &[(String, std::collections::BTreeMap<String, String>)] {
        &self.metadata
    }

    /// Whole messages read so far.
    pub fn messages_read(&self) -> u64 {
        self.messages_read
    }

    fn halt(&mut self, cause: StopCause) {
        self.done = true;
        self.stop = Some(ReadStop {
            cause,
            byte_offset: self.bytes_consumed,
            file_len: self.file_len,
            messages_read: self.messages_read,
            last_log_time_ns: self.last_log_time_ns,
        });
    }
}

fn cause_of(error: &McapError) -> StopCause {
    match error {
        McapError::UnexpectedEof | McapError::UnexpectedEoc => StopCause::Truncated,
        McapError::Io(e) if e.kind() == ErrorKind::UnexpectedEof => StopCause::Truncated,
        other => StopCause::Corrupt(other.to_string()),
    }
}

impl<R: Read> Iterator for RecordingReader<R> {
    type Item = RecordedMessage;

    fn next(&mut self) -> Option<RecordedMessage> {
        while !self.done {
            let event = match self.reader.next_event() {
                None => {
                    self.done = true;
                    return None;
                }
                Some(Err(error)) => {
                    let cause = cause_of(&error);
                    self.halt(cause);
                    return None;
                }
                Some(Ok(event)) => event,
            };
            let (opcode, data) = match event {
                LinearReadEvent::ReadRequest(wanted) => {
                    let buffer = self.reader.insert(wanted);
                    match self.source.read(buffer) {
                        Ok(n) => {
                            self.bytes_consumed += n as u64;
                            self.reader.notify_read(n);
                        }
                        // Nothing was written: the reader asks again.
                        Err(e) if e.kind() == ErrorKind::Interrupted => {}
                        Err(e) => {
                            self.halt(StopCause::Io(e.to_string()));
                            return None;
                        }
                    }
                    continue;
                }
                LinearReadEvent::Record { opcode, data } => (opcode, data),
            };
            let record = match mcap::read::parse_record(opcode, data) {
                Ok(record) => record,
                Err(error) => {
                    let cause = StopCause::Corrupt(format!("record opcode {opcode:#04x}: {error}"));
                    self.halt(cause);
                    return None;
                }
            };
            match record {
                Record::Header(header) => self.profile = Some(header.profile),
                Record::Schema { header, .. } => {
                    self.schemas.insert(header.id, header.name.into());
                }
                Record::Channel(channel) => {
                    let type_name = match self.schemas.get(&channel.schema_id) {
                        Some(name) => name.clone(),
                        None if channel.schema_id == 0 => Arc::from(""),
                        None => {
                            let why = format!(
                                "channel {} ({}) names schema {}, which was not defined before it",
                                channel.id, channel.topic, channel.schema_id
                            );
                            self.halt(StopCause::Corrupt(why));
                            return None;
                        }
                    };
                    self.channels.insert(
                        channel.id,
                        ChannelInfo {
                            topic: channel.topic.into(),
                            type_name,
                        },
                    );
                }
                Record::Message { header, data } => {
                    let Some(channel) = self.channels.get(&header.channel_id) else {
                        let why = format!(
                            "message {} names channel {}, which was not defined before it",
                            header.sequence, header.channel_id
                        );
                        self.halt(StopCause::Corrupt(why));
                        return None;
                    };
                    let message = RecordedMessage {
                        topic: channel.topic.clone(),
                        type_name: channel.type_name.clone(),
                        sequence: header.sequence,
                        log_time_ns: header.log_time,
                        publish_time_ns: header.publish_time,
                        data: data.into_owned(),
                    };
                    self.messages_read += 1;
                    self.last_log_time_ns = Some(header.log_time);
                    return Some(message);
                }
                Record::Statistics(statistics) => {
                    self.statistics_message_count = Some(statistics.message_count);
                }
                Record::Metadata(metadata) => {
                    self.metadata.push((metadata.name, metadata.metadata));
                }
                _ => {}
            }
        }
        None
    }
}
