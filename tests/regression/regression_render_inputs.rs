//! Regression (issue 23): what `mj_ilc render` took from a trace file without a bound or a check.
//!
//! - N3: a trace's time span became a frame count unbounded: a 3-line trace ending at t = 1e7 s
//!   grew to 3.3 GB and aborted, 1e15 s aborted at once, 1e300 s panicked.
//! - N4: `/dev/zero` was read until memory ran out, a FIFO blocked for ever, a 200 MB first line
//!   cost 928 MB before it was refused.
//! - N15: `render /etc/shadow` quoted root's entry in its error.
//! - N20: a trace whose time ran backwards or stayed at 0 became a 1-frame video.
//!
//! Each is refused now with exit 2 and one short line naming the file (and the line) and what was
//! expected, and nothing is written. The last test feeds `render` many malformed traces and holds
//! it to the same. Every command runs under a time bound (`BOUND`), generous for a refusal that
//! takes 40 ms (measured), so that a hang fails the test instead of stalling the suite.

use crate::common;
use std::path::Path;
use std::process::{Command, Output};
use std::time::Duration;

use proptest::prelude::*;

use common::{run_with_timeout, stderr};
use mj_ilc::report::trace_csv::columns;

/// How long a refusal may take before it counts as a hang.
const BOUND: Duration = Duration::from_secs(30);

/// The header of a trace of the built-in two-joint arm.
fn header() -> String {
    columns(2).join(",")
}

/// A row at time `t`: the arm hanging (q = q_d = (-1.5, 0)), every other quantity 0.
fn row(t: &str) -> String {
    format!("{t},-1.5,0,-1.5,0,0,0,0,0,0,0,0,0,0,0")
}

/// A trace of the built-in arm with one row per time.
fn trace(times: &[&str]) -> String {
    let mut text = header();
    for t in times {
        text.push('\n');
        text.push_str(&row(t));
    }
    text.push('\n');
    text
}

/// `mj_ilc render <input> --out <dir>/out.<ext>` under `BOUND`, with the address space limited to
/// `memory_kb` when given (`ulimit -v`; a refusal needs less than 200 MB, measured).
fn render(dir: &Path, input: &Path, ext: &str, memory_kb: Option<u64>) -> Output {
    let out = dir.join(format!("out.{ext}"));
    let mut cmd = match memory_kb {
        Some(kb) => {
            let mut c = Command::new("sh");
            c.args(["-c", &format!("ulimit -v {kb} && exec \"$0\" \"$@\"")])
                .arg(common::bin());
            c
        }
        None => Command::new(common::bin()),
    };
    cmd.arg("render")
        .arg(input)
        .arg("--out")
        .arg(&out)
        .current_dir(dir)
        .env_remove("RUST_BACKTRACE");
    run_with_timeout(cmd, dir, BOUND)
        .unwrap_or_else(|| panic!("render {} did not end within {BOUND:?}", input.display()))
}

/// Asserts the refusal every bad trace gets: exit 2, one short line with every needle, no panic,
/// nothing at --out and nothing left beside it.
fn assert_refused(dir: &Path, o: &Output, ext: &str, needles: &[&str]) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "exit {:?}: {err:.600}", o.status);
    // One line of a few hundred bytes: the message, never the file.
    assert!(err.len() < 1000, "{} bytes of error: {err:.600}", err.len());
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        !err.contains("panicked") && !err.contains("backtrace"),
        "{err}"
    );
    for n in needles {
        assert!(err.contains(n), "should say {n:?}: {err}");
    }
    assert!(!dir.join(format!("out.{ext}")).exists(), "wrote out.{ext}");
    let hidden: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".out"))
        .collect();
    assert!(hidden.is_empty(), "left {hidden:?}");
}

/// N3: a span of 1e7, 1e15 and 1e300 s is refused for its frame count, before any frame is
/// allocated; the message names the file and the largest count.
#[test]
fn n3_a_huge_time_span_is_refused_for_its_frame_count() {
    let dir = tempfile::tempdir().unwrap();
    for end in ["1e7", "1e15", "1e300"] {
        let p = dir.path().join(format!("end_{end}.csv"));
        std::fs::write(&p, trace(&["0", end])).unwrap();
        let o = render(dir.path(), &p, "webm", None);
        assert_refused(
            dir.path(),
            &o,
            "webm",
            &[&format!("end_{end}.csv"), "frames", "at most 360000"],
        );
    }
}

/// N4: a device (named or behind a link), a FIFO with no writer and a folder are refused at
/// once as what they are, without reading or blocking.
#[test]
fn n4_only_regular_files_are_read_as_traces() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let fifo = d.join("fifo.csv");
    rustix::fs::mkfifoat(rustix::fs::CWD, &fifo, rustix::fs::Mode::RUSR).unwrap();
    let zero = d.join("zero.csv");
    std::os::unix::fs::symlink("/dev/zero", &zero).unwrap();
    let folder = d.join("folder.csv");
    std::fs::create_dir(&folder).unwrap();
    for (input, what) in [
        (Path::new("/dev/zero"), "character device"),
        (&zero, "character device"),
        (&fifo, "FIFO"),
        (&folder, "folder"),
    ] {
        // 1 GB of address space: /dev/zero read to its end would need more.
        let o = render(d, input, "png", Some(1_000_000));
        let name = input.file_name().unwrap().to_str().unwrap();
        assert_refused(d, &o, "png", &[name, what, "not a regular file"]);
    }
}

/// N4: a first line of 100 MB is refused by its length in a 400 MB address space (before, its
/// reading cost 4.6 times its length and aborted there), and so is a longer row; a trace larger
/// than the longest run's (a sparse 2 GB file) is refused by its size before a row is read.
#[test]
fn n4_lines_and_files_are_bounded() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let long_header = d.join("long_header.csv");
    let mut text = "t [s],".to_string();
    text.push_str(&"x".repeat(100_000_000));
    text.push_str("\n0\n");
    std::fs::write(&long_header, text).unwrap();
    let o = render(d, &long_header, "png", Some(400_000));
    assert_refused(
        d,
        &o,
        "png",
        &["long_header.csv, line 1", "longer than 65536 bytes"],
    );
    std::fs::remove_file(&long_header).unwrap();

    let long_row = d.join("long_row.csv");
    let padded = format!("{}{}", " ".repeat(70_000), row("0.001"));
    std::fs::write(&long_row, format!("{}\n{}\n{padded}\n", header(), row("0"))).unwrap();
    let o = render(d, &long_row, "png", Some(400_000));
    assert_refused(d, &o, "png", &["long_row.csv, line 3", "longer than"]);

    let sparse = d.join("sparse.csv");
    std::fs::write(&sparse, trace(&["0", "0.001"])).unwrap();
    std::fs::File::options()
        .write(true)
        .open(&sparse)
        .unwrap()
        .set_len(2 << 30)
        .unwrap();
    let o = render(d, &sparse, "png", Some(1_000_000));
    assert_refused(
        d,
        &o,
        "png",
        &["sparse.csv", "larger than", "a trace of 2 joints"],
    );
}

/// N15: a file that is not a trace is named, never quoted: not its first line (a password
/// hash in /etc/shadow), not a column name, not a field.
#[test]
fn n15_errors_name_the_file_never_its_contents() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let secret = "SECRETHASH0123456789";
    let mut cases = vec![
        (
            "shadow",
            format!("root:$6${secret}:19000:0:99999:7:::\ndaemon:*:19000:0:99999:7:::\n"),
        ),
        ("column", header().replace("q_d2 [rad]", secret) + "\n"),
        (
            "field",
            format!(
                "{}\n{}\n",
                header(),
                row("0").replace("-1.5,0,-1.5", &format!("-1.5,{secret},-1.5"))
            ),
        ),
        ("time", format!("{}\n{}\n", header(), row(secret))),
    ];
    cases.push(("binary", format!("t [s],{secret}\u{0}\u{1}\n")));
    for (name, text) in cases {
        let p = d.join(format!("{name}.csv"));
        std::fs::write(&p, text).unwrap();
        let o = render(d, &p, "png", None);
        assert_refused(d, &o, "png", &[&format!("{name}.csv")]);
        assert!(
            !stderr(&o).contains(secret),
            "{name}: quoted: {}",
            stderr(&o)
        );
        assert!(!stderr(&o).contains("root:"), "{name}: {}", stderr(&o));
    }
    // Where this process may read the real /etc/shadow, its first line is not quoted either.
    if let Ok(text) = std::fs::read_to_string("/etc/shadow") {
        let first = text.lines().next().unwrap_or_default();
        let o = render(d, Path::new("/etc/shadow"), "png", None);
        assert_refused(d, &o, "png", &["/etc/shadow", "not a trace of mj_ilc"]);
        assert!(first.is_empty() || !stderr(&o).contains(first));
        assert!(!stderr(&o).contains("root:"), "{}", stderr(&o));
    }
}

/// N20: times that run backwards, stay at 0, or are not finite, and a single sample, are
/// refused by their line.
#[test]
fn n20_times_must_increase_over_at_least_two_samples() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let cases: [(&str, &[&str], &[&str]); 5] = [
        (
            "backwards",
            &["0", "0.002", "0.001"],
            &[
                "backwards.csv, line 4",
                "not later than line 3",
                "strictly increasing",
            ],
        ),
        (
            "at_zero",
            &["0", "0", "0"],
            &["at_zero.csv, line 3", "strictly increasing"],
        ),
        ("nan", &["0", "NaN"], &["nan.csv, line 3", "not finite"]),
        ("one", &["0"], &["one.csv, line 2", "at least two"]),
        ("none", &[], &["none.csv", "no sample"]),
    ];
    for (name, times, needles) in cases {
        let p = d.join(format!("{name}.csv"));
        std::fs::write(&p, trace(times)).unwrap();
        for ext in ["png", "webm"] {
            let o = render(d, &p, ext, None);
            assert_refused(d, &o, ext, needles);
        }
    }
}

/// One defect a trace is given; each makes it one `render` must refuse.
#[derive(Debug, Clone)]
enum Defect {
    /// Row `at`'s time no later than the row before's, by `back` s.
    Backwards { at: usize, back: f64 },
    /// A last time that makes more than 360 000 frames at 30 frames/s (12 000 s): huge, up to
    /// 1e300 s.
    TooLong(f64),
    /// A time that is not finite.
    NotFinite { at: usize, value: &'static str },
    /// A field of bytes that are not a number (with binary junk).
    Junk {
        at: usize,
        column: usize,
        bytes: Vec<u8>,
    },
    /// A line longer than 64 KiB.
    LongLine { at: usize, length: usize },
    /// A row with a field too many or too few.
    Fields { at: usize, extra: bool },
    /// Fewer than two rows.
    Short(usize),
    /// A header that is not the built-in arm's (another joint count, junk, nothing).
    Header(Vec<u8>),
    /// Random bytes, not a trace at all.
    Noise(Vec<u8>),
}

fn defect() -> impl Strategy<Value = Defect> {
    let junk = prop::collection::vec(any::<u8>(), 0..40).prop_map(|mut b| {
        b.push(b'x');
        b
    });
    prop_oneof![
        (1usize..6, 0.0f64..1e6).prop_map(|(at, back)| Defect::Backwards { at, back }),
        prop_oneof![12_002.0f64..1e7, 1e7f64..1e300].prop_map(Defect::TooLong),
        (
            0usize..6,
            prop::sample::select(vec!["NaN", "inf", "-inf", "nan", "+inf"])
        )
            .prop_map(|(at, value)| Defect::NotFinite { at, value }),
        (0usize..6, 0usize..15, junk).prop_map(|(at, column, bytes)| Defect::Junk {
            at,
            column,
            bytes
        }),
        (0usize..6, 65_537usize..200_000).prop_map(|(at, length)| Defect::LongLine { at, length }),
        (0usize..6, any::<bool>()).prop_map(|(at, extra)| Defect::Fields { at, extra }),
        (0usize..2).prop_map(Defect::Short),
        prop_oneof![
            Just(columns(3).join(",").into_bytes()),
            Just(columns(1).join(",").into_bytes()),
            Just(Vec::new()),
            prop::collection::vec(any::<u8>(), 1..200),
        ]
        .prop_map(Defect::Header),
        prop::collection::vec(any::<u8>(), 1..4000).prop_map(Defect::Noise),
    ]
}

/// A trace of six rows with `defect`: row i at time i + `offsets[i]` (offsets in [0, 1): times
/// increasing, 6 s in all, valid as they stand).
fn malformed(offsets: &[f64], defect: &Defect) -> Vec<u8> {
    let t: Vec<String> = (0..6)
        .map(|i| format!("{}", i as f64 + offsets[i]))
        .collect();
    let mut rows: Vec<Vec<u8>> = t.iter().map(|t| row(t).into_bytes()).collect();
    let mut head = header().into_bytes();
    let set_time = |rows: &mut Vec<Vec<u8>>, at: usize, value: &str| {
        let tail = row("").into_bytes();
        rows[at] = [value.as_bytes(), &tail].concat();
    };
    match defect {
        Defect::Backwards { at, back } => {
            let before: f64 = t[at - 1].parse().unwrap();
            set_time(&mut rows, *at, &format!("{}", before - back));
        }
        Defect::TooLong(end) => set_time(&mut rows, 5, &format!("{end:e}")),
        Defect::NotFinite { at, value } => set_time(&mut rows, *at, value),
        Defect::Junk { at, column, bytes } => {
            let mut fields: Vec<Vec<u8>> = rows[*at]
                .split(|&b| b == b',')
                .map(<[u8]>::to_vec)
                .collect();
            fields[*column] = bytes.clone();
            rows[*at] = fields.join(&b","[..]);
        }
        Defect::LongLine { at, length } => {
            let pad = length.saturating_sub(rows[*at].len());
            rows[*at] = [vec![b' '; pad], rows[*at].clone()].concat();
        }
        Defect::Fields { at, extra } => {
            if *extra {
                rows[*at].extend_from_slice(b",0");
            } else {
                let cut = rows[*at].iter().rposition(|&b| b == b',').unwrap();
                rows[*at].truncate(cut);
            }
        }
        Defect::Short(n) => rows.truncate(*n),
        Defect::Header(h) => head = h.clone(),
        Defect::Noise(bytes) => return bytes.clone(),
    }
    let mut text = head;
    for r in rows {
        text.push(b'\n');
        text.extend_from_slice(&r);
    }
    text.push(b'\n');
    text
}

proptest! {
    // 64 cases of 40 ms each (a refusal, measured): a few seconds.
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Whatever the defect, `render` refuses the trace: exit 2, no panic or abort, a short
    /// message, nothing written, within the bound (in a 1 GB address space: no count from the
    /// file is allocated unbounded).
    #[test]
    fn malformed_traces_are_refused_quickly_and_quietly(
        offsets in prop::collection::vec(0.0f64..1.0, 6),
        defect in defect(),
        video in any::<bool>(),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("trace.csv");
        std::fs::write(&p, malformed(&offsets, &defect)).unwrap();
        // A still shows four instants of any span: only a video counts frames.
        let ext = if video || matches!(defect, Defect::TooLong(_)) { "webm" } else { "png" };
        let o = render(dir.path(), &p, ext, Some(1_000_000));
        assert_refused(dir.path(), &o, ext, &["trace.csv"]);
    }
}

/// The same for what is not a file to read: a FIFO, a link to /dev/zero, a folder, an empty
/// file, a file that is not there.
#[test]
fn malformed_inputs_that_are_not_files_are_refused_quickly_and_quietly() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    rustix::fs::mkfifoat(
        rustix::fs::CWD,
        d.join("trace_fifo"),
        rustix::fs::Mode::RUSR,
    )
    .unwrap();
    std::os::unix::fs::symlink("/dev/zero", d.join("trace_zero")).unwrap();
    std::fs::create_dir(d.join("trace_dir")).unwrap();
    std::fs::write(d.join("trace_empty"), "").unwrap();
    for name in [
        "trace_fifo",
        "trace_zero",
        "trace_dir",
        "trace_empty",
        "trace_missing",
    ] {
        for ext in ["png", "webm"] {
            let o = render(d, &d.join(name), ext, Some(1_000_000));
            assert_refused(d, &o, ext, &[name]);
        }
    }
}
