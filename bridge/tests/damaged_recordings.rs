//! Damaged recordings: cut at any byte, corrupted at any byte, or left
//! behind by a crash mid-recording. The reader never panics, yields only
//! whole, correct messages (a prefix of what was written) and says where
//! it stopped.

use std::cell::RefCell;
use std::io::{Cursor, Seek, SeekFrom, Write};
use std::rc::Rc;

use handsight_bridge::mcap::sample::write_sample_mission;
use handsight_bridge::mcap::{
    RecordedMessage, Recorder, RecorderOptions, RecordingReader, StopCause,
};
use mcap::Compression;
use proptest::prelude::*;

fn recording(compression: Option<Compression>, cycles: u64) -> Vec<u8> {
    let options = RecorderOptions {
        compression,
        chunk_size_bytes: 8 * 1024,
        ..RecorderOptions::default()
    };
    let mut recorder = Recorder::new(Cursor::new(Vec::new()), options, "<memory>").unwrap();
    write_sample_mission(&mut recorder, cycles).unwrap();
    recorder.finish().unwrap().into_inner()
}

fn read_all(
    bytes: &[u8],
) -> (
    Vec<RecordedMessage>,
    Option<handsight_bridge::mcap::ReadStop>,
) {
    let mut reader = RecordingReader::from_bytes(bytes);
    let messages: Vec<_> = reader.by_ref().collect();
    (messages, reader.stop().cloned())
}

/// File offset where each message record ends, in file order, for a
/// recording with uncompressed chunks: the chunk's records start after its
/// 9-byte opcode and length and its 40-byte header (compression ""), and a
/// message record is 9 + 22 header bytes + its data.
fn message_end_offsets(bytes: &[u8]) -> Vec<u64> {
    let summary = mcap::read::Summary::read(bytes).unwrap().unwrap();
    let mut ends = Vec::new();
    for chunk in &summary.chunk_indexes {
        assert_eq!(chunk.compression, "");
        if chunk.message_index_offsets.is_empty() {
            continue; // a chunk of schemas and channels only
        }
        let records_start = chunk.chunk_start_offset + 9 + 40;
        let indexes = summary.read_message_indexes(bytes, chunk).unwrap();
        let mut in_chunk: Vec<(u64, u64)> = Vec::new();
        for (_channel, entries) in indexes {
            for entry in entries {
                let at = records_start + entry.offset;
                let len =
                    u64::from_le_bytes(bytes[at as usize + 1..at as usize + 9].try_into().unwrap());
                in_chunk.push((at, at + 9 + len));
            }
        }
        in_chunk.sort();
        ends.extend(in_chunk.into_iter().map(|(_, end)| end));
    }
    ends
}

fn assert_prefix(read: &[RecordedMessage], full: &[RecordedMessage]) {
    assert!(read.len() <= full.len());
    for (a, b) in read.iter().zip(full) {
        assert_eq!(a, b);
    }
}

proptest! {
    // A fixed seed: every run (CI included) tries the same cases.
    #![proptest_config(ProptestConfig {
        cases: 96,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261226),
        ..ProptestConfig::default()
    })]

    /// Uncompressed chunks: a cut at byte k yields exactly the messages
    /// whose records end at or before k.
    #[test]
    fn truncated_raw_recording_reads_every_whole_message(cut_fraction in 0.0f64..1.0) {
        let bytes = recording(None, 40);
        let (full, stop) = read_all(&bytes);
        prop_assert_eq!(stop, None);
        let ends = message_end_offsets(&bytes);
        prop_assert_eq!(ends.len(), full.len());
        let cut = (cut_fraction * bytes.len() as f64) as usize;
        let (read, stop) = read_all(&bytes[..cut]);
        let expected = ends.iter().filter(|&&end| end <= cut as u64).count();
        prop_assert_eq!(read.len(), expected);
        assert_prefix(&read, &full);
        let stop = stop.expect("a cut file says where it stopped");
        prop_assert_eq!(stop.cause, StopCause::Truncated);
        prop_assert_eq!(stop.messages_read, expected as u64);
        prop_assert!(stop.byte_offset <= cut as u64);
        prop_assert_eq!(stop.file_len, Some(cut as u64));
    }

    /// zstd chunks: a cut yields at least every message of the chunks
    /// wholly before it, and only correct messages.
    #[test]
    fn truncated_zstd_recording_reads_every_whole_chunk(cut_fraction in 0.0f64..1.0) {
        let bytes = recording(Some(Compression::Zstd), 40);
        let (full, _) = read_all(&bytes);
        let summary = mcap::read::Summary::read(&bytes).unwrap().unwrap();
        let cut = (cut_fraction * bytes.len() as f64) as usize;
        let whole_chunks_messages: usize = summary
            .chunk_indexes
            .iter()
            .filter(|c| c.chunk_start_offset + c.chunk_length <= cut as u64)
            .filter(|c| !c.message_index_offsets.is_empty())
            .map(|c| {
                summary.read_message_indexes(&bytes, c).unwrap().values().map(Vec::len).sum::<usize>()
            })
            .sum();
        let (read, stop) = read_all(&bytes[..cut]);
        prop_assert!(read.len() >= whole_chunks_messages);
        assert_prefix(&read, &full);
        prop_assert_eq!(stop.expect("cut").cause, StopCause::Truncated);
    }

    /// One corrupted byte anywhere: no panic, and either the reader stops
    /// with a cause or every message it gave is the original.
    #[test]
    fn corrupted_byte_never_panics(at_fraction in 0.0f64..1.0, mask in 1u8..=255) {
        let mut bytes = recording(Some(Compression::Zstd), 30);
        let (full, _) = read_all(&bytes);
        let at = ((at_fraction * bytes.len() as f64) as usize).min(bytes.len() - 1);
        bytes[at] ^= mask;
        let (read, stop) = read_all(&bytes);
        match stop {
            Some(stop) => {
                prop_assert_eq!(stop.messages_read, read.len() as u64);
                prop_assert!(!stop.to_string().is_empty());
            }
            None => prop_assert_eq!(&read, &full),
        }
    }
}

#[test]
fn a_whole_recording_has_no_stop() {
    let bytes = recording(Some(Compression::Zstd), 20);
    let (read, stop) = read_all(&bytes);
    assert_eq!(stop, None);
    assert!(!read.is_empty());
}

#[test]
fn the_stop_message_says_where() {
    let bytes = recording(None, 20);
    let cut = bytes.len() / 2;
    let (read, stop) = read_all(&bytes[..cut]);
    let text = stop.unwrap().to_string();
    assert!(text.contains(&format!("of {cut}")), "{text}");
    assert!(
        text.contains(&format!("after {} whole messages", read.len())),
        "{text}"
    );
    assert!(text.contains("truncated"), "{text}");
}

/// An output shared with the test, so it can look at what the file holds
/// at any moment, as a crash would leave it.
#[derive(Clone, Default)]
struct SharedFile(Rc<RefCell<Cursor<Vec<u8>>>>);

impl Write for SharedFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0.borrow_mut().write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl Seek for SharedFile {
    fn seek(&mut self, pos: SeekFrom) -> std::io::Result<u64> {
        self.0.borrow_mut().seek(pos)
    }
}

/// A crash mid-recording (the writer never finishes) loses at most the
/// chunk being written: every message before the last chunk boundary is
/// read back.
#[test]
fn a_crash_loses_at_most_the_open_chunk() {
    use handsight_bridge::mcap::sample::{MissionTopics, SampleMission};
    let file = SharedFile::default();
    let options = RecorderOptions {
        chunk_size_bytes: 8 * 1024,
        ..RecorderOptions::default()
    };
    let mut recorder = Recorder::new(file.clone(), options, "<shared>").unwrap();
    let topics = MissionTopics::register(&mut recorder).unwrap();
    let mut mission = SampleMission::new();
    let mut written = 0u64;
    let mut at_last_flush = 0u64;
    for cycle in 0..60 {
        written += u64::from(mission.write_cycle(&mut recorder, &topics, cycle).unwrap());
        if cycle == 30 {
            recorder.flush().unwrap();
            at_last_flush = written;
        }
    }
    // The crash: look at the bytes now, before finish() or drop.
    let on_disk = file.0.borrow().get_ref().clone();
    let (read, stop) = read_all(&on_disk);
    assert!(
        read.len() as u64 >= at_last_flush,
        "{} < {at_last_flush}",
        read.len()
    );
    assert!((read.len() as u64) < written);
    assert_eq!(stop.unwrap().cause, StopCause::Truncated);
    std::mem::forget(recorder); // a crash runs no destructor
}
