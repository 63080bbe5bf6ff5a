"""One trial of law (16), written independently of mj_ilc, on MuJoCo's own Python bindings (pip's
`mujoco`): what a robot's controller does between two `mj_ilc learn` steps
(docs/guide/on-the-robot.md).

    python3 examples/trial_mujoco.py SCENARIO.json MODEL [--dhat dhat_k.csv] --log-out trial_k.csv

SCENARIO.json is a scenario with every value explicit (`mj_ilc init MODEL --out SCENARIO.json`),
and its nominal model is MODEL itself: M(q) and C(q, q')q' come from MuJoCo on MODEL without
gravity. Law (16): tau = M(q) (qdd_d + Kv e' + Kp e) + C q' + dhat, e = q_d - q; there is no
gravity term, d-hat learns it with d. The plant is MODEL too, with tau - d applied at the joints
(qfrc_applied) and its actuators switched off.
"""

import argparse
import json
import math

import mujoco
import numpy as np


def per_joint(value, n):
    return np.full(n, float(value)) if np.isscalar(value) else np.asarray(value, float)


def desired(traj, T):
    """q_d, q'_d, q''_d at t as trajectory.fourier or start/travel give them
    (docs/guide/scenarios.md)."""
    f = traj.get("fourier")
    if f is None:
        start = np.asarray(traj["start"], float)
        amp = np.asarray(traj["travel"], float) / (2 * math.pi)
        w = 2 * math.pi / T

        def rest_to_rest(t):
            sn, cs = math.sin(w * t), math.cos(w * t)
            return start + amp * (w * t - sn), amp * w * (1 - cs), amp * w * w * sn

        return rest_to_rest
    offset = np.asarray(f["offset"], float)
    a, b = np.asarray(f["sine"], float), np.asarray(f["cosine"], float)
    lw = 2 * math.pi * f["base_frequency"] * np.arange(1, a.shape[1] + 1)

    def fourier(t):
        sn, cs = np.sin(lw * t), np.cos(lw * t)
        return (offset + (a * sn - b * cs) @ (1 / lw), a @ cs + b @ sn, (b * cs - a * sn) @ lw)

    return fourier


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scenario")
    p.add_argument("model")
    p.add_argument("--dhat")
    p.add_argument("--log-out", required=True)
    a = p.parse_args()
    s = json.load(open(a.scenario))
    dt, T = s["dt"], s["trajectory"]["duration"]
    steps = round(T / dt)
    plant_m = mujoco.MjModel.from_xml_path(a.model)
    plant_m.opt.timestep = dt
    plant_m.actuator_gainprm[:] = 0.0
    plant_m.actuator_biasprm[:] = 0.0
    nominal_m = mujoco.MjModel.from_xml_path(a.model)
    nominal_m.opt.gravity[:] = 0.0  # C(q, q')q' alone in qfrc_bias
    plant, nominal = mujoco.MjData(plant_m), mujoco.MjData(nominal_m)
    n = plant_m.nv
    q_desired = desired(s["trajectory"], T)
    kv, kp = per_joint(s["gains"]["kv"], n), per_joint(s["gains"]["kp"], n)
    dis = s["disturbance"]
    dhat = np.zeros((steps + 1, n))
    if a.dhat:
        dhat = np.loadtxt(a.dhat, delimiter=",", skiprows=1)[:, 1:].reshape(steps + 1, n)
    plant.qpos[:], plant.qvel[:] = q_desired(0.0)[:2]  # q_d(0), q'_d(0)
    mujoco.mj_forward(plant_m, plant)
    rows, sum_sq = [], 0.0
    for i in range(steps + 1):
        t = i * dt
        qd, qdd_d, qddd = q_desired(t)
        q, v = plant.qpos.copy(), plant.qvel.copy()
        e, ed = qd - q, qdd_d - v
        nominal.qpos[:], nominal.qvel[:] = q, v
        mujoco.mj_forward(nominal_m, nominal)
        Mv = np.zeros(n)
        mujoco.mj_mulM(nominal_m, nominal, Mv, qddd + kv * ed + kp * e)
        tau = Mv + nominal.qfrc_bias + dhat[i]
        sum_sq += float(e @ e)
        rows.append([t, *q, *v, *tau])
        if i < steps:
            d = np.array([dis["scale"] * sum(x["amplitude"] * math.sin(2 * math.pi * x["frequency_hz"] * t
                                                                      + x.get("phase", 0.0)) for x in js)
                          for js in dis["sines"]])
            plant.qfrc_applied[:] = tau - d
            mujoco.mj_step(plant_m, plant)
    with open(a.log_out, "w") as f:
        f.write("# mj_ilc trial log, format 1\n")
        names = [f"{c}{j + 1}" for c in ("q", "dq", "tau") for j in range(n)]
        f.write(",".join(["t", *names]) + "\n")
        for r in rows:
            f.write(",".join(repr(float(x)) for x in r) + "\n")
    print(f"trial: RMS error {math.sqrt(sum_sq / (n * (steps + 1))):.17g} rad")


if __name__ == "__main__":
    main()
