//! `mj_ilc bench --sweep FILE`: a sweep's throughput on 1 and 2 threads, and what a case costs
//! beyond its run (measured and printed, never asserted in tests).

use std::path::Path;
use std::time::Instant;

use rayon::prelude::*;

use mj_ilc::sweep::{Models, Partition, Sweep, SweepDir};

use crate::Failure;

/// The whole of `sweep run` into a fresh folder on a pool of `threads`: the sweep file read, the
/// models loaded, every case run and written. Returns the wall time and the time the cases spent
/// in their runs (the loop and the d̂ check, as each case records it), s.
fn timed_sweep(path: &Path, threads: usize) -> Result<[f64; 2], Failure> {
    let pool = crate::thread_pool(Some(threads))?;
    let out = tempfile::tempdir().map_err(Failure::output)?;
    let timed = pool.install(|| {
        let started = Instant::now();
        let sweep = Sweep::from_file(path).map_err(Failure::input)?;
        let dir = SweepDir::open(out.path(), &sweep).map_err(Failure::output)?;
        let cases: Vec<_> = sweep.owned(Partition::ALL).collect();
        let models = Models::load(cases.iter().copied());
        let records = cases
            .par_iter()
            .map(|c| dir.run_case(c, &models, false))
            .collect::<Result<Vec<_>, _>>()
            .map_err(Failure::output)?;
        let wall = started.elapsed().as_secs_f64();
        Ok([wall, records.iter().map(|r| r.simulation_time_s).sum()])
    });
    timed
}

/// The fastest and the median of `v`.
fn fastest_and_median(mut v: Vec<[f64; 2]>) -> ([f64; 2], f64) {
    v.sort_by(|a, b| a[0].total_cmp(&b[0]));
    (v[0], v[v.len() / 2][0])
}

pub fn bench_sweep(path: &Path, repeat: usize) -> Result<(), Failure> {
    let sweep = Sweep::from_file(path).map_err(Failure::input)?;
    let n = sweep.cases.len();
    let steps: usize = sweep
        .cases
        .iter()
        .map(|c| c.scenario.iterations * c.scenario.steps())
        .sum();
    let (mut one, mut two) = (Vec::new(), Vec::new());
    // Interleaved, so a change of the machine's load falls on both alike.
    for _ in 0..repeat {
        one.push(timed_sweep(path, 1)?);
        two.push(timed_sweep(path, 2)?);
    }
    let ([one, runs], one_median) = fastest_and_median(one);
    let ([two, _], two_median) = fastest_and_median(two);
    outln!(
        "sweep {}: {n} cases, {steps} steps in all; fastest of {repeat} (median):",
        path.display()
    );
    outln!(
        "  1 thread   {one:>8.3} s ({one_median:.3} s)  {:>7.3} cases/s",
        n as f64 / one
    );
    outln!(
        "  2 threads  {two:>8.3} s ({two_median:.3} s)  {:>7.3} cases/s  speed-up {:.3}× \
         ({:.3}× from the medians)",
        n as f64 / two,
        one / two,
        one_median / two_median
    );
    // Everything of the 1-thread sweep that is not a case's run: reading the sweep file and
    // building its cases, loading the models, the folders, summary.json and case.json.
    let overhead = (one - runs) / n as f64;
    outln!(
        "  per-case overhead on 1 thread: {:.2} ms = {:.2} % of a case's run ({:.3} s of \
         {one:.3} s is the cases' runs; the rest is the sweep file, model loads, folders, \
         summary.json and case.json)",
        overhead * 1e3,
        100.0 * overhead / (runs / n as f64),
        runs
    );
    Ok(())
}
