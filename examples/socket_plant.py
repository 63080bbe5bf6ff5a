"""A plant served over a socket (protocol 1, docs/reference/socket-protocol.md) on MuJoCo's own
Python bindings (pip's `mujoco`, 3.x or 4.x): any MJCF file, one thread per connection.

    python3 examples/socket_plant.py MODEL ADDRESS [--joints A,B,..] [--servos]
    mj_ilc --plant-socket ADDRESS --nominal MODEL        # in another shell

ADDRESS is unix:PATH or tcp:HOST:PORT. The controller's torque minus the disturbance is applied
at each chain joint as qfrc_applied, clamped at the joint's actuatorfrcrange if it has one; the
model's own actuators are switched off. With --servos they stay on and steps take q_ref: each
joint's <position> servo gets gear * q_ref, and -d goes to qfrc_applied. Prints "listening on
ADDRESS", then serves until killed.
"""

import argparse
import json
import math
import os
import socketserver

import mujoco
import numpy as np


def servo_of(model, j):
    """The <position> servo on joint j: (actuator, gear)."""
    for a in range(model.nu):
        g, b = model.actuator_gainprm[a], model.actuator_biasprm[a]
        if (model.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_JOINT and model.actuator_trnid[a][0] == j
                and model.actuator_biastype[a] == mujoco.mjtBias.mjBIAS_AFFINE and b[1] == -g[0] > -np.inf):
            return a, model.actuator_gear[a][0]
    raise ValueError(f"joint {model.joint(j).name} has no position servo")


def plant(path, names, dt, servos):
    model = mujoco.MjModel.from_xml_path(path)
    model.opt.timestep = dt
    free = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))
    joints = [model.joint(n).id for n in names] if names else [
        j for j in range(model.njnt) if model.jnt_type[j] in free]
    acts = np.array([servo_of(model, j) for j in joints]).reshape(-1, 2) if servos else None
    if not servos:
        model.actuator_gainprm[:] = 0.0  # the controller drives the joints itself
        model.actuator_biasprm[:] = 0.0
    lo = np.array([model.jnt_actfrcrange[j][0] if model.jnt_actfrclimited[j] else -np.inf for j in joints])
    hi = np.array([model.jnt_actfrcrange[j][1] if model.jnt_actfrclimited[j] else np.inf for j in joints])
    return model, mujoco.MjData(model), model.jnt_qposadr[joints], model.jnt_dofadr[joints], lo, hi, acts


def numbers(xs):
    return [x if math.isfinite(x) else None for x in map(float, xs)]  # JSON has no NaN


class Connection(socketserver.StreamRequestHandler):
    def handle(self):
        arm = None
        for line in self.rfile:
            r = json.loads(line)
            if r["op"] == "bye":
                return
            if r["op"] == "hello":
                arm = plant(self.server.model, self.server.joints, r["dt"], self.server.servos)
                n = len(arm[2])
                ok = r["protocol"] == 1 and r["joints"] == n
                self.send({"ok": True, "protocol": 1, "joints": n} if ok else
                          {"ok": False, "error": f"this plant speaks protocol 1 and has {n} joints"})
                continue
            model, data, qadr, vadr, lo, hi, acts = arm
            if r["op"] == "reset":
                mujoco.mj_resetData(model, data)
                data.qpos[qadr], data.qvel[vadr] = r["q"], r["dq"]
                mujoco.mj_forward(model, data)
            elif ("q_ref" in r) != (acts is not None):
                self.send({"ok": False, "error": "this plant's steps take " + ("q_ref" if acts is not None else "tau")})
                continue
            else:  # step
                if acts is None:
                    data.qfrc_applied[vadr] = np.clip(r["tau"], lo, hi) - np.asarray(r["d"])
                else:
                    data.ctrl[acts[:, 0].astype(int)] = acts[:, 1] * np.asarray(r["q_ref"])
                    data.qfrc_applied[vadr] = -np.asarray(r["d"])
                mujoco.mj_step(model, data)
            self.send({"t": data.time, "q": numbers(data.qpos[qadr]), "dq": numbers(data.qvel[vadr])})

    def send(self, reply):
        self.wfile.write((json.dumps(reply) + "\n").encode())


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("model")
    p.add_argument("address", help="unix:PATH or tcp:HOST:PORT")
    p.add_argument("--joints", help="the chain's joints, base to tip, comma-separated")
    p.add_argument("--servos", action="store_true", help="the arm's servos track q_ref")
    a = p.parse_args()
    if a.address.startswith("unix:"):
        path = a.address[5:]
        if os.path.exists(path):
            os.remove(path)
        server = socketserver.ThreadingUnixStreamServer(path, Connection)
    else:
        host, port = a.address[4:].rsplit(":", 1)
        server = socketserver.ThreadingTCPServer((host, int(port)), Connection)
    server.daemon_threads = True
    server.model, server.joints = a.model, a.joints.split(",") if a.joints else None
    server.servos = a.servos
    plant(a.model, server.joints, 1e-3, a.servos)  # refuse a model that cannot be served, before listening
    print(f"listening on {a.address}", flush=True)
    server.serve_forever()


if __name__ == "__main__":
    main()
