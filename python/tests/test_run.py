"""mj_ilc.run against the command line: the same run, the same files, to the bit."""

import json
import threading

import numpy as np
import pytest

import mj_ilc


def test_the_papers_run_equals_the_command_lines_summary_bit_for_bit(cli, tmp_path):
    cli("--out", tmp_path / "cli", "--no-plots")
    written = (tmp_path / "cli" / "summary.json").read_text()
    result = mj_ilc.run(mj_ilc.Scenario())
    built = [s["provenance"]["git_commit"] for s in (json.loads(written), result.summary())]
    assert built[0] == built[1], f"the binary and the module were built from other commits: {built}"
    # The text, byte for byte, and the dict a reader of summary.json gets.
    assert result.summary_json() == written
    assert result.summary() == json.loads(written)
    k = len(result.rms_error)
    assert k == 20
    assert result.rms_error.tolist() == [it["rms_error"] for it in json.loads(written)["iterations"]]
    assert result.status == "completed"


def test_write_gives_the_result_set_the_command_line_writes(cli, tmp_path):
    cli("--out", tmp_path / "cli")
    mj_ilc.run(mj_ilc.Scenario()).write(tmp_path / "py")
    cli_files = sorted(p.name for p in (tmp_path / "cli").iterdir())
    py_files = sorted(p.name for p in (tmp_path / "py").iterdir())
    assert py_files == cli_files
    # Every file, figures included, is the same bytes: the same numbers drawn the same way.
    for name in cli_files:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name


def test_traces_have_one_row_per_sample_and_one_column_per_joint(in_repo):
    result = mj_ilc.run(mj_ilc.Scenario.load("models/scenarios/ur5e.json"), trace_every=5)
    assert result.recorded == [1, 5, 10, 15, 20]
    n_plus_1 = 4001  # 4 s at 1 ms, both ends
    for k in result.recorded:
        trace = result.trace(k)
        assert trace["t"].shape == (n_plus_1,)
        for name in ["q", "q_d", "qd", "e", "de", "tau", "demand", "dhat", "d"]:
            assert trace[name].shape == (n_plus_1, 6), name
        # e is q_d − q of the same samples (no noise in this scenario): the same subtraction.
        np.testing.assert_array_equal(trace["e"], trace["q_d"] - trace["q"])
        # Its RMS over samples and joints is the iteration's RMS error (summation order apart).
        rms = np.sqrt(np.mean(trace["e"] ** 2))
        assert rms == pytest.approx(result.rms_error[k - 1], rel=1e-12)
    assert result.max_abs_error.shape == (20, 6)
    with pytest.raises(KeyError, match="recorded"):
        result.trace(3)


def test_the_loop_releases_the_gil():
    counted = [0]
    done = threading.Event()

    def count():
        while not done.is_set():
            counted[0] += 1

    worker = threading.Thread(target=count)
    worker.start()
    try:
        before = counted[0]
        mj_ilc.run(mj_ilc.Scenario().with_values({"iterations": 4}))
        during = counted[0] - before
    finally:
        done.set()
        worker.join()
    # Held for the whole run (about 0.1 s), the GIL would let the counter move by nothing; a
    # Python loop counts millions of times a second when it is free.
    assert during > 10_000, during


def test_a_diverged_run_is_a_result_not_an_error():
    # η a thousand times the paper's: law (17) blows up within a few iterations.
    result = mj_ilc.run(mj_ilc.Scenario().with_values({"gains.eta": 3000.0, "iterations": 10}))
    assert result.status in ("diverged", "diverging")
    assert result.summary()["status"] == result.status
