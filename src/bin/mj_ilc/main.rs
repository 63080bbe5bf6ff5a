//! `mj_ilc`: runs the paper's DOB-ILC (or any arm's) on MuJoCo and reports per iteration.
//!
//! Exit codes: 0 completed; 2 bad input (flags, scenario file, model, output folder); 3 a run
//! the command reports diverged or is diverging; 4 MuJoCo stopped the process, or `learn`'s safety gate refused a step; 5 `sweep merge`
//! found cases missing (the table is written without them); 1 any other failure (e.g. a write error, stdout that cannot be written). This binary only parses
//! arguments, calls the library and maps exit codes.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

// First: its printing macros are used by every module after it.
#[macro_use]
mod console;
mod bench;
mod bench_process;
mod bench_sweep;
mod chain;
mod conditions;
mod defaults;
mod excite;
mod failure;
mod flag_values;
mod identify;
mod init;
mod laws;
mod lifted;
mod log_dir;
mod progress;
#[cfg(feature = "render")]
mod render;
mod robustness;
mod run;
mod scenario_args;
mod schema;
mod sweep;
mod sweep_merge;
mod sweep_share;
mod trial;
mod trial_account;

pub use failure::Failure;
pub use scenario_args::{
    build_scenario, in_config, validated, with_flags, OutputArgs, ScenarioArgs,
};

/// Co-simulation of the disturbance-observer-based iterative learning controller of the paper on
/// a robot arm stepped by MuJoCo: the paper's two-link arm, or any serial arm given as MJCF.
/// Without arguments it runs the paper's scenario (section 4): 20 iterations of 4 s at 1 ms, and
/// writes results/summary.json.
#[derive(Debug, Parser)]
#[command(
    name = "mj_ilc",
    version,
    allow_negative_numbers = true,
    args_conflicts_with_subcommands = true
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,

    #[command(flatten)]
    run: run::RunArgs,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Runs the scenario on every plant of models/plants/ (the nominal arm and the arms that differ
    /// from the controller's model), with the scenario's disturbance and without it, in parallel;
    /// prints a table and writes robustness.json.
    #[command(allow_negative_numbers = true)]
    Robustness(robustness::RobustnessArgs),
    /// Runs every learning law and baseline on one scenario (100 iterations unless --iterations or
    /// --config sets them): feedback
    /// only, computed torque with the nominal G, law (17) as printed and with lead, Q-filter and
    /// forgetting, the inverse-model law, Arimoto's PD-type ILC; prints RMS errors at
    /// k = 1, 5, 10, 20, 100, 1000 and when each reaches 1e-4 and 1e-6 rad; writes compare.json
    /// and compare.png/.svg.
    #[command(allow_negative_numbers = true)]
    Compare(laws::CompareArgs),
    /// Finds by bisection the largest η for which law (17) stays bounded over the run (default
    /// 1000 iterations), for each lead; writes eta_limit.json.
    #[command(allow_negative_numbers = true)]
    EtaLimit(laws::EtaLimitArgs),
    /// Predicts before running: law (17)'s iteration map from the lifted system (the closed loop
    /// linearised along the reference in the nominal model), its spectral radius and induced
    /// 2-norm against η, the largest η for which each is below 1 and for which the linear map's
    /// run stays bounded, beside the measured η limits; writes lifted.json and lifted.png/.svg.
    #[command(allow_negative_numbers = true)]
    Lifted(lifted::LiftedArgs),
    /// Computes the constants of the paper's Theorem (β1, β2, C_m, g_m, l_g, l_m, l_d, V_m,
    /// l_u, ψ) from the controller's model and the scenario, and checks its four conditions for
    /// the scenario's gains, beside the constants the paper states.
    #[command(allow_negative_numbers = true)]
    Conditions(conditions::ConditionsArgs),
    /// Measures how fast a bare mj_step loop and the co-simulation run on the same model (and
    /// their ratio), the loop on the analytic plant, with the d̂ check, and how long writing a
    /// run's files takes; prints the medians.
    #[command(allow_negative_numbers = true)]
    Bench(bench::BenchArgs),
    /// Parameter sweeps: `plan` lists the cases of a sweep file, `run` runs them (all, or one
    /// array task's share) into one folder, `merge` joins them into one table and figure.
    Sweep(sweep::SweepArgs),
    /// Draws the arm moving along traces a run wrote (trace_k1.csv, trace_kN.csv): a WebM video
    /// of them side by side, each over a translucent ghost at the desired q_d, or a PNG still;
    /// rendered headless by MuJoCo from the MJCF given.
    #[cfg(feature = "render")]
    Render(render::RenderArgs),
    /// Prints an MJCF arm's chain as JSON (as MuJoCo compiled it), for `nominal.model`.
    Chain(chain::ChainArgs),
    /// Writes the scenario a published arm (MJCF or URDF) runs with, every value explicit: the
    /// start, travel, disturbance and η that `mj_ilc --model FILE` decides for it. `mj_ilc
    /// --config FILE` then gives the same run, to the bit.
    Init(init::InitArgs),
    /// Plays one trial as a robot would: law (16) with a given learned feed-forward on the
    /// scenario's plant (in-process or over a socket), its log written
    /// (docs/guide/on-the-robot.md).
    #[command(allow_negative_numbers = true)]
    Trial(trial::TrialArgs),
    /// One learning step from a trial's log: the next feed-forward, and its account beside it.
    #[command(allow_negative_numbers = true)]
    Learn(trial::LearnArgs),
    /// Identifies the nominal model from trial logs (identified.xml, identification.json)
    Identify(identify::IdentifyArgs),
    /// Designs an excitation for identify, written as a scenario that runs it
    #[command(allow_negative_numbers = true)]
    Excite(excite::ExciteArgs),
    /// Prints the JSON Schema (draft 2020-12) of a scenario file, for an editor to check them.
    ///
    /// The schema is generated from the types the reader parses into: every key, its type,
    /// default and description. Map it to the scenario files in the editor's settings (a
    /// "$schema" key in a scenario file is refused, like any unknown key). A summary.json's
    /// "scenario" member follows the same schema; the summary itself does not. Checks that
    /// depend on other values or on the plant (duration a whole multiple of dt, per-joint array
    /// lengths, the gains' signs, noise.seed given, ...) are the reader's alone: it can refuse a
    /// file the schema accepts, and then names the key.
    Schema(schema::SchemaArgs),
}

/// Starts the result set of `out` (see `report::ResultSet`): an output folder that cannot be used
/// is bad input.
pub fn result_set(out: &std::path::Path) -> Result<mj_ilc::report::ResultSet, Failure> {
    mj_ilc::report::ResultSet::create(out).map_err(Failure::input)
}

/// Puts a finished result set in its folder's place and says so.
pub fn commit(set: mj_ilc::report::ResultSet) -> Result<(), Failure> {
    let target = set.target().to_path_buf();
    let manifest = set.commit().map_err(Failure::output)?;
    outln!(
        "wrote {} files to {} (listed in its manifest.json)",
        manifest.files.len() + 1,
        target.display()
    );
    Ok(())
}

/// Most worker threads the studies use: a few per core. `RAYON_NUM_THREADS` beyond that (100 000
/// threads would take minutes to start) is capped.
const MAX_THREADS_PER_CORE: usize = 4;

/// Rayon's pool for the command: `RAYON_NUM_THREADS` (or one thread per core), at most
/// [`MAX_THREADS_PER_CORE`] per core; if threads cannot be started (`ulimit -u`), a pool of the
/// main thread alone, which then does all the work. (What renders runs on a thread of its own,
/// which the library joins: no worker of this pool holds EGL state at exit.)
pub fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool, Failure> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let wanted = threads.unwrap_or_else(|| {
        std::env::var("RAYON_NUM_THREADS")
            .ok()
            .and_then(|v| v.trim().parse::<usize>().ok())
            .filter(|&n| n > 0)
            .unwrap_or(cores)
    });
    let n = wanted.min(MAX_THREADS_PER_CORE * cores);
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .or_else(|_| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(1)
                .use_current_thread()
                .build()
        })
        .map_err(|e| Failure::output(format!("cannot start the worker threads: {e}")))
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // A command line checked and nothing run (the book's test checks every command it quotes).
    if std::env::var_os("MJ_ILC_PARSE_ONLY").is_some_and(|v| v == "1") {
        return ExitCode::SUCCESS;
    }
    let pool = match thread_pool(None) {
        Ok(pool) => pool,
        Err(f) => {
            errln!("error: {}", one_line(&f.message));
            return ExitCode::from(f.code);
        }
    };
    let result = pool.install(|| match &cli.command {
        None => run::run(&cli.run),
        Some(Command::Robustness(args)) => robustness::robustness(args),
        Some(Command::Compare(args)) => laws::compare(args),
        Some(Command::EtaLimit(args)) => laws::eta_limit(args),
        Some(Command::Lifted(args)) => lifted::lifted(args),
        Some(Command::Conditions(args)) => conditions::conditions(args),
        Some(Command::Bench(args)) => bench::bench(args),
        Some(Command::Chain(args)) => chain::chain(args),
        Some(Command::Init(args)) => init::init(args),
        Some(Command::Schema(args)) => schema::schema(args),
        Some(Command::Identify(args)) => identify::identify(args),
        Some(Command::Excite(args)) => excite::excite(args),
        Some(Command::Sweep(args)) => sweep::sweep(args),
        Some(Command::Trial(args)) => trial::trial(args),
        Some(Command::Learn(args)) => trial::learn(args),
        #[cfg(feature = "render")]
        Some(Command::Render(args)) => render::render(args),
    });
    // Output the reader closed (`| head`) is not an error; output that could not be written is,
    // reported once everything else is done (the files are written by then).
    let result = match (result, console::stdout_error()) {
        (Ok(()), Some(e)) => Err(Failure::output(format!("cannot write to stdout: {e}"))),
        (result, _) => result,
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            errln!("error: {}", one_line(&f.message));
            ExitCode::from(f.code)
        }
    }
}

/// Longest error printed, characters: a message that lists what it found (files, joints) is
/// cut there, whatever it found; ten problems of a model fit.
const MAX_ERROR_CHARS: usize = 3000;

/// `message` on one line of at most [`MAX_ERROR_CHARS`] characters.
fn one_line(message: &str) -> String {
    let flat = message.replace(['\n', '\r'], " ");
    match flat.char_indices().nth(MAX_ERROR_CHARS) {
        Some((at, _)) => format!(
            "{}… ({} characters in all)",
            &flat[..at],
            flat.chars().count()
        ),
        None => flat,
    }
}
