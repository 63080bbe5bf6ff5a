//! Which share of a sweep this task runs: `--index`/`--count`, else the array engine's
//! environment (Slurm's `SLURM_ARRAY_TASK_*`, Kubernetes' `JOB_COMPLETION_INDEX`), else every case.

use mj_ilc::sweep::Partition;

use crate::sweep::RunArgs;
use crate::Failure;

/// An environment variable as a whole number; `None` if unset, an error naming it if not one
/// (not UTF-8 text included: it is set, so it is not taken for unset).
fn env_number(name: &str) -> Result<Option<usize>, Failure> {
    match std::env::var(name) {
        Err(std::env::VarError::NotPresent) => Ok(None),
        Err(std::env::VarError::NotUnicode(v)) => Err(Failure::input(format!(
            "environment variable {name} = {}: not UTF-8 text; expected a whole number >= 0",
            shown(&v.to_string_lossy())
        ))),
        Ok(v) => v.trim().parse().map(Some).map_err(|_| {
            Failure::input(format!(
                "environment variable {name} = {}: expected a whole number >= 0",
                shown(&v)
            ))
        }),
    }
}

/// A variable's value for a message: quoted, and cut after 40 characters.
fn shown(v: &str) -> String {
    match v.char_indices().nth(40) {
        Some((at, _)) => format!("{:?}…", &v[..at]),
        None => format!("{v:?}"),
    }
}

/// The task's share: the flags, else the array engine's environment, else every case.
pub fn partition(args: &RunArgs) -> Result<Partition, Failure> {
    let slurm_index = match env_number("SLURM_ARRAY_TASK_ID")? {
        Some(id) => {
            let min = env_number("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
            Some(id.checked_sub(min).ok_or_else(|| {
                Failure::input(format!(
                    "SLURM_ARRAY_TASK_ID = {id} is below SLURM_ARRAY_TASK_MIN = {min}"
                ))
            })?)
        }
        None => None,
    };
    // Each with where it came from, for the message if it is out of range.
    let index = match args.index {
        Some(i) => Some((i, "--index".to_string())),
        None => match slurm_index {
            Some(i) => Some((i, "SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN".to_string())),
            None => env_number("JOB_COMPLETION_INDEX")?.map(|i| (i, "JOB_COMPLETION_INDEX".into())),
        },
    };
    let count = match args.count {
        Some(n) => Some((n, "--count")),
        None => env_number("SLURM_ARRAY_TASK_COUNT")?.map(|n| (n, "SLURM_ARRAY_TASK_COUNT")),
    };
    match (index, count) {
        (None, None) => Ok(Partition::ALL),
        (Some(_), None) => Err(Failure::input(
            "--index without --count: give the number of tasks (--count N; Slurm sets \
             SLURM_ARRAY_TASK_COUNT, Kubernetes does not)",
        )),
        (None, Some(_)) => Err(Failure::input(
            "--count without --index: give this task's index (--index I, or run it as a Slurm \
             array task or Kubernetes indexed job)",
        )),
        (Some((i, from_i)), Some((n, from_n))) => Partition::new(i, n).map_err(|_| {
            Failure::input(format!(
                "{from_i} = {i}, {from_n} = {n}: expected a count >= 1 and an index from 0 to \
                 count − 1"
            ))
        }),
    }
}

/// Ids as ranges: `0-3, 7, 9-10`.
pub fn ranges(ids: &[usize]) -> String {
    let mut out: Vec<String> = Vec::new();
    let mut i = 0;
    while i < ids.len() {
        let mut j = i;
        while j + 1 < ids.len() && ids[j + 1] == ids[j] + 1 {
            j += 1;
        }
        out.push(if i == j {
            ids[i].to_string()
        } else {
            format!("{}-{}", ids[i], ids[j])
        });
        i = j + 1;
    }
    out.join(", ")
}
