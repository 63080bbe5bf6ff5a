"""mj_ilc.Scenario: the paper's, files, dotted keys; arm_info."""

import pytest

import mj_ilc


def test_the_default_is_the_papers_scenario():
    s = mj_ilc.Scenario().to_dict()
    assert s["iterations"] == 20 and s["trajectory"]["duration"] == 4.0
    assert s["gains"]["kv"] == 150.0 and s["gains"]["kp"] == 18000.0


def test_dotted_keys_set_and_none_clears(in_repo):
    s = mj_ilc.Scenario.load("models/scenarios/ur5e.json")
    assert s.to_dict()["learning"]["qfilter_hz"] == 20.0
    t = s.with_values({"learning.qfilter_hz": None, "gains.eta": [1, 2, 3, 4, 5, 6]})
    assert "qfilter_hz" not in t.to_dict()["learning"] or t.to_dict()["learning"]["qfilter_hz"] is None
    assert t.to_dict()["gains"]["eta"] == [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    # The original is unchanged: a scenario is a value.
    assert s.to_dict()["learning"]["qfilter_hz"] == 20.0


def test_invalid_values_raise_the_command_lines_message(cli, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"gains": {"eta": -1}}')
    done = cli("--config", bad, "--out", tmp_path / "out", check=False)
    assert done.returncode == 2
    with pytest.raises(ValueError) as caught:
        mj_ilc.Scenario().with_values({"gains.eta": -1})
    # The command line names the file before the same message.
    assert done.stderr.strip().endswith(str(caught.value)), (done.stderr, str(caught.value))
    with pytest.raises(ValueError, match="gains.eta"):
        mj_ilc.Scenario.load(bad)
    with pytest.raises(ValueError, match="not a key"):
        mj_ilc.Scenario().with_values({"gains.etaa": 1.0})
    with pytest.raises(ValueError, match="finite"):
        mj_ilc.Scenario().with_values({"gains.eta": float("nan")})


def test_a_missing_file_is_an_os_error_naming_it(tmp_path):
    with pytest.raises(OSError, match="nowhere.json"):
        mj_ilc.Scenario.load(tmp_path / "nowhere.json")


def test_save_writes_a_file_the_command_line_runs_the_same(cli, tmp_path):
    s = mj_ilc.Scenario().with_values({"iterations": 3, "gains.eta": 4.0})
    s.save(tmp_path / "s.json")
    assert mj_ilc.Scenario.load(tmp_path / "s.json") == s
    cli("--config", tmp_path / "s.json", "--out", tmp_path / "out", "--no-plots")
    written = (tmp_path / "out" / "summary.json").read_text()
    assert mj_ilc.run(mj_ilc.Scenario.load(tmp_path / "s.json")).summary_json() == written


def test_arm_info_reads_the_arm(in_repo):
    info = mj_ilc.arm_info("models/arms/ur5e.xml")
    assert len(info["joints"]) == 6
    assert info["dt"] == pytest.approx(0.001)
    with pytest.raises(ValueError, match="nowhere.xml"):
        mj_ilc.arm_info("nowhere.xml")


def test_a_plant_that_cannot_be_loaded_is_a_value_error_naming_it():
    with pytest.raises(ValueError, match="nowhere.xml"):
        mj_ilc.run(mj_ilc.Scenario().with_values({"plant.model": "nowhere.xml"}))
