//! `mj_ilc bench --sweep FILE`: a sweep's throughput on 1 and 2 threads, and what a case costs
//! beyond its run (measured and printed, never asserted in tests).

use std::path::Path;
use std::time::Instant;

use rayon::prelude::*;

use mj_ilc::report::sweep::SweepDir;
use mj_ilc::studies::sweep::{Models, Partition, Sweep};
use mj_ilc::study::{self, DhatCheck};

use crate::Failure;

/// The whole of `sweep run` into a fresh folder on a pool of `threads`: the sweep file read, the
/// models loaded, every case run and written. Returns the wall time, s.
fn timed_sweep(path: &Path, threads: usize) -> Result<f64, Failure> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Failure::output(format!("cannot start {threads} threads: {e}")))?;
    let out = tempfile::tempdir().map_err(Failure::output)?;
    pool.install(|| {
        let started = Instant::now();
        let sweep = Sweep::from_file(path).map_err(Failure::input)?;
        let dir = SweepDir::open(out.path(), &sweep).map_err(Failure::output)?;
        let cases: Vec<_> = sweep.owned(Partition::ALL).collect();
        let models = Models::load(cases.iter().copied());
        cases
            .par_iter()
            .try_for_each(|c| dir.run_case(c, &models, false).map(|_| ()))
            .map_err(Failure::output)?;
        Ok(started.elapsed().as_secs_f64())
    })
}

/// The cases' runs alone, one after another on this thread, with their models loaded: s.
fn runs_alone(sweep: &Sweep, models: &Models) -> Result<f64, Failure> {
    let started = Instant::now();
    for case in &sweep.cases {
        if let Ok(model) = models.get(&case.scenario) {
            // With the d̂ check `sweep run` makes (`studies::sweep::run_case`).
            study::run(&case.scenario, model, DhatCheck::default(), &mut |_, _| {})
                .map_err(Failure::input)?;
        }
    }
    Ok(started.elapsed().as_secs_f64())
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

pub fn bench_sweep(path: &Path, repeat: usize) -> Result<(), Failure> {
    let sweep = Sweep::from_file(path).map_err(Failure::input)?;
    let models = Models::load(&sweep.cases);
    let n = sweep.cases.len();
    let steps: usize = sweep
        .cases
        .iter()
        .map(|c| c.scenario.iterations * c.scenario.steps())
        .sum();
    let (mut one, mut two, mut alone) = (Vec::new(), Vec::new(), Vec::new());
    // Interleaved, so a change of the machine's load falls on all three alike.
    for _ in 0..repeat {
        one.push(timed_sweep(path, 1)?);
        alone.push(runs_alone(&sweep, &models)?);
        two.push(timed_sweep(path, 2)?);
    }
    let (one, two, alone) = (median(one), median(two), median(alone));
    outln!(
        "sweep {}: {n} cases, {steps} steps in all, median of {repeat}:",
        path.display()
    );
    outln!(
        "  1 thread                                   {one:>8.3} s  {:>7.3} cases/s",
        n as f64 / one
    );
    outln!(
        "  2 threads                                  {two:>8.3} s  {:>7.3} cases/s  \
         speed-up {:.3}×",
        n as f64 / two,
        one / two
    );
    let overhead = (one - alone) / n as f64;
    outln!(
        "  the cases' runs alone (models loaded)      {alone:>8.3} s  per-case overhead \
         {:.2} ms = {:.2} % of a case (sweep file, model loads, folders, summary.json, case.json)",
        overhead * 1e3,
        100.0 * overhead / (alone / n as f64)
    );
    Ok(())
}
