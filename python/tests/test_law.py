"""A learning law written in numpy, in place of the scenario's."""

import numpy as np
import pytest

import mj_ilc


class Law17:
    """Law (17), d̂ ← d̂ + η (ė + σ e), with a lead of `lead` samples (the last sample's
    correction repeated at the end, as the built-in learner clamps it)."""

    def __init__(self, eta, sigma, lead):
        self.eta, self.sigma, self.lead = np.asarray(eta), sigma, lead
        self.calls = []

    def update(self, k, e, de, dhat):
        self.calls.append(k)
        z = de + e * self.sigma
        z = np.concatenate([z[self.lead :], np.repeat(z[-1:], self.lead, axis=0)])
        return dhat + z * self.eta


def test_law_17_in_numpy_equals_the_built_in_law_on_the_ur5e(in_repo):
    scenario = mj_ilc.Scenario.load("models/scenarios/ur5e.json")
    s = scenario.to_dict()
    assert s["learning"]["lead_samples"] == 1 and s["learning"]["qfilter_hz"] == 20.0
    built_in = mj_ilc.run(scenario)
    law = Law17(s["gains"]["eta"], s["gains"]["sigma"], s["learning"]["lead_samples"])
    # The lead is the law's own; the Q-filter is still applied to what it returns.
    in_numpy = mj_ilc.run(scenario.with_values({"learning.lead_samples": 0}), law=law)
    assert law.calls == list(range(1, 21))
    # 1e-12: the same operations on the same doubles; anything looser would hide a sample
    # shifted by one or a filter applied twice (each changes the error in the third digit).
    np.testing.assert_allclose(in_numpy.rms_error, built_in.rms_error, rtol=1e-12, atol=0)
    a, b = in_numpy.trace(20)["dhat"], built_in.trace(20)["dhat"]
    assert np.max(np.abs(a - b)) <= 1e-12 * np.max(np.abs(b))
    # It learns: the error falls by more than half over the run.
    assert in_numpy.rms_error[-1] < 0.5 * in_numpy.rms_error[0]


class Raised(Exception):
    pass


def test_an_exception_in_a_law_comes_back_as_itself():
    error = Raised("the law gave up at k = 3")

    class GivesUp:
        calls = []

        def update(self, k, e, de, dhat):
            self.calls.append(k)
            if k == 3:
                raise error
            return dhat

    law = GivesUp()
    with pytest.raises(Raised) as caught:
        mj_ilc.run(mj_ilc.Scenario().with_values({"iterations": 6}), law=law)
    assert caught.value is error
    # The run stopped there: no update after the one that raised.
    assert law.calls == [1, 2, 3]


def test_a_law_that_returns_the_wrong_shape_is_named():
    class Wrong:
        def update(self, k, e, de, dhat):
            return dhat.T

    with pytest.raises(ValueError, match=r"shape \(2, 4001\); expected .*\(4001, 2\)"):
        mj_ilc.run(mj_ilc.Scenario().with_values({"iterations": 2}), law=Wrong())


def test_a_law_without_update_and_options_it_cannot_take_are_refused():
    with pytest.raises(TypeError, match="update"):
        mj_ilc.run(mj_ilc.Scenario(), law=object())
    keep = Law17([3.0, 3.0], 120.0, 0)
    for values, key in [
        ({"learning.lead_samples": 5}, "learning.lead_samples"),
        ({"learning.forgetting": 0.1}, "learning.forgetting"),
        ({"learning.law": "computed_torque"}, "learning.law"),
    ]:
        with pytest.raises(ValueError, match=key):
            mj_ilc.run(mj_ilc.Scenario().with_values(values), law=keep)
    assert keep.calls == []


def test_ctrl_c_ends_a_run_with_a_law_at_its_next_call():
    import os
    import signal
    import threading

    class Counts:
        calls = []

        def update(self, k, e, de, dhat):
            self.calls.append(k)
            return dhat

    law = Counts()
    # SIGINT 0.1 s into a run of about a second: Python raises KeyboardInterrupt in the law's
    # next call, which ends the run as any exception does.
    threading.Timer(0.1, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
    with pytest.raises(KeyboardInterrupt):
        mj_ilc.run(mj_ilc.Scenario().with_values({"iterations": 50}), law=law)
    assert len(law.calls) < 50


def test_ctrl_c_ends_a_run_without_a_law_at_the_end_of_its_iteration():
    import os
    import signal
    import threading
    import time

    # 500 iterations of the paper's arm take about 9 s here; SIGINT 0.1 s in must end the run
    # at the end of the iteration it falls in (each about 18 ms), not when the run returns. The
    # 3 s bound leaves a slow machine fifteen times the time that takes.
    threading.Timer(0.1, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        mj_ilc.run(mj_ilc.Scenario().with_values({"iterations": 500}))
    assert time.monotonic() - start < 3.0
