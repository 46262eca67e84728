//! Bad bytes in the MCAP reader behind `gaitmix plot` and `gaitmix log
//! recover`: a changed byte is an error or changes nothing (about 8 % of single-byte flips
//! aborted `plot` on a huge declared chunk size, and chunks whose CRC failed were drawn);
//! sizes and lengths the file declares are never trusted; a killed log is recovered complete
//! and indexed.

use std::io::Cursor;

use gaitmix_sim::log::{Frame, LogEnd, LogError, McapLog, Pose3, StepEvent, read_log, recover};

const URDF: &str = r#"<robot name="t"><link name="BODY"/></robot>"#;

/// A small finished log: two steps of ten frames, each step flushed.
fn small_log() -> Vec<u8> {
    let mut log = McapLog::new(Cursor::new(Vec::new()), "t", URDF).expect("log");
    let names = vec!["J0".to_string(), "J1".to_string()];
    for k in 0..2 {
        let t0 = k as f64;
        log.step_event(&StepEvent {
            t: t0,
            index: k + 1,
            kind: "Normal",
            foot: "left",
            commanded: [0.1 * k as f64, 0.09, 0.0],
            achieved: None,
        })
        .expect("event");
        for f in 0..10 {
            let t = t0 + 0.02 * f as f64;
            log.frame(&Frame {
                t,
                links: &[("BODY", Pose3::IDENTITY)],
                joint_names: &names,
                joint_angles: &[0.1, t],
                joint_targets: &[0.1, t],
                torso: Pose3::IDENTITY,
                zmp_reference: [t, 0.0],
                zmp_measured: Some([t, 0.001]),
                support_polygon: &[[0.1, 0.1], [-0.1, 0.1], [-0.1, -0.1]],
            })
            .expect("frame");
        }
        log.flush_step().expect("flush");
    }
    log.finish().expect("finish").into_inner()
}

/// Offsets of the top-level records with opcode `op` (magic, then opcode, u64 length, body).
fn records(bytes: &[u8], op: u8) -> Vec<usize> {
    let mut out = Vec::new();
    let mut pos = mcap::MAGIC.len();
    while pos + 9 <= bytes.len() {
        let len = u64::from_le_bytes(bytes[pos + 1..pos + 9].try_into().expect("8 bytes"));
        if bytes[pos] == op {
            out.push(pos);
        }
        if bytes[pos] == 0x02 {
            break; // the footer
        }
        pos += 9 + len as usize;
    }
    out
}

#[test]
fn a_changed_byte_is_an_error_or_changes_nothing() {
    let bytes = small_log();
    let original = read_log(&bytes).expect("the log reads");
    assert_eq!(original.end, LogEnd::Complete);
    let (mut refused, mut same) = (0, 0);
    for pos in 0..bytes.len() {
        let mut b = bytes.clone();
        b[pos] ^= 1 << (pos % 8);
        match read_log(&b) {
            Err(_) => refused += 1,
            Ok(log) => {
                assert_eq!(
                    log.messages, original.messages,
                    "byte {pos} changed a message"
                );
                same += 1;
            }
        }
    }
    // Most bytes are covered by a CRC; the end magic and padding are not (they change nothing).
    assert!(
        refused > 9 * same,
        "{refused} refused, {same} read the same"
    );
}

#[test]
fn a_chunk_that_declares_a_huge_size_is_refused_not_allocated() {
    let bytes = small_log();
    let chunk = records(&bytes, 0x06)[0];
    // Chunk body: message start and end time, then the uncompressed size.
    let at = chunk + 9 + 16;
    let mut b = bytes.clone();
    b[at..at + 8].copy_from_slice(&(1u64 << 40).to_le_bytes());
    assert!(read_log(&b).is_err(), "a finished file with a bad chunk");
}

/// Found by the `mcap_log` fuzz target: a metadata string claiming 4 GiB made the mcap crate's
/// parser reserve 4 GiB before noticing the record is a few bytes long.
#[test]
fn a_string_length_beyond_its_record_is_refused() {
    let bytes = small_log();
    let meta = records(&bytes, 0x0C)[0];
    let mut b = bytes.clone();
    b[meta + 9..meta + 13].copy_from_slice(&0xFFFF_FFFBu32.to_le_bytes());
    match read_log(&b) {
        Err(LogError::BadRecord { opcode }) => assert_eq!(opcode, 0x0C),
        other => panic!("expected BadRecord, got {other:?}"),
    }
}

/// `gaitmix log recover`: a log cut anywhere (a killed writer) becomes a complete, indexed file
/// with the messages that could be read.
#[test]
fn recover_makes_a_cut_log_complete_and_indexed() {
    let bytes = small_log();
    let full = read_log(&bytes).expect("reads").messages;
    for cut in [bytes.len() - 1, bytes.len() * 2 / 3, bytes.len() / 3, 200] {
        let killed = &bytes[..cut];
        let before = read_log(killed).expect("a cut log reads");
        assert_eq!(before.end, LogEnd::Truncated, "cut at {cut}");
        let (copy, what) = recover(killed).expect("recovers");
        assert_eq!(what.end, LogEnd::Truncated);
        assert_eq!(what.messages, before.messages.len());
        let after = read_log(&copy).expect("the copy reads");
        assert_eq!(after.end, LogEnd::Complete);
        assert_eq!(after.messages, before.messages);
        assert_eq!(after.messages[..], full[..after.messages.len()]);
        let summary = mcap::Summary::read(&copy)
            .expect("a summary")
            .expect("indexed");
        assert_eq!(
            summary.stats.expect("statistics").message_count,
            after.messages.len() as u64
        );
    }
}

/// A log whose chunks another tool recompressed with a codec gaitmix does not read (the chunk
/// record's compression field, a length-prefixed string after three u64 and a u32, made
/// `lz4`): an error that names the codec, not an empty or partial log.
#[test]
fn a_chunk_in_another_codec_is_refused_by_name() {
    let bytes = small_log();
    let at = records(&bytes, 0x06)[0];
    let body = at + 9;
    let field = body + 8 + 8 + 8 + 4;
    let name_len =
        u32::from_le_bytes(bytes[field..field + 4].try_into().expect("4 bytes")) as usize;
    assert_eq!(&bytes[field + 4..field + 4 + name_len], b"zstd");
    let mut edited = bytes[..field].to_vec();
    edited.extend_from_slice(&3u32.to_le_bytes());
    edited.extend_from_slice(b"lz4");
    edited.extend_from_slice(&bytes[field + 4 + name_len..]);
    let len = u64::from_le_bytes(bytes[at + 1..at + 9].try_into().expect("8 bytes")) - 1;
    edited[at + 1..at + 9].copy_from_slice(&len.to_le_bytes());
    let err = read_log(&edited).expect_err("an lz4 chunk is refused");
    assert!(err.to_string().contains("`lz4`"), "{err}");
}
