//! The typed MCAP writer: register a topic once, then write messages.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::marker::PhantomData;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

use mcap::records::{MessageHeader, Metadata};
use mcap::{Compression, WriteOptions, Writer};

use super::{encode_cdr_into, schema_text, QosProfile, RosMessage};
use crate::BridgeError;

/// How a recording is written. Every default in one place.
#[derive(Clone, Copy, Debug)]
pub struct RecorderOptions {
    /// Chunk compression: zstd by default; `None` for raw chunks.
    pub compression: Option<Compression>,
    /// Target uncompressed chunk size, bytes (default 1 MiB). A chunk is
    /// what a crash can lose, and about what the writer holds in memory.
    pub chunk_size_bytes: u64,
    /// zstd level; 0 is zstd's default (3).
    pub compression_level: u32,
    /// zstd worker threads; 0 (the default) compresses in the writing
    /// thread, so recording costs one core at most and nothing else.
    pub compression_threads: u32,
}

impl Default for RecorderOptions {
    fn default() -> Self {
        Self {
            compression: Some(Compression::Zstd),
            chunk_size_bytes: 1024 * 1024,
            compression_level: 0,
            compression_threads: 0,
        }
    }
}

/// A registered topic: pass it to [`Recorder::write`]. Typed, so a topic
/// only takes the message type it was registered with.
#[derive(Debug)]
pub struct TopicHandle<T> {
    index: usize,
    recorder_id: u64,
    _type: PhantomData<fn(&T)>,
}

impl<T> Clone for TopicHandle<T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<T> Copy for TopicHandle<T> {}

#[derive(Debug)]
struct RegisteredTopic {
    name: String,
    channel_id: u16,
    next_sequence: u32,
}

static NEXT_RECORDER_ID: AtomicU64 = AtomicU64::new(1);

/// Writes a ROS 2 MCAP recording: profile `ros2`, `ros2msg` schemas, `cdr`
/// channels with `offered_qos_profiles`, chunked and compressed, with a
/// summary and statistics when [`finish`](Self::finish)ed. It streams:
/// memory holds one chunk (plus one small index entry per finished chunk),
/// however long the run. Dropping it without `finish` (a panic unwinding)
/// still writes the summary, ignoring errors; call `finish` to see them.
pub struct Recorder<W: Write + Seek = BufWriter<File>> {
    writer: Writer<W>,
    label: String,
    topics: Vec<RegisteredTopic>,
    scratch: Vec<u8>,
    id: u64,
}

impl Recorder<BufWriter<File>> {
    /// Creates (or truncates) the file at `path` and starts a recording.
    pub fn create(path: impl AsRef<Path>, options: RecorderOptions) -> Result<Self, BridgeError> {
        let path = path.as_ref();
        let file = File::create(path).map_err(|source| BridgeError::Io {
            action: "creating",
            path: path.to_path_buf(),
            source,
        })?;
        Self::new(
            BufWriter::with_capacity(64 * 1024, file),
            options,
            path.display().to_string(),
        )
    }
}

impl<W: Write + Seek> Recorder<W> {
    /// Starts a recording on `out`; `label` names it in errors (a path, or
    /// `<memory>`).
    pub fn new(
        out: W,
        options: RecorderOptions,
        label: impl Into<String>,
    ) -> Result<Self, BridgeError> {
        let label = label.into();
        let write_options = WriteOptions::new()
            .profile("ros2")
            .library(concat!("handsight-bridge/", env!("CARGO_PKG_VERSION")))
            .compression(options.compression)
            .chunk_size(Some(options.chunk_size_bytes))
            .compression_level(options.compression_level)
            .compression_threads(options.compression_threads);
        let writer = write_options
            .create(out)
            .map_err(|source| BridgeError::Mcap {
                what: "the header".into(),
                path: label.clone(),
                source,
            })?;
        Ok(Self {
            writer,
            label,
            topics: Vec::new(),
            scratch: Vec::with_capacity(4096),
            id: NEXT_RECORDER_ID.fetch_add(1, Ordering::Relaxed),
        })
    }

    /// Registers `topic` carrying `T`, offered with `qos`. Each topic once.
    pub fn add_topic<T: RosMessage>(
        &mut self,
        topic: &str,
        qos: QosProfile,
    ) -> Result<TopicHandle<T>, BridgeError> {
        if !topic.starts_with('/') {
            return Err(BridgeError::Topic {
                topic: topic.into(),
                reason: "a recorded topic name is absolute: it starts with '/'".into(),
            });
        }
        if self.topics.iter().any(|t| t.name == topic) {
            return Err(BridgeError::Topic {
                topic: topic.into(),
                reason: "already registered in this recording".into(),
            });
        }
        let definition = &T::DEFINITION;
        let mcap_error = |source| BridgeError::Mcap {
            what: format!("topic {topic}"),
            path: self.label.clone(),
            source,
        };
        let schema_id = self
            .writer
            .add_schema(
                definition.name,
                "ros2msg",
                schema_text(definition).as_bytes(),
            )
            .map_err(mcap_error)?;
        let metadata = BTreeMap::from([("offered_qos_profiles".to_string(), qos.offered_yaml())]);
        let channel_id = self
            .writer
            .add_channel(schema_id, topic, "cdr", &metadata)
            .map_err(|source| BridgeError::Mcap {
                what: format!("topic {topic}"),
                path: self.label.clone(),
                source,
            })?;
        self.topics.push(RegisteredTopic {
            name: topic.to_string(),
            channel_id,
            next_sequence: 0,
        });
        Ok(TopicHandle {
            index: self.topics.len() - 1,
            recorder_id: self.id,
            _type: PhantomData,
        })
    }

    /// Writes one message: `log_time_ns` is when it was received (or
    /// recorded), `publish_time_ns` when it was sent, both in ns on the
    /// recording's clock. Reuses one buffer: no allocation per message.
    pub fn write<T: RosMessage>(
        &mut self,
        topic: &TopicHandle<T>,
        log_time_ns: u64,
        publish_time_ns: u64,
        message: &T,
    ) -> Result<(), BridgeError> {
        if topic.recorder_id != self.id {
            return Err(BridgeError::Topic {
                topic: format!("#{}", topic.index),
                reason: "handle belongs to another recorder".into(),
            });
        }
        encode_cdr_into(message, &mut self.scratch)?;
        let registered = &mut self.topics[topic.index];
        let header = MessageHeader {
            channel_id: registered.channel_id,
            sequence: registered.next_sequence,
            log_time: log_time_ns,
            publish_time: publish_time_ns,
        };
        registered.next_sequence = registered.next_sequence.wrapping_add(1);
        self.writer
            .write_to_known_channel(&header, &self.scratch)
            .map_err(|source| BridgeError::Mcap {
                what: format!("a message on {}", registered.name),
                path: self.label.clone(),
                source,
            })
    }

    /// Writes an MCAP metadata record (e.g. the mission configuration under
    /// [`topics::MISSION_CONFIG_METADATA`](super::topics::MISSION_CONFIG_METADATA)).
    /// Closes the current chunk first, as the format requires.
    pub fn write_metadata(
        &mut self,
        name: &str,
        entries: BTreeMap<String, String>,
    ) -> Result<(), BridgeError> {
        self.writer
            .write_metadata(&Metadata {
                name: name.to_string(),
                metadata: entries,
            })
            .map_err(|source| BridgeError::Mcap {
                what: format!("metadata {name}"),
                path: self.label.clone(),
                source,
            })
    }

    /// Closes the current chunk and flushes it to the output, so a crash
    /// after this loses nothing written before it.
    pub fn flush(&mut self) -> Result<(), BridgeError> {
        self.writer.flush().map_err(|source| BridgeError::Mcap {
            what: "a flush".into(),
            path: self.label.clone(),
            source,
        })
    }

    /// Writes the last chunk, the summary (schemas, channels, statistics,
    /// indexes) and the footer, flushes, and hands back the output.
    pub fn finish(mut self) -> Result<W, BridgeError> {
        self.writer.finish().map_err(|source| BridgeError::Mcap {
            what: "the summary".into(),
            path: self.label.clone(),
            source,
        })?;
        let mut out = self.writer.into_inner();
        out.flush().map_err(|source| BridgeError::Mcap {
            what: "the last bytes".into(),
            path: self.label.clone(),
            source: source.into(),
        })?;
        Ok(out)
    }
}
