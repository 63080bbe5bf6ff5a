//! The loop on a robot, one trial and one learning step at a time through files: alternating
//! `trial::play` and `trial::learn`, each trial's log and each feed-forward written and read back,
//! gives the in-process run trial by trial, to the bit. Bad logs are refused naming the file and
//! the line.

use std::path::Path;

use mj_ilc::report::trial_log::{
    read_feedforward, read_trial_log, write_feedforward, write_trial_log,
};
use mj_ilc::scenario::{Law, Scenario, ValidScenario};
use mj_ilc::studies::{checked_run, trial};

use super::common::{mj_ilc, stderr};

/// `trials` alternating trials and steps through files in `dir`, on the scenario's plant; each
/// trial's figures.
fn through_files(
    s: &ValidScenario,
    dir: &Path,
    trials: usize,
) -> Vec<mj_ilc::experiment::IterationStats> {
    through_files_on(s, s.load_plant().unwrap().as_ref(), dir, trials)
}

/// The same on the plant `arm`. What the law carries goes through a JSON file as `learn`
/// writes it in its account (serde_json, shortest round-trip numbers).
fn through_files_on(
    s: &ValidScenario,
    arm: &dyn mj_ilc::plant::PlantFactory,
    dir: &Path,
    trials: usize,
) -> Vec<mj_ilc::experiment::IterationStats> {
    let (n, samples, output) = (arm.info().dof(), s.steps() + 1, s.learning.output);
    let mut previous: Option<(std::path::PathBuf, Option<serde_json::Value>)> = None;
    let mut out = Vec::new();
    for k in 1..=trials {
        let dhat = previous
            .as_ref()
            .map(|(p, _)| read_feedforward(p, n, s.dt, samples, output).unwrap());
        let played = trial::play(s, arm, dhat.as_ref().map(|d| (d, "d̂"))).unwrap();
        let log = dir.join(format!("trial_{k}.csv"));
        write_trial_log(&log, &played.trace, output).unwrap();
        let read = read_trial_log(&log, n, s.dt, samples, output).unwrap();
        let carried = previous.as_ref().and_then(|(_, c)| c.as_ref());
        let step = trial::learn(
            s,
            arm.info(),
            &read.q,
            &read.qd,
            dhat.as_ref().map(|dhat| trial::Previous {
                dhat,
                label: "d̂",
                carried,
            }),
        )
        .unwrap();
        // The step saw the trial the controller played.
        assert_eq!(
            step.trial.rms_error.to_bits(),
            played.stats.rms_error.to_bits(),
            "k = {k}"
        );
        let next = dir.join(format!("dhat_{}.csv", k + 1));
        write_feedforward(&next, s.dt, &step.dhat, output).unwrap();
        let carried = step.carried.map(|c| {
            let file = dir.join(format!("carried_{}.json", k + 1));
            std::fs::write(&file, serde_json::to_string(&c).unwrap()).unwrap();
            serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap()
        });
        previous = Some((next, carried));
        out.push(played.stats);
    }
    out
}

fn in_process(s: &ValidScenario, iterations: usize) -> Vec<mj_ilc::experiment::IterationStats> {
    in_process_on(s, s.load_plant().unwrap().as_ref(), iterations)
}

fn in_process_on(
    s: &ValidScenario,
    arm: &dyn mj_ilc::plant::PlantFactory,
    iterations: usize,
) -> Vec<mj_ilc::experiment::IterationStats> {
    let s = s.with(|s| s.iterations = iterations).unwrap();
    checked_run::run_outcome(&s, arm, &mut |_, _| {})
        .unwrap()
        .iterations
}

/// The trial's figures and the run's, k for k, with k itself set aside (every trial is a k = 1).
fn same(trials: &[mj_ilc::experiment::IterationStats], run: &[mj_ilc::experiment::IterationStats]) {
    assert_eq!(trials.len(), run.len());
    for (a, b) in trials.iter().zip(run) {
        let mut a = a.clone();
        a.k = b.k;
        assert_eq!(&a, b, "trial {} differs from iteration {}", b.k, b.k);
    }
}

#[test]
fn twenty_trials_through_files_are_the_in_process_run_for_law_17_with_lead_and_q_filter() {
    let dir = tempfile::tempdir().unwrap();
    let mut s = Scenario::default();
    s.learning.lead_samples = 1;
    s.learning.qfilter_hz = Some(20.0);
    let s = s.validate().unwrap();
    let trials = through_files(&s, dir.path(), 20);
    same(&trials, &in_process(&s, 20));
    // And it learns: k = 20 well below k = 1.
    assert!(trials[19].rms_error < 0.2 * trials[0].rms_error);
}

#[test]
fn twenty_trials_through_files_are_the_in_process_run_for_the_inverse_model_law() {
    let dir = tempfile::tempdir().unwrap();
    let mut s = Scenario::default();
    s.learning.law = Law::InverseModel { gamma: 1.0 };
    let s = s.validate().unwrap();
    same(&through_files(&s, dir.path(), 20), &in_process(&s, 20));
}

/// The norm-optimal law on `distributed` (uniform rods the point-mass model misjudges), where it
/// measures after k = 3 that the plant departs from its model at high frequency and switches to
/// its robust weight (tests/learning/norm_optimal.rs): 20 trials through files, what the law
/// carries (its last run, the weight in force, the switch) kept in JSON between the steps, are
/// the in-process run to the bit.
#[test]
fn twenty_trials_through_files_are_the_in_process_run_for_the_norm_optimal_law() {
    let dir = tempfile::tempdir().unwrap();
    let mut s = Scenario::default();
    s.learning.law = Law::NormOptimal(mj_ilc::scenario::NormOptimalSpec::default());
    let s = s.validate().unwrap();
    let arm = mj_ilc::plant::PlantVariant::find("distributed")
        .unwrap()
        .load(s.dt)
        .unwrap();
    let trials = through_files_on(&s, &arm, dir.path(), 20);
    same(&trials, &in_process_on(&s, &arm, 20));
}

/// `learn` on the paper's scenario, 3 ms long, with the log `text` in `dir`.
fn learn_from(dir: &Path, text: &str) -> std::process::Output {
    std::fs::write(dir.join("log.csv"), text).unwrap();
    let args = [
        "learn",
        "--duration",
        "0.003",
        "--log",
        "log.csv",
        "--out",
        "d.csv",
    ];
    mj_ilc(dir, &args)
}

/// `learn` with the log `text`: exit 2 naming `words`, nothing written.
fn refused(text: &str, words: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let o = learn_from(dir.path(), text);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    for w in words {
        assert!(err.contains(w), "{w:?} not in {err}");
    }
    assert!(!dir.path().join("d.csv").exists() && !dir.path().join("d.json").exists());
}

#[test]
fn bad_logs_are_refused_naming_the_file_and_the_line() {
    let h = "t,q1,q2,dq1,dq2,tau1,tau2\n";
    let row = |t: &str| format!("{t},0,0,0,0,1,1\n");
    let good: String = ["0", "0.001", "0.002", "0.003"]
        .iter()
        .map(|t| row(t))
        .collect();
    // The good log is accepted (so each refusal below is the fault it names).
    let dir = tempfile::tempdir().unwrap();
    let o = learn_from(dir.path(), &format!("{h}{good}"));
    assert!(o.status.success(), "{}", stderr(&o));
    refused(
        &format!("t,q1,dq1,tau1\n{}", "0,0,0,1\n".repeat(4)),
        &["log.csv:1:", "for the scenario's 2 joints"],
    );
    refused(
        &format!("{h}{}", &good[..good.len() - row("0.003").len()]),
        &["log.csv:4:", "3 samples end here; the scenario has 4"],
    );
    refused(
        &format!("{h}{}{}", row("0"), row("0.0015")),
        &["log.csv:3:", "t = 0.0015 s; sample 1 is at 0.001 s"],
    );
    refused(
        &format!("{h}{}0.001,NaN,0,0,0,1,1\n", row("0")),
        &["log.csv:3:", "field 2 is not a finite number"],
    );
    refused(
        &format!("time,a,b\n{good}"),
        &["log.csv:1:", "expected \"t,q1,q2,dq1,dq2,tau1,tau2\""],
    );
    refused(
        &format!("# another tool's log\n{h}{good}"),
        &["log.csv:1:", "# mj_ilc trial log, format 1"],
    );
    refused(
        &format!("{h}{}0.001,0,0\n", row("0")),
        &["log.csv:3:", "3 fields; the header has 7"],
    );
}

/// Three trials and learning steps through the command line with the flags `short`, then the
/// main job: the same RMS error trial by trial, as printed; the last account names `law`.
fn command_line_loop(short: &[&str], law: &str) {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let run = |args: &[&str]| {
        let mut all = args.to_vec();
        all.extend_from_slice(short);
        let o = mj_ilc(d, &all);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        super::common::stdout(&o)
    };
    let mut rms = Vec::new();
    for k in 1..=3 {
        let (log, dhat, next) = (
            format!("t{k}.csv"),
            format!("d{k}.csv"),
            format!("d{}.csv", k + 1),
        );
        let mut trial = vec!["trial", "--log-out", &log];
        if k > 1 {
            trial.extend_from_slice(&["--dhat", &dhat]);
        }
        let said = run(&trial);
        rms.push(
            said.split_whitespace()
                .nth(3)
                .unwrap()
                .trim_end_matches(';')
                .to_string(),
        );
        let mut learn = vec!["learn", "--log", &log, "--out", &next];
        if k > 1 {
            learn.extend_from_slice(&["--previous", &dhat]);
        }
        run(&learn);
    }
    let account: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("d4.json")).unwrap()).unwrap();
    assert_eq!(account["law"], law);
    run(&["--iterations", "3", "--no-plots", "--out", "main"]);
    let summary = super::common::summary(&d.join("main"));
    for (k, said) in rms.iter().enumerate() {
        let e = summary["iterations"][k]["rms_error"].as_f64().unwrap();
        assert_eq!(said, &format!("{e:.5e}"), "trial {}", k + 1);
    }
}

#[test]
fn the_command_line_loop_of_trial_and_learn_is_the_main_job() {
    command_line_loop(&["--duration", "1", "--lead-samples", "1"], "paper");
}

/// The norm-optimal law carries its last run from step to step in the account beside each
/// feed-forward, which the next `learn` reads: the loop is the main job through the command line
/// too (its printed errors fall by two orders a trial, so a step that lost what it carried would
/// show).
#[test]
fn the_command_line_loop_carries_the_norm_optimal_laws_state_in_the_account() {
    command_line_loop(
        &["--duration", "1", "--law", "norm_optimal"],
        "norm_optimal",
    );
}

#[test]
fn the_predicted_next_trial_is_the_trial_flown_to_within_one_percent() {
    // The paper's scenario: each step's prediction (first order along the trial, in the nominal
    // model) against the trial then flown on MuJoCo. Seen: 0.05 % on the RMS error and 0.03 % on
    // the peak torque; 1 % leaves room for a model that is not the plant's, and a wrong sign or
    // a P of the wrong samples misses by the whole step (15 % of the error here).
    let s = ValidScenario::default();
    let arm = s.load_plant().unwrap();
    let mut dhat: Option<nalgebra::DMatrix<f64>> = None;
    let mut predicted: Option<mj_ilc::analysis::lifted::NextTrial> = None;
    for k in 1..=4 {
        let played = trial::play(&s, arm.as_ref(), dhat.as_ref().map(|d| (d, "d̂"))).unwrap();
        if let Some(p) = &predicted {
            let rel = |a: f64, b: f64| (a / b - 1.0).abs();
            assert!(
                rel(p.rms_error, played.stats.rms_error) < 0.01,
                "k = {k}: {p:?} vs {:?}",
                played.stats
            );
            for j in 0..2 {
                assert!(
                    rel(p.max_abs_torque[j], played.stats.max_abs_torque[j]) < 0.01,
                    "k = {k} joint {}",
                    j + 1
                );
            }
        }
        let (q, qd) = (played.trace.q.to_matrix(), played.trace.qd.to_matrix());
        let previous = dhat.as_ref().map(|dhat| trial::Previous {
            dhat,
            label: "d̂",
            carried: None,
        });
        let step = trial::learn(&s, arm.info(), &q, &qd, previous).unwrap();
        assert!(
            step.gate.passes(),
            "the paper's steps pass the gate: {:?}",
            step.gate
        );
        predicted = step.predicted.trial().cloned();
        assert!(predicted.is_some(), "{:?}", step.predicted);
        dhat = Some(step.dhat);
    }
}

#[test]
fn the_gate_refuses_a_step_beyond_the_limits_with_exit_4_and_force_writes_it() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // η × 100 against limits of ±200 N·m (the paper's run peaks at 142 N·m).
    let flags = ["--eta", "300", "--tau-max", "200"];
    let with = |args: &[&str]| {
        let mut all = args.to_vec();
        all.extend_from_slice(&flags);
        mj_ilc(d, &all)
    };
    assert!(with(&["trial", "--log-out", "t1.csv"]).status.success());
    let o = with(&["learn", "--log", "t1.csv", "--out", "d2.csv"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(4), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("joint 2: predicted peak torque")
            && err.contains("beyond its limit -200 N·m by"),
        "{err}"
    );
    assert!(
        !d.join("d2.csv").exists() && !d.join("d2.json").exists(),
        "nothing is written"
    );
    let o = with(&["learn", "--log", "t1.csv", "--out", "d2.csv", "--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("written with --force"),
        "{}",
        stderr(&o)
    );
    let account: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("d2.json")).unwrap()).unwrap();
    assert_eq!(account["gate"]["passed"], false);
    assert_eq!(account["gate"]["forced"], true);
    assert!(account["predicted"]["max_abs_torque"][1].as_f64().unwrap() > 200.0);
}

/// A law that carries state, given a previous feed-forward without the account that carries
/// it (or with another law's), is refused with exit 2 naming the account; nothing is written.
#[test]
fn a_carrying_law_without_its_account_is_refused_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let ok = |args: &[&str]| assert!(mj_ilc(d, args).status.success(), "{args:?}");
    let short = ["--duration", "0.5"];
    ok(&[&["trial", "--log-out", "t.csv"][..], &short].concat());
    ok(&[&["learn", "--log", "t.csv", "--out", "d2.csv"][..], &short].concat());
    let learn = |previous: &str| {
        let args = [
            "learn",
            "--law",
            "norm_optimal",
            "--log",
            "t.csv",
            "--previous",
            previous,
            "--out",
            "d3.csv",
        ];
        mj_ilc(d, &[&args[..], &short].concat())
    };
    // The account beside d2.csv is the paper law's.
    let o = learn("d2.csv");
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("d2.json: written by learning.law paper"),
        "{}",
        stderr(&o)
    );
    std::fs::copy(d.join("d2.csv"), d.join("alone.csv")).unwrap();
    let o = learn("alone.csv");
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("learning.law norm_optimal carries its state")
            && stderr(&o).contains("alone.json: not found"),
        "{}",
        stderr(&o)
    );
    assert!(!d.join("d3.csv").exists() && !d.join("d3.json").exists());
}

/// The iiwa 14 with its position servos as published (`models/arms/iiwa14_servo.xml`), with
/// `learning.output: "reference"` and the defaults `mj_ilc --model` decides for it (η = 0.5/σ).
fn servo_arm_scenario() -> (ValidScenario, mj_ilc::plant::MujocoArm) {
    let model = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/arms/iiwa14_servo.xml");
    let mut s = Scenario::default();
    s.plant.model = Some(model.clone());
    s.learning.output = mj_ilc::scenario::LearningOutput::Reference;
    let arm = mj_ilc::plant::load_arm(Some(&model), s.dt).unwrap();
    use mj_ilc::plant::PlantFactory;
    let (s, _) = mj_ilc::analysis::arm_defaults::fill(&s, arm.info(), false).unwrap();
    (s.validate().unwrap(), arm)
}

/// A servo arm that takes only positions: the controller sends q_d + Δq to its servos and learns
/// Δq from each trial's errors. The servos alone (feedback_only: Δq = 0) leave the error of k = 1
/// at every iteration (their PD law has no gravity term); learning takes it from 2.18e-2 rad to
/// 2.01e-4 at k = 20 (measured), the bound k = 20 ≤ 0.3 × k = 1 with a margin of 30.
/// Through files, 20 trials and learning steps are the in-process run to the bit.
#[test]
fn reference_output_learning_converges_on_a_servo_arm_through_files_too() {
    let dir = tempfile::tempdir().unwrap();
    let (s, arm) = servo_arm_scenario();
    let run = in_process_on(&s, &arm, 20);
    assert!(
        run[19].rms_error <= 0.3 * run[0].rms_error,
        "k = 1 {:e}, k = 20 {:e}",
        run[0].rms_error,
        run[19].rms_error
    );
    let servos_alone = s.with(|s| s.learning.law = Law::FeedbackOnly).unwrap();
    let alone = in_process_on(&servos_alone, &arm, 3);
    assert_eq!(alone[2].rms_error, run[0].rms_error);
    assert_eq!(alone[0].rms_error, run[0].rms_error);
    same(&through_files_on(&s, &arm, dir.path(), 20), &run);
    // The log holds the reference the controller sent, q_d + Δq.
    let log = std::fs::read_to_string(dir.path().join("trial_1.csv")).unwrap();
    assert!(
        log.lines().nth(1).unwrap().ends_with(",qref6,qref7"),
        "{log:.200}"
    );
}

/// The gate of a reference step: a reference beyond a joint's range is refused with exit 4,
/// naming the joint, the range and the excess, and nothing is written (η × 100 here). An arm
/// without servos, a law that learns through the nominal model, or a study of the torque loop
/// is refused with exit 2.
#[test]
fn reference_steps_beyond_a_joints_range_are_refused_and_so_are_arms_without_servos() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (s, _) = servo_arm_scenario();
    std::fs::write(d.join("s.json"), serde_json::to_string(&*s).unwrap()).unwrap();
    let config = ["--config", "s.json", "--duration", "1"];
    let o = mj_ilc(d, &[&["trial", "--log-out", "t.csv"][..], &config].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    // η × 100 of the default 0.5/σ, σ = 120 /s.
    let eta = format!("{}", 100.0 * 0.5 / 120.0);
    let learn = ["learn", "--log", "t.csv", "--out", "d.csv", "--eta", &eta];
    let o = mj_ilc(d, &[&learn[..], &config].concat());
    assert_eq!(o.status.code(), Some(4), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("joint 2: the next reference reaches")
            && stderr(&o).contains("beyond its range's -2.0944 rad by"),
        "{}",
        stderr(&o)
    );
    assert!(!d.join("d.csv").exists() && !d.join("d.json").exists());
    let o = mj_ilc(d, &["--learning-output", "reference", "--iterations", "1"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("needs one position servo"),
        "{}",
        stderr(&o)
    );
    // Nothing of the run's table comes before the refusal.
    assert_eq!(super::common::stdout(&o), "");
    let o = mj_ilc(
        d,
        &[
            &["--law", "inverse_model", "--iterations", "1"][..],
            &config,
        ]
        .concat(),
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("paper, arimoto or feedback_only"),
        "{}",
        stderr(&o)
    );
    // The studies of the torque loop refuse it.
    for study in ["compare", "lifted", "eta-limit", "robustness"] {
        let o = mj_ilc(d, &[study, "--learning-output", "reference", "--out", "x"]);
        assert_eq!(o.status.code(), Some(2), "{study}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("studies the torque loop"),
            "{study}: {}",
            stderr(&o)
        );
    }
    assert!(!d.join("x").exists());
}
