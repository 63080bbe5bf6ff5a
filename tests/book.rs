//! The commands the README and the book (`docs/`) quote are the tool's real commands.
//!
//! Every line of a ```sh block that runs `mj_ilc` (or `cargo run --release --bin mj_ilc -- …`,
//! taken as the same binary) is collected, and so is every concrete `mj_ilc …` quoted inline. The
//! fast tier checks that each names a subcommand and flags the binary accepts (the binary stops
//! after parsing its flags with `MJ_ILC_PARSE_ONLY=1`: see `parses`). The long tier runs every
//! ```sh block of each file in order, in one folder holding the repository's `models/`, and
//! requires each command to exit 0 (or 3, a diverged run a study reports). The README's install and test commands are `.ci/run`'s own steps; the
//! cluster scripts (```bash blocks) are run by `tests/sweeping/sweep_engines.rs`.

use std::path::{Path, PathBuf};
use std::process::Command;

/// A quoted command: where it is, and its words after `mj_ilc`.
#[derive(Debug)]
struct Quoted {
    file: PathBuf,
    line: usize,
    text: String,
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// README.md and every Markdown file under docs/, sorted.
fn markdown_files() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "md") {
                out.push(p);
            }
        }
    }
    let mut files = vec![root().join("README.md")];
    walk(&root().join("docs"), &mut files);
    files.sort();
    files
}

/// The `mj_ilc` commands of the ```sh blocks of `file`, in order, with comments removed and
/// `cargo run --release --bin mj_ilc --` written as `mj_ilc`.
fn quoted_commands(file: &Path) -> Vec<Quoted> {
    let text = std::fs::read_to_string(file).unwrap();
    let mut out = Vec::new();
    let mut in_sh = false;
    let mut in_block = false;
    for (i, line) in text.lines().enumerate() {
        let trimmed = line.trim_start();
        if let Some(lang) = trimmed.strip_prefix("```") {
            if in_block {
                in_block = false;
                in_sh = false;
            } else {
                in_block = true;
                in_sh = matches!(lang.trim(), "sh" | "shell" | "console");
            }
            continue;
        }
        if !in_sh {
            continue;
        }
        let command = trimmed.trim_start_matches("$ ");
        // A comment starts at " #" (none of the commands quotes a '#').
        let command = command.split(" #").next().unwrap().trim();
        let command = match command.strip_prefix("cargo run --release --bin mj_ilc") {
            Some(rest) => format!("mj_ilc{}", rest.trim_start().trim_start_matches("--")),
            None => command.to_string(),
        };
        if command == "mj_ilc" || command.starts_with("mj_ilc ") {
            out.push(Quoted {
                file: file.to_path_buf(),
                line: i + 1,
                text: command.split_whitespace().collect::<Vec<_>>().join(" "),
            });
        }
    }
    out
}

fn all_quoted() -> Vec<Quoted> {
    markdown_files()
        .iter()
        .flat_map(|f| quoted_commands(f))
        .collect()
}

/// The `mj_ilc …` commands quoted inline (in `backticks`) in `file`, except synopses: those with
/// a placeholder (an upper-case word such as `LAW` or `FILE`, `[optional]`, `<name>`, `a|b`,
/// `{a,b}`, `...`, a shell variable).
fn inline_commands(file: &Path) -> Vec<Quoted> {
    let text = std::fs::read_to_string(file).unwrap();
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        for (k, span) in line.split('`').enumerate() {
            // Odd pieces are inside backticks.
            if k % 2 == 0 || !span.starts_with("mj_ilc ") {
                continue;
            }
            let placeholder = span.contains(['[', '<', '|', '{', '$', '"'])
                || span.contains("...")
                || span.contains('…')
                || span.split_whitespace().any(|w| {
                    w.chars().any(|c| c.is_ascii_uppercase())
                        && w.chars()
                            .all(|c| c.is_ascii_uppercase() || c == '.' || c == ',')
                });
            if !placeholder {
                out.push(Quoted {
                    file: file.to_path_buf(),
                    line: i + 1,
                    text: span.split_whitespace().collect::<Vec<_>>().join(" "),
                });
            }
        }
    }
    out
}

/// The words of `text` after `mj_ilc`, with shell globs expanded against the repository (the
/// commands quote no quotes or variables; a test below checks that).
fn words(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    for w in text.split_whitespace().skip(1) {
        if w.contains('*') {
            let (dir, pattern) = w.rsplit_once('/').unwrap_or((".", w));
            let (prefix, suffix) = pattern.split_once('*').unwrap();
            let mut hits: Vec<String> = std::fs::read_dir(root().join(dir))
                .unwrap()
                .flatten()
                .map(|e| e.file_name().to_string_lossy().to_string())
                .filter(|n| n.starts_with(prefix) && n.ends_with(suffix))
                .map(|n| format!("{dir}/{n}"))
                .collect();
            hits.sort();
            assert!(!hits.is_empty(), "{w} matches nothing");
            out.extend(hits);
        } else {
            out.push(w.to_string());
        }
    }
    out
}

/// Whether the binary's parser accepts `args`: `MJ_ILC_PARSE_ONLY=1` makes it stop after parsing
/// the flags (exit 0), before reading any file.
fn parses(args: &[String]) -> Result<(), String> {
    let o = Command::new(env!("CARGO_BIN_EXE_mj_ilc"))
        .args(args)
        .env("MJ_ILC_PARSE_ONLY", "1")
        .current_dir(root())
        .output()
        .unwrap();
    if o.status.success() {
        Ok(())
    } else {
        Err(String::from_utf8_lossy(&o.stderr).to_string())
    }
}

#[test]
fn the_book_quotes_commands() {
    let quoted = all_quoted();
    assert!(quoted.len() >= 10, "found only {quoted:?}");
    for q in &quoted {
        assert!(
            !q.text
                .contains(['"', '\'', '$', '`', '|', ';', '&', '<', '>']),
            "{}:{}: a quoted command this test cannot run word by word: {}",
            q.file.display(),
            q.line,
            q.text
        );
    }
}

/// Every command of a ```sh block, and every concrete command quoted inline (the findings'
/// commands among them: running them all takes hours, so they are checked, not run).
#[test]
fn every_quoted_command_is_one_the_binary_accepts() {
    let mut bad = Vec::new();
    let inline: Vec<Quoted> = markdown_files()
        .iter()
        .flat_map(|f| inline_commands(f))
        .collect();
    assert!(inline.len() >= 20, "found only {inline:?}");
    let place = |q: &Quoted, e: &str| format!("{}:{}: {}\n  {e}", q.file.display(), q.line, q.text);
    for q in all_quoted() {
        if let Err(e) = parses(&words(&q.text)) {
            bad.push(place(&q, &e));
        }
    }
    // Inline, `mj_ilc sweep` or `mj_ilc compare --config` names a subcommand or a flag: missing
    // arguments are fine there, a name the binary does not know is not.
    let unknown = [
        "unexpected argument",
        "unrecognized subcommand",
        "invalid value",
        "cannot be used with",
    ];
    for q in inline {
        if let Err(e) = parses(&words(&q.text)) {
            if unknown.iter().any(|u| e.contains(u)) {
                bad.push(place(&q, &e));
            }
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// Runs `commands` of one file in order, in a fresh folder holding `models/`; the failures.
fn run_in_order(commands: Vec<Quoted>) -> Vec<String> {
    let mut failed = Vec::new();
    let dir = tempfile::tempdir().unwrap();
    std::os::unix::fs::symlink(root().join("models"), dir.path().join("models")).unwrap();
    for q in commands {
        let started = std::time::Instant::now();
        let o = Command::new(env!("CARGO_BIN_EXE_mj_ilc"))
            .args(words(&q.text))
            .current_dir(dir.path())
            .output()
            .unwrap();
        eprintln!(
            "{}:{}: {} -> {:?} in {:.1} s",
            q.file.display(),
            q.line,
            q.text,
            o.status.code(),
            started.elapsed().as_secs_f64()
        );
        // 3 is a study's result (a law or a plant that diverged: `compare` on the UR5e's
        // payload plant reports the inverse-model and norm-optimal laws), not a fault.
        if !matches!(o.status.code(), Some(0 | 3)) {
            failed.push(format!(
                "{}:{}: {}: {:?}\n{}",
                q.file.display(),
                q.line,
                q.text,
                o.status.code(),
                String::from_utf8_lossy(&o.stderr)
            ));
        }
    }
    failed
}

/// The long tier: every quoted ```sh command, run in order per file.
#[test]
#[ignore = "long: runs every command the book's ```sh blocks quote (minutes); .ci/run runs it"]
fn every_quoted_command_runs() {
    let failed: Vec<String> = markdown_files()
        .into_iter()
        .flat_map(|f| run_in_order(quoted_commands(&f)))
        .collect();
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}

/// The reproduction of the findings: every concrete command `docs/findings.md` quotes inline
/// (those that parse: `mj_ilc render` alone names the subcommand), in order. `MJ_ILC_BOOK_ONLY=TEXT` keeps the commands containing TEXT.
#[test]
#[ignore = "hours: reproduces every finding; .ci/run skips it (docs/developer/ci.md)"]
fn every_finding_command_runs() {
    let only = std::env::var("MJ_ILC_BOOK_ONLY").ok();
    let commands: Vec<Quoted> = inline_commands(&root().join("docs/findings.md"))
        .into_iter()
        .filter(|q| only.as_deref().is_none_or(|o| q.text.contains(o)))
        // `mj_ilc render` alone names the subcommand; a command is what parses.
        .filter(|q| parses(&words(&q.text)).is_ok())
        .collect();
    assert!(!commands.is_empty(), "no command matches {only:?}");
    let failed = run_in_order(commands);
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}
