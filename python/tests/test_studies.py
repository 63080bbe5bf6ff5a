"""lifted, learn and identify from Python, against the command line's."""

import json

import numpy as np
import pytest

import mj_ilc


def test_the_lifted_prediction_equals_the_command_lines(cli, tmp_path):
    flags = ["--no-measure", "--points", "3", "--horizon", "50", "--leads", "0,1"]
    cli("lifted", *flags, "--out", tmp_path / "cli")
    written = json.loads((tmp_path / "cli" / "lifted.json").read_text())
    got = mj_ilc.lifted(mj_ilc.Scenario(), leads=[0, 1], horizon=50, points=3)
    # The file adds the MuJoCo version and the scenario; the time spent linearising is the
    # one figure that differs between two computations of the same prediction.
    for d in (written, got):
        d.pop("linearise_seconds")
    written.pop("mujoco_version")
    written.pop("scenario")
    assert got == written
    # What the lifted system says of law (17) (docs/theory/lifted.md): without a lead, the map's
    # diagonal blocks are the identity, so ρ = 1 exactly whatever η; a lead of one sample puts ρ
    # below 1 at the scenario's η and raises the largest η predicted to stay bounded.
    lead0, lead1 = got["leads"]
    assert (lead0["lead"], lead1["lead"]) == (0, 1)
    assert lead0["at_scenario_eta"]["rho"] == 1.0
    assert lead1["at_scenario_eta"]["rho"] < 1.0
    assert lead1["eta_max_predicted"] > lead0["eta_max_predicted"]


def test_a_learning_step_from_a_trace_equals_the_update_in_the_loop():
    scenario = mj_ilc.Scenario().with_values({"iterations": 2})
    run = mj_ilc.run(scenario)
    first = run.trace(1)
    step = mj_ilc.learn(scenario, first["q"], first["qd"])
    # Replaying iteration 1's q and q̇ through the same controller and law gives the d̂ the
    # loop ran iteration 2 with, to the bit: one computation, made twice.
    np.testing.assert_array_equal(step["dhat"], run.trace(2)["dhat"])
    assert step["trial_rms_error"] == run.rms_error[0]
    assert step["gate"]["passed"] is True
    # And the next step, from iteration 2 with the d̂ it ran with, gives iteration 3's.
    three = mj_ilc.run(scenario.with_values({"iterations": 3}), trace_every=1)
    second = three.trace(2)
    nxt = mj_ilc.learn(scenario, second["q"], second["qd"], dhat=second["dhat"])
    np.testing.assert_array_equal(nxt["dhat"], three.trace(3)["dhat"])


def test_learn_names_an_array_of_the_wrong_shape():
    with pytest.raises(ValueError, match="4001"):
        mj_ilc.learn(mj_ilc.Scenario(), np.zeros((10, 2)), np.zeros((10, 2)))


def test_identification_equals_the_command_lines(cli, tmp_path, in_repo):
    # Two excitations designed for the nominal arm, flown by the heavier plant: one to identify
    # from, one held out.
    logs = []
    for seed in (1, 2):
        ex = tmp_path / f"ex{seed}.json"
        cli("excite", "--model", "models/two_link.xml", "--out", ex, "--seed", seed,
            "--base-frequency", "0.2")
        cli("--config", ex, "--model", "models/plants/heavier.xml",
            "--nominal", "models/two_link.xml", "--no-plots",
            "--log-dir", tmp_path / f"logs{seed}", "--out", tmp_path / f"run{seed}")
        logs.append(tmp_path / f"logs{seed}" / "trial_k1.csv")
    cli("identify", "--model", "models/two_link.xml", "--log", logs[0], "--validate", logs[1],
        "--out", tmp_path / "cli")
    got = mj_ilc.identify("models/two_link.xml", [logs[0]], validate=logs[1], out=tmp_path / "py")
    assert got == json.loads((tmp_path / "cli" / "identification.json").read_text())
    assert (tmp_path / "py" / "identified.xml").read_bytes() == (
        tmp_path / "cli" / "identified.xml"
    ).read_bytes()
    # The held-out log is fitted far better than by the nominal file (the plant is 20 %
    # heavier, with a payload): the identification found the plant, not the nominal.
    held = [f for f in got["fits"] if f["validation"]][0]
    assert held["identified"]["overall_percent"] < 1.0
    assert held["nominal"]["overall_percent"] > 10.0
    with pytest.raises(ValueError, match="nowhere.csv"):
        mj_ilc.identify("models/two_link.xml", [tmp_path / "nowhere.csv"])
    with pytest.raises(ValueError, match="window"):
        mj_ilc.identify("models/two_link.xml", logs, window=float("nan"))
