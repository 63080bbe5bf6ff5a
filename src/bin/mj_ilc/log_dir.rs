//! `--log-dir DIR`: every iteration's trial log (format 1, as `mj_ilc trial --log-out` writes
//! it), `DIR/trial_k<k>.csv`, written as the run goes (the loop reuses its trace).

use std::path::{Path, PathBuf};

use mj_ilc::experiment::{IterationStats, Trace};
use mj_ilc::report::trial_log::write_trial_log;
use mj_ilc::report::OutputError;
use mj_ilc::scenario::LearningOutput;

use crate::Failure;

/// Where the trial logs go, if anywhere, and the first write that failed.
pub struct TrialLogs {
    dir: Option<PathBuf>,
    output: LearningOutput,
    error: Option<OutputError>,
}

impl TrialLogs {
    /// Logs into `dir` (created if needed) of a controller of `output`; none without a folder.
    pub fn new(dir: Option<&Path>, output: LearningOutput) -> Result<Self, Failure> {
        if let Some(dir) = dir {
            std::fs::create_dir_all(dir).map_err(|e| {
                Failure::output(format!(
                    "{}: cannot create the folder of --log-dir: {e}",
                    dir.display()
                ))
            })?;
        }
        Ok(TrialLogs {
            dir: dir.map(Path::to_path_buf),
            output,
            error: None,
        })
    }

    /// Writes iteration `stats.k`'s log from `trace`; after a failed write, none more. A
    /// diverged iteration has no log (as `mj_ilc trial` writes none: its numbers are not finite).
    pub fn observe(&mut self, stats: &IterationStats, trace: &Trace) {
        let Some(dir) = &self.dir else {
            return;
        };
        if self.error.is_some() || stats.diverged {
            return;
        }
        let path = dir.join(format!("trial_k{}.csv", stats.k));
        if let Err(e) = write_trial_log(&path, trace, self.output) {
            self.error = Some(e);
        }
    }

    /// The first write that failed, as an output failure.
    pub fn finish(self) -> Result<(), Failure> {
        self.error.map_or(Ok(()), |e| Err(Failure::output(e)))
    }
}
