//! Property (issue 23: N1, N9, N10, N17, N18): a real two-case sweep folder with one thing
//! damaged is never taken for a good one, never crashes `sweep merge` or `sweep run`, and loses
//! nothing of the user's.
//!
//! The damage, drawn with a fixed seed: a field of `plan.json`, of a `case.json` or of a
//! `summary.json` set to a hostile value (0, 10⁹, 2⁶⁴−1, −1, `"NaN"`, a string, 1.5, `true`, a
//! list, an object, `null`), an extra key, the file truncated or removed, a FIFO, a link to
//! `/dev/zero` or a folder in its place; `cases` or a case folder replaced by a link, a file or a
//! FIFO; a foreign entry in `cases/`. Then:
//!
//! - damage to `plan.json` or to the folder's structure: both commands exit 2, in one short line;
//! - damage to a case's file: `merge` exits 2 naming that case's folder; `run` exits 0, running
//!   that case alone again; then `merge` exits 0;
//! - damage that leaves a valid file (a time set to another number ≥ 0; an extra key in
//!   `summary.json`, which is read for its figures only; another `sweep_file` string): both exit
//!   0 and nothing runs again;
//!
//! and always: no panic, stderr under 1000 bytes, and every entry the folder held (its name, kind
//! and bytes) still somewhere under it.

use crate::common;
use std::path::Path;

use rand::seq::SliceRandom as _;
use rand::{Rng as _, SeedableRng as _};
use serde_json::{json, Value};

use common::sweep_dir::{assert_clean, entries, finished_sweep, out, refused, sweep};
use common::{stderr, stdout};

/// The hostile values a field is set to.
fn hostile() -> Vec<Value> {
    vec![
        json!(0),
        json!(1_000_000_000u64),
        json!(u64::MAX),
        json!(-1),
        json!("NaN"),
        json!("x"),
        json!(1.5),
        json!(true),
        json!([]),
        json!({}),
        Value::Null,
    ]
}

const PLAN_KEYS: [&str; 6] = [
    "schema_version",
    "sweep_file",
    "sweep_sha256",
    "cases",
    "columns",
    "case_values",
];
const CASE_KEYS: [&str; 14] = [
    "schema_version",
    "sweep_sha256",
    "id",
    "values",
    "status",
    "exit_status",
    "error",
    "best_k",
    "best_rms_error",
    "final_rms_error",
    "max_growth",
    "iterations_run",
    "simulation_time_s",
    "wall_time_s",
];
/// The keys of `summary.json` that its case's record repeats.
const SUMMARY_KEYS: [&str; 7] = [
    "schema_version",
    "status",
    "best_k",
    "best_rms_error",
    "max_growth",
    "divergence",
    "iterations",
];

/// What a damage may be expected to do.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Expect {
    /// Both commands refuse the folder.
    Refused,
    /// Case `id` is not done: merge refuses it, run runs it again.
    Invalid(usize),
    /// Still a good folder.
    Valid,
    /// No plan: merge refuses the folder, run writes the plan again and finds every case done.
    NoPlan,
}

/// One damage: what it is, and a function that does it to a sweep folder.
struct Damage {
    what: String,
    expect: Expect,
    apply: Box<dyn Fn(&Path)>,
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The file `file` (relative to the sweep folder) with `key` set to `value`.
fn set_key(file: String, key: &'static str, value: Value, expect: Expect) -> Damage {
    Damage {
        what: format!("{file}: {key} = {value}"),
        expect,
        apply: Box::new(move |out| {
            let path = out.join(&file);
            let mut v = read_json(&path);
            v[key] = value.clone();
            std::fs::write(&path, serde_json::to_string_pretty(&v).unwrap()).unwrap();
        }),
    }
}

/// A damage of the whole file `file`: truncated at `cut`, removed, or replaced by a FIFO, a link
/// to `/dev/zero`, a folder, or a copy with an extra key; each expected to do `expect` but for
/// the removal and the extra key (`[removed, extra]`).
fn file_damages(
    file: &str,
    expect: Expect,
    cut: f64,
    [removed, extra]: [Expect; 2],
) -> Vec<Damage> {
    let f = file.to_string();
    let at = move |out: &Path| out.join(&f);
    let mut out: Vec<Damage> = Vec::new();
    let mut add = |what: &str, expect, apply: Box<dyn Fn(&Path)>| {
        out.push(Damage {
            what: format!("{file}: {what}"),
            expect,
            apply,
        })
    };
    let p = at.clone();
    add(
        "truncated",
        expect,
        Box::new(move |o| {
            let bytes = std::fs::read(p(o)).unwrap();
            // Before the closing brace (the file ends "}\n"), so never whole JSON.
            let keep = ((bytes.len() - 2) as f64 * cut) as usize;
            std::fs::write(p(o), &bytes[..keep]).unwrap();
        }),
    );
    let p = at.clone();
    add(
        "removed",
        removed,
        Box::new(move |o| std::fs::remove_file(p(o)).unwrap()),
    );
    let p = at.clone();
    add(
        "a FIFO",
        expect,
        Box::new(move |o| {
            std::fs::remove_file(p(o)).unwrap();
            rustix::fs::mkfifoat(rustix::fs::CWD, p(o), rustix::fs::Mode::RUSR).unwrap();
        }),
    );
    let p = at.clone();
    add(
        "a link to /dev/zero",
        expect,
        Box::new(move |o| {
            std::fs::remove_file(p(o)).unwrap();
            std::os::unix::fs::symlink("/dev/zero", p(o)).unwrap();
        }),
    );
    let p = at.clone();
    add(
        "a folder",
        expect,
        Box::new(move |o| {
            std::fs::remove_file(p(o)).unwrap();
            std::fs::create_dir(p(o)).unwrap();
        }),
    );
    let p = at;
    add(
        "an extra key",
        extra,
        Box::new(move |o| {
            let mut v = read_json(&p(o));
            v["extra"] = json!(1);
            std::fs::write(p(o), v.to_string()).unwrap();
        }),
    );
    out
}

/// The folder's structure damaged: `cases` or a case folder replaced, or a foreign entry added.
fn structure_damages() -> Vec<Damage> {
    let mut out: Vec<Damage> = Vec::new();
    let mut add = |what: &str, apply: Box<dyn Fn(&Path)>| {
        out.push(Damage {
            what: what.into(),
            expect: Expect::Refused,
            apply,
        })
    };
    add(
        "cases: a link to an empty folder",
        Box::new(|o| {
            std::fs::remove_dir_all(o.join("cases")).unwrap();
            std::fs::create_dir(o.join("../elsewhere")).unwrap();
            std::os::unix::fs::symlink("../elsewhere", o.join("cases")).unwrap();
        }),
    );
    add(
        "cases: a file",
        Box::new(|o| {
            std::fs::remove_dir_all(o.join("cases")).unwrap();
            std::fs::write(o.join("cases"), "x").unwrap();
        }),
    );
    add(
        "cases/0: a link to cases/1",
        Box::new(|o| {
            std::fs::remove_dir_all(o.join("cases/0")).unwrap();
            std::os::unix::fs::symlink("1", o.join("cases/0")).unwrap();
        }),
    );
    add(
        "cases/1: a FIFO",
        Box::new(|o| {
            std::fs::remove_dir_all(o.join("cases/1")).unwrap();
            rustix::fs::mkfifoat(rustix::fs::CWD, o.join("cases/1"), rustix::fs::Mode::RUSR)
                .unwrap();
        }),
    );
    for name in [".0.notes", "notes.txt", "007", "2", ".2.staging.1.x"] {
        add(
            &format!("cases/{name}: a foreign entry"),
            Box::new(move |o| {
                std::fs::create_dir(o.join("cases").join(name)).unwrap();
                std::fs::write(o.join("cases").join(name).join("mine"), "mine").unwrap();
            }),
        );
    }
    out
}

/// Every damage to draw from, each field value that would change nothing left out.
fn damages(rng: &mut rand_chacha::ChaCha8Rng, template: &Path) -> Vec<Damage> {
    let mut fields: Vec<Damage> = Vec::new();
    let plan = read_json(&template.join("plan.json"));
    for key in PLAN_KEYS {
        for v in hostile().into_iter().filter(|v| *v != plan[key]) {
            let expect = if key == "sweep_file" && v.is_string() {
                Expect::Valid
            } else {
                Expect::Refused
            };
            fields.push(set_key("plan.json".into(), key, v, expect));
        }
    }
    for id in 0..2 {
        let file = format!("cases/{id}/case.json");
        let record = read_json(&template.join(&file));
        for key in CASE_KEYS {
            for v in hostile().into_iter().filter(|v| *v != record[key]) {
                let time = key.ends_with("_time_s");
                let valid = time && v.as_f64().is_some_and(|t| t >= 0.0);
                let expect = if valid {
                    Expect::Valid
                } else {
                    Expect::Invalid(id)
                };
                fields.push(set_key(file.clone(), key, v, expect));
            }
        }
        let file = format!("cases/{id}/summary.json");
        let summary = read_json(&template.join(&file));
        for key in SUMMARY_KEYS {
            for v in hostile().into_iter().filter(|v| *v != summary[key]) {
                fields.push(set_key(file.clone(), key, v, Expect::Invalid(id)));
            }
        }
    }
    fields.shuffle(rng);
    fields.truncate(36);
    let id = rng.gen_range(0..2);
    let mut all = fields;
    let plan_cut = rng.gen_range(0.0..1.0);
    let plan_ends = [Expect::NoPlan, Expect::Refused];
    all.extend(file_damages(
        "plan.json",
        Expect::Refused,
        plan_cut,
        plan_ends,
    ));
    let invalid = Expect::Invalid(id);
    for (file, extra) in [("case.json", invalid), ("summary.json", Expect::Valid)] {
        let cut = rng.gen_range(0.0..1.0);
        let path = format!("cases/{id}/{file}");
        all.extend(file_damages(&path, invalid, cut, [invalid, extra]));
    }
    all.extend(structure_damages());
    all
}

/// Applies `damage` to a fresh finished sweep and checks both commands against its expectation.
fn check(damage: &Damage) {
    let dir = finished_sweep();
    let what = &damage.what;
    (damage.apply)(&out(&dir));
    let before = entries(&out(&dir));
    let o = sweep(dir.path(), &["merge", "out", "--no-plots"]);
    match damage.expect {
        Expect::Refused | Expect::NoPlan => refused(&o, &format!("merge, {what}"), &["out"]),
        Expect::Invalid(id) => {
            refused(&o, &format!("merge, {what}"), &[&format!("out/cases/{id}")]);
        }
        Expect::Valid => assert!(o.status.success(), "merge, {what}: {}", stderr(&o)),
    }
    let o = sweep(dir.path(), &["run", "s.json", "--out", "out"]);
    assert_clean(&stderr(&o), &format!("run, {what}"));
    match damage.expect {
        Expect::Refused => refused(&o, &format!("run, {what}"), &["out"]),
        Expect::Invalid(_) | Expect::Valid | Expect::NoPlan => {
            assert!(o.status.success(), "run, {what}: {}", stderr(&o));
            let ran = usize::from(matches!(damage.expect, Expect::Invalid(_)));
            let said = format!("{} already done, {ran} to run", 2 - ran);
            assert!(stdout(&o).contains(&said), "run, {what}: {}", stdout(&o));
            let o = sweep(dir.path(), &["merge", "out", "--no-plots"]);
            assert!(
                o.status.success(),
                "merge after run, {what}: {}",
                stderr(&o)
            );
        }
    }
    let after = entries(&out(&dir));
    let lost: Vec<_> = before
        .difference(&after)
        .map(|(name, kind, _)| (name, kind))
        .collect();
    assert!(lost.is_empty(), "{what}: lost {lost:?}");
}

#[test]
fn n1_n9_n10_n17_n18_damaged_sweep_folders_are_refused_or_repaired_and_nothing_is_lost() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(23);
    let template = finished_sweep();
    let all = damages(&mut rng, &out(&template));
    assert!(all.len() > 50, "{} damages", all.len());
    for damage in &all {
        check(damage);
    }
}
