//! The scalar log as TensorBoard reads it: the event file is a sequence of TFRecords (length,
//! masked CRC-32C of the length, an `Event` protobuf, masked CRC-32C of the data); its first
//! event names the file version and each later one carries a `Summary` with a tagged
//! `simple_value`. Parsed here by hand, so CI checks what `scripts/check_tensorboard.py` checks
//! with TensorBoard's own `EventAccumulator`.
use std::path::Path;

use hisrl_train::logging::ScalarLog;

/// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78), bitwise.
fn crc32c(data: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in data {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 == 1 {
                (crc >> 1) ^ 0x82f6_3b78
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// TFRecord's masking of a CRC.
fn masked(crc: u32) -> u32 {
    crc.rotate_right(15).wrapping_add(0xa282_ead8)
}

fn varint(b: &[u8], at: &mut usize) -> u64 {
    let (mut v, mut shift) = (0u64, 0);
    loop {
        let byte = b[*at];
        *at += 1;
        v |= u64::from(byte & 0x7f) << shift;
        if byte & 0x80 == 0 {
            return v;
        }
        shift += 7;
    }
}

/// Protobuf fields of one message: (field number, wire type, payload bytes or varint value).
fn fields(b: &[u8]) -> Vec<(u64, u64, Vec<u8>)> {
    let mut at = 0;
    let mut out = Vec::new();
    while at < b.len() {
        let key = varint(b, &mut at);
        let (field, wire) = (key >> 3, key & 7);
        let payload = match wire {
            0 => varint(b, &mut at).to_le_bytes().to_vec(),
            1 => {
                at += 8;
                b[at - 8..at].to_vec()
            }
            2 => {
                let n = varint(b, &mut at) as usize;
                at += n;
                b[at - n..at].to_vec()
            }
            5 => {
                at += 4;
                b[at - 4..at].to_vec()
            }
            w => panic!("unexpected wire type {w}"),
        };
        out.push((field, wire, payload));
    }
    out
}

/// The records of the one event file in `dir`, each checked against its two CRCs.
fn records(dir: &Path) -> Vec<Vec<u8>> {
    let file = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("events.out.tfevents.")
        })
        .expect("an event file");
    let bytes = std::fs::read(file).unwrap();
    let mut at = 0;
    let mut events = Vec::new();
    while at < bytes.len() {
        let len_bytes = &bytes[at..at + 8];
        let len = u64::from_le_bytes(len_bytes.try_into().unwrap()) as usize;
        let len_crc = u32::from_le_bytes(bytes[at + 8..at + 12].try_into().unwrap());
        assert_eq!(
            len_crc,
            masked(crc32c(len_bytes)),
            "length CRC of record {}",
            events.len()
        );
        let data = &bytes[at + 12..at + 12 + len];
        let data_crc = u32::from_le_bytes(bytes[at + 12 + len..at + 16 + len].try_into().unwrap());
        assert_eq!(
            data_crc,
            masked(crc32c(data)),
            "data CRC of record {}",
            events.len()
        );
        events.push(data.to_vec());
        at += 16 + len;
    }
    events
}

#[test]
fn event_files_are_well_formed_tfrecords_of_tagged_scalars() {
    let dir = tempfile::tempdir().unwrap();
    let mut log = ScalarLog::open(dir.path(), 0).unwrap();
    log.scalar("charts/SPS", 21_000.0, 2048).unwrap();
    log.scalar("eval/rms_acc_w", 0.3627, 4096).unwrap();
    log.flush().unwrap();
    drop(log);
    let events = records(dir.path());
    assert_eq!(events.len(), 3, "file version + two scalars");
    let first = fields(&events[0]);
    assert!(first
        .iter()
        .any(|(f, _, p)| *f == 3 && p.as_slice() == b"brain.Event:2"));
    let mut scalars = Vec::new();
    for e in &events[1..] {
        let f = fields(e);
        let step = f
            .iter()
            .find(|(n, _, _)| *n == 2)
            .map(|(_, _, p)| u64::from_le_bytes(p[..8].try_into().unwrap()))
            .unwrap();
        let summary = &f.iter().find(|(n, _, _)| *n == 5).unwrap().2;
        let value = &fields(summary)[0].2;
        let v = fields(value);
        let tag = String::from_utf8(v.iter().find(|(n, _, _)| *n == 1).unwrap().2.clone()).unwrap();
        let x = f32::from_le_bytes(
            v.iter().find(|(n, w, _)| *n == 2 && *w == 5).unwrap().2[..4]
                .try_into()
                .unwrap(),
        );
        scalars.push((tag, step, x));
    }
    assert_eq!(
        scalars,
        [
            ("charts/SPS".to_string(), 2048, 21_000.0f32),
            ("eval/rms_acc_w".to_string(), 4096, 0.3627f32)
        ]
    );
    let csv = std::fs::read_to_string(dir.path().join("scalars.csv")).unwrap();
    assert_eq!(
        csv,
        "step,tag,value\n2048,charts/SPS,21000\n4096,eval/rms_acc_w,0.3627\n"
    );
}

#[test]
fn a_resumed_log_opens_with_a_session_start_just_past_its_checkpoint() {
    let dir = tempfile::tempdir().unwrap();
    let mut log = ScalarLog::open(dir.path(), 4096).unwrap();
    log.scalar("charts/SPS", 20_000.0, 6144).unwrap();
    log.flush().unwrap();
    drop(log);
    let events = records(dir.path());
    assert_eq!(events.len(), 3, "file version, session start, one scalar");
    let start = fields(&events[1]);
    let step = start.iter().find(|(n, _, _)| *n == 2).unwrap();
    // TensorBoard purges earlier points at steps >= this one: the killed run's past 4096
    assert_eq!(u64::from_le_bytes(step.2[..8].try_into().unwrap()), 4097);
    let session = &start
        .iter()
        .find(|(n, _, _)| *n == 7)
        .expect("Event.session_log")
        .2;
    let status = fields(session);
    assert_eq!(status.len(), 1);
    assert_eq!(
        (status[0].0, status[0].1),
        (1, 0),
        "SessionLog.status, a varint"
    );
    assert_eq!(
        u64::from_le_bytes(status[0].2[..8].try_into().unwrap()),
        1,
        "START"
    );
}
