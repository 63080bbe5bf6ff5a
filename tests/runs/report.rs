//! What a run leaves for a person to look at: the figures (PNG and SVG), the traces (CSV), the
//! report page (checked in headless Chromium) and the progress bar.

use crate::common;
use std::path::{Path, PathBuf};
use std::process::Command;

use common::{mj_ilc, stderr, stdout, summary};
use mj_ilc::report::trace_csv::columns;

const FIGURES: [&str; 11] = [
    "fig1_q1_k1",
    "fig2_q1_kN",
    "fig3_q2_k1",
    "fig4_q2_kN",
    "fig5_e1_k1",
    "fig6_e1_kN",
    "fig7_e2_k1",
    "fig8_e2_kN",
    "convergence",
    "dhat",
    "torque",
];

/// Runs `mj_ilc` with `args` into `<tmp>/out` and returns (tempdir, out folder).
fn run_into(args: &[&str]) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let mut all = vec!["--out", "out"];
    all.extend_from_slice(args);
    let o = mj_ilc(dir.path(), &all);
    assert!(
        o.status.code() == Some(0) || o.status.code() == Some(3),
        "exit {:?}: {}",
        o.status.code(),
        stderr(&o)
    );
    let out = dir.path().join("out");
    (dir, out)
}

/// A trace CSV: the header and the rows as numbers.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut r = csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let header = r.headers().unwrap().iter().map(str::to_string).collect();
    let rows = r
        .records()
        .map(|rec| {
            rec.unwrap()
                .iter()
                .map(|f| {
                    f.parse::<f64>()
                        .unwrap_or_else(|_| panic!("{f:?} is not a number"))
                })
                .collect()
        })
        .collect();
    (header, rows)
}

/// The PNG's width and height, from its IHDR chunk, after checking the signature.
fn png_size(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).unwrap();
    assert_eq!(
        &b[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} is not a PNG",
        path.display()
    );
    assert_eq!(
        &b[12..16],
        b"IHDR",
        "{}: no IHDR chunk first",
        path.display()
    );
    let be = |i: usize| u32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
    (be(16), be(20))
}

/// max_i |column_i| and the RMS over two columns, as summary.json defines them.
fn max_abs(rows: &[Vec<f64>], col: usize) -> f64 {
    rows.iter().map(|r| r[col].abs()).fold(0.0, f64::max)
}

/// Every figure exists twice: as a PNG of the documented width whose compressed size shows it is
/// not blank (a white 1000×560 PNG compresses to under 10 kB; these carry text and curves), and as
/// a complete SVG document with text whose curves hold every sample: one point per iteration on
/// the convergence plot (20), one per time step (4001) on the others.
#[test]
fn every_run_writes_every_figure_as_png_and_svg() {
    let (_tmp, out) = run_into(&[]);
    for name in FIGURES {
        let png = out.join(format!("{name}.png"));
        let (w, h) = png_size(&png);
        assert_eq!(w, 1000, "{name}.png width");
        assert!((500..=1400).contains(&h), "{name}.png height {h}");
        let bytes = std::fs::metadata(&png).unwrap().len();
        assert!(bytes > 30_000, "{name}.png is only {bytes} bytes");

        let svg = std::fs::read_to_string(out.join(format!("{name}.svg"))).unwrap();
        assert!(
            svg.contains("<svg") && svg.trim_end().ends_with("</svg>"),
            "{name}.svg"
        );
        assert!(svg.contains("<text"), "{name}.svg has no text");
        let longest = svg
            .split("points=\"")
            .skip(1)
            .map(|p| p.split('"').next().unwrap_or("").split_whitespace().count())
            .max()
            .unwrap_or(0);
        let want = if name == "convergence" { 20 } else { 4001 };
        assert_eq!(longest, want, "{name}.svg: longest curve");
    }
    // The titles name the scenario and the iteration shown.
    let svg = std::fs::read_to_string(out.join("fig2_q1_kN.svg")).unwrap();
    assert!(
        svg.contains("k = 20") && svg.contains("scenario, plant"),
        "title"
    );
}

/// The traces of the first and last iteration: the documented header, one row per sample
/// (N + 1 = 4001 for 4 s at 1 ms), and figures recomputed from them equal those of summary.json.
/// max|e| must match exactly: the CSV holds each f64 in its shortest round-trip form. The RMS is
/// summed in the same order but through a different expression, so it may differ in the last
/// bits: 1e-14 relative.
#[test]
fn traces_hold_every_sample_and_agree_with_the_summary() {
    let (_tmp, out) = run_into(&[]);
    let s = summary(&out);
    let iters = s["iterations"].as_array().unwrap();
    for (file, it) in [("trace_k1.csv", &iters[0]), ("trace_kN.csv", &iters[19])] {
        let (header, rows) = read_csv(&out.join(file));
        assert_eq!(header, columns(2), "{file} header");
        assert_eq!(rows.len(), 4001, "{file} rows");
        assert!(rows.iter().all(|r| r.len() == columns(2).len()));
        for (i, r) in rows.iter().enumerate() {
            assert_eq!(r[0], i as f64 * 1e-3, "{file}: t of row {i}");
        }
        for j in 0..2 {
            let want = it["max_abs_error"][j].as_f64().unwrap();
            assert_eq!(max_abs(&rows, 5 + j), want, "{file}: max|e{}|", j + 1);
            let want = it["max_abs_torque"][j].as_f64().unwrap();
            assert_eq!(max_abs(&rows, 9 + j), want, "{file}: max|tau{}|", j + 1);
        }
        let sum: f64 = rows.iter().map(|r| r[5] * r[5] + r[6] * r[6]).sum();
        let rms = (sum / (2.0 * rows.len() as f64)).sqrt();
        let want = it["rms_error"].as_f64().unwrap();
        assert!(
            ((rms - want) / want).abs() < 1e-14,
            "{file}: RMS {rms} vs {want}"
        );
        // e = q_d − q, column by column, to rounding.
        for r in &rows {
            assert!((r[5] - (r[1] - r[3])).abs() <= 1e-15 * r[1].abs().max(1.0));
            assert!((r[6] - (r[2] - r[4])).abs() <= 1e-15 * r[2].abs().max(1.0));
        }
    }
}

/// `--trace-every K` adds the traces of k = K, 2K, ...; the one of the last iteration is the same
/// file as trace_kN.csv.
#[test]
fn trace_every_writes_the_asked_iterations() {
    let (_tmp, out) = run_into(&["--iterations", "6", "--trace-every", "3", "--no-plots"]);
    for k in 1..=6 {
        assert_eq!(
            out.join(format!("trace_k{k}.csv")).exists(),
            k == 1 || k % 3 == 0,
            "trace_k{k}.csv"
        );
    }
    let last = std::fs::read(out.join("trace_k6.csv")).unwrap();
    assert_eq!(last, std::fs::read(out.join("trace_kN.csv")).unwrap());
    let (_, rows) = read_csv(&out.join("trace_k3.csv"));
    assert_eq!(rows.len(), 4001);
}

#[test]
fn no_plots_skips_the_figures_but_not_the_rest() {
    let (_tmp, out) = run_into(&["--iterations", "2", "--no-plots"]);
    let names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(
        !names
            .iter()
            .any(|n| n.ends_with(".png") || n.ends_with(".svg")),
        "{names:?}"
    );
    for f in ["summary.json", "trace_k1.csv", "trace_kN.csv", "index.html"] {
        assert!(names.iter().any(|n| n == f), "{f} missing: {names:?}");
    }
    let page = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(page.contains("Plots were skipped"));
}

/// A diverged run still leaves its pictures: the last trace ends where the run stopped, so it has
/// fewer than N + 1 rows, and the figures are drawn from the finite samples.
#[test]
fn a_diverged_run_still_writes_its_traces_and_figures() {
    let (_tmp, out) = run_into(&["--kv", "3000"]);
    assert_eq!(summary(&out)["status"], "diverged");
    let (_, rows) = read_csv(&out.join("trace_kN.csv"));
    assert!(rows.len() > 1 && rows.len() < 4001, "{} rows", rows.len());
    for name in FIGURES {
        assert_eq!(png_size(&out.join(format!("{name}.png"))).0, 1000, "{name}");
    }
}

/// Debian's Chromium, headless, with the flags this machine's closed network needs.
fn chromium_dump_dom(page: &Path) -> (String, String) {
    chromium(page, &["--dump-dom"])
}

/// Chromium on `page` with `extra` flags (`--dump-dom`, `--screenshot=...`, `--window-size=...`);
/// returns stdout and stderr.
fn chromium(page: &Path, extra: &[&str]) -> (String, String) {
    chromium_at(&format!("file://{}", page.display()), extra)
}

/// As [`chromium`], at any URL (a page with a query, say).
fn chromium_at(url: &str, extra: &[&str]) -> (String, String) {
    let exe = ["/usr/bin/chromium", "/usr/bin/chromium-browser"]
        .into_iter()
        .find(|p| Path::new(p).exists())
        .expect("Chromium is needed for this test: apt-get install -y chromium (.ci/run does)");
    let profile = tempfile::tempdir().unwrap();
    let o = Command::new(exe)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--enable-logging=stderr",
            "--v=0",
            "--virtual-time-budget=5000",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .args(extra)
        .arg(url)
        .output()
        .expect("Chromium starts");
    assert!(o.status.success(), "Chromium failed: {}", stderr(&o));
    (stdout(&o), stderr(&o))
}

/// The console lines Chromium logged for the page (any level: Chromium logs them all as
/// `INFO:CONSOLE`, and the page itself logs nothing, so any line is an error or a warning).
fn console_lines(log: &str) -> Vec<&str> {
    log.lines().filter(|l| l.contains(":CONSOLE")).collect()
}

/// The report page loads in headless Chromium from the file system, every figure on it is found
/// and decoded (the page's own check, read back from the DOM), every link points to a file that
/// exists, and nothing is logged to the console. Deleting one figure must make the check say so,
/// which shows the check can fail.
#[test]
#[ignore = "system-dependent: opens the page in headless Chromium; .ci/run runs it"]
fn report_page_loads_in_chromium_with_every_figure() {
    let (_tmp, out) = run_into(&[]);
    let page = out.join("index.html").canonicalize().unwrap();
    let (dom, log) = chromium_dump_dom(&page);
    assert!(
        dom.contains(&format!("data-figures=\"{0}/{0}\"", FIGURES.len())),
        "figure check: {}",
        dom.lines()
            .find(|l| l.contains("figure-check"))
            .unwrap_or("absent")
    );
    assert!(console_lines(&log).is_empty(), "{:?}", console_lines(&log));
    assert!(dom.contains("<table>") && dom.contains("Per iteration"));
    for href in dom
        .split("href=\"")
        .skip(1)
        .filter_map(|s| s.split('"').next())
    {
        assert!(out.join(href).is_file(), "link to missing {href}");
    }

    std::fs::remove_file(out.join("torque.png")).unwrap();
    let (dom, _) = chromium_dump_dom(&page);
    let want = format!("data-figures=\"{}/{}\"", FIGURES.len() - 1, FIGURES.len());
    assert!(
        dom.contains(&want),
        "the check did not see the missing figure"
    );
    assert!(dom.contains("Figures not found: torque.png"));
}

/// The page as a person reads it, at a laptop's 1280 px and a narrow 800 px window: nothing
/// scrolls sideways (the page's scroll width is the window's), no two figures, cards or tables
/// overlap (the page's own check, read back from the DOM), the key figures come before the
/// figures and the convergence first among them, and a screenshot of each width is taken.
#[test]
#[ignore = "system-dependent: opens the page in headless Chromium; .ci/run runs it"]
fn report_page_layout_at_two_widths() {
    let (_tmp, out) = run_into(&["--iterations", "3", "--video"]);
    let page = out.join("index.html").canonicalize().unwrap();
    for width in [1280, 800] {
        let size = format!("--window-size={width},3000");
        let (dom, _) = chromium(&page, &[&size, "--dump-dom"]);
        let attr = |name: &str| {
            dom.split(&format!("{name}=\""))
                .nth(1)
                .and_then(|s| s.split('"').next())
                .unwrap_or_else(|| panic!("{width} px: no {name} on <body>"))
                .to_string()
        };
        let layout = attr("data-layout");
        let (scroll, window) = layout.split_once('/').unwrap();
        assert_eq!(
            scroll, window,
            "{width} px: the page scrolls sideways ({layout})"
        );
        assert!(
            window.parse::<u32>().unwrap() <= width,
            "{width} px: window {window}"
        );
        assert_eq!(attr("data-overlaps"), "0", "{width} px: overlapping boxes");
        let at = |needle: &str| {
            dom.find(needle)
                .unwrap_or_else(|| panic!("{needle} absent"))
        };
        assert!(at("class=\"cards\"") < at("convergence.png"));
        assert!(at("convergence.png") < at("fig5_e1_k1.png"));
        assert!(at("fig5_e1_k1.png") < at("fig1_q1_k1.png"));
        let shot = out.join(format!("layout_{width}.png"));
        chromium(&page, &[&size, &format!("--screenshot={}", shot.display())]);
        assert_eq!(png_size(&shot).0, width, "screenshot width");
    }
    // The checks can fail: a page with something too wide and a card over the figures.
    let html = std::fs::read_to_string(&page).unwrap();
    let broken = out.join("broken.html");
    std::fs::write(
        &broken,
        html.replacen(
            "<div class=\"cards\">",
            "<div style=\"width:3000px\">wide</div><div class=\"card\" style=\"position:\
             absolute;top:0;left:0;width:900px;height:3000px\">over</div><div class=\"cards\">",
            1,
        ),
    )
    .unwrap();
    let (dom, _) = chromium(&broken, &["--window-size=800,3000", "--dump-dom"]);
    let layout = dom
        .split("data-layout=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap();
    let (scroll, window) = layout.split_once('/').unwrap();
    assert!(
        scroll.parse::<u32>().unwrap() > window.parse::<u32>().unwrap(),
        "{layout}"
    );
    assert!(
        !dom.contains("data-overlaps=\"0\""),
        "the overlap went unnoticed"
    );
}

/// The value of attribute `name` of the dumped page's `<body>`, if set.
fn body_attr(dom: &str, name: &str) -> Option<String> {
    let body = dom.split("<body").nth(1)?.split('>').next()?;
    body.split(&format!(" {name}=\""))
        .nth(1)
        .and_then(|s| s.split('"').next())
        .map(str::to_string)
}

/// The arm's video plays in the report page in headless Chromium, for the paper's arm and for a
/// six-joint arm (the UR5e): opened as `index.html?check-video`, the page plays it (muted) and
/// records what Chromium reports. Chromium must find its duration to be the iteration's (T =
/// 4 s) within one frame (1/30 s), and play at least one second of it in real time, decoding
/// frames on the way (25-43 frames in the first second, measured). A damaged video must fail the
/// same check.
#[test]
#[ignore = "system-dependent: opens the page in headless Chromium; .ci/run runs it"]
fn report_page_video_plays_in_chromium() {
    let ur5e = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/scenarios/ur5e.json");
    let runs: [&[&str]; 2] = [
        &["--video", "--iterations", "2"],
        &[
            "--config",
            ur5e.to_str().unwrap(),
            "--video",
            "--iterations",
            "1",
        ],
    ];
    for args in runs {
        let (_tmp, out) = run_into(args);
        if !out.join("motion.webm").exists() {
            let page = std::fs::read_to_string(out.join("index.html")).unwrap();
            assert!(
                std::env::var_os("CI").is_none(),
                "{args:?}: no video: .ci/run installs EGL and ffmpeg"
            );
            assert!(
                page.contains("No video: "),
                "{args:?}: no video and no reason"
            );
            eprintln!("report_page_video_plays_in_chromium: NOT RUN: this machine made no video");
            return;
        }
        let page = out.join("index.html").canonicalize().unwrap();
        let url = format!("file://{}?check-video", page.display());
        let (dom, log) = chromium_at(&url, &["--window-size=1280,3000", "--dump-dom"]);
        let attr = |name: &str| body_attr(&dom, name);
        let number = |name: &str| -> f64 {
            attr(name)
                .and_then(|v| v.parse().ok())
                .unwrap_or_else(|| panic!("{args:?}: {name} = {:?}", attr(name)))
        };
        assert_eq!(
            attr("data-video-state").as_deref(),
            Some("played"),
            "{args:?}: error {:?}",
            attr("data-video-error")
        );
        assert_eq!(attr("data-video-error"), None);
        let duration = number("data-video-duration");
        assert!(
            (duration - 4.0).abs() <= 1.0 / 30.0,
            "{args:?}: duration {duration}"
        );
        let time = number("data-video-time");
        assert!(
            (1.0..duration).contains(&time),
            "{args:?}: currentTime {time}"
        );
        // Real playback: a second of video took at least 0.9 s of real time and decoded
        // frames (virtual time would advance currentTime without decoding).
        assert!(number("data-video-ms") >= 900.0, "{args:?}");
        assert!(number("data-video-frames") >= 20.0, "{args:?}");
        assert!(console_lines(&log).is_empty(), "{:?}", console_lines(&log));

        // A damaged video (its first 2000 bytes) does not pass.
        let bytes = std::fs::read(out.join("motion.webm")).unwrap();
        std::fs::write(out.join("motion.webm"), &bytes[..2000]).unwrap();
        let (dom, _) = chromium_at(&url, &["--dump-dom"]);
        let state = body_attr(&dom, "data-video-state");
        assert_ne!(
            state.as_deref(),
            Some("played"),
            "{args:?}: a damaged video played"
        );
        assert!(state.is_some(), "{args:?}: the check did not run");
    }
}

/// With stdout not a terminal (as here and in CI) nothing but the table goes out: no bar, no
/// control characters. Under a pseudo-terminal (`script`), a run longer than a second shows the
/// bar with the iteration count and the RMS error.
#[test]
fn progress_bar_only_on_a_terminal() {
    let dir = tempfile::tempdir().unwrap();
    let args = ["--iterations", "120", "--no-plots", "--out", "out"];
    let o = mj_ilc(dir.path(), &args);
    assert_eq!(o.status.code(), Some(0));
    let (out, err) = (stdout(&o), stderr(&o));
    assert!(
        !out.contains('\r') && !out.contains('\x1b'),
        "control characters on stdout"
    );
    assert!(err.is_empty(), "stderr: {err}");

    let cmd = format!("{} {}", env!("CARGO_BIN_EXE_mj_ilc"), args.join(" "));
    let o = Command::new("script")
        .args(["-q", "-e", "-c", &cmd, "/dev/null"])
        .current_dir(dir.path())
        .output()
        .expect("script (util-linux) starts");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let tty = stdout(&o);
    assert!(
        tty.contains("iteration") && tty.contains("/120") && tty.contains("RMS"),
        "no progress bar on a terminal: {}",
        tty.lines().last().unwrap_or("")
    );
}
