"""RotorPy's Multirotor flown open loop, for tests/rotorpy.rs: the Hummingbird from RotorPy's
own parameters, a given start, a motor-speed sequence that excites every axis, aero on, a
constant wind; prints RotorPy's parameters and trajectory as JSON.

Usage: python openloop.py RTOL (the RK45 tolerance; RotorPy's default integrator when 0).
"""
import importlib.metadata
import json
import sys

import numpy as np
from rotorpy.vehicles.hummingbird_params import quad_params
from rotorpy.vehicles.multirotor import Multirotor

rtol = float(sys.argv[1])
DT, STEPS = 0.004, 500  # 250 Hz, 2 s
WIND = np.array([1.5, -1.0, 0.3])
hover = np.sqrt(quad_params["mass"] * 9.81 / (4 * quad_params["k_eta"]))
q0 = np.array([0.03, -0.02, 0.05, 1.0])
state = {
    "x": np.array([0.2, -0.1, 1.0]),
    "v": np.array([0.5, -0.3, 0.1]),
    "q": q0 / np.linalg.norm(q0),
    "w": np.array([0.1, -0.2, 0.05]),
    "wind": WIND.copy(),
    "rotor_speeds": np.full(4, hover),
}
kwargs = None if rtol == 0 else {"method": "RK45", "rtol": rtol, "atol": rtol * 1e-3}
vehicle = Multirotor(quad_params, state, control_abstraction="cmd_motor_speeds", aero=True,
                     integrator_kwargs=kwargs)
cmds, traj = [], []


def snap(s):
    return {k: np.asarray(s[k], dtype=float).tolist() for k in ("x", "v", "q", "w", "rotor_speeds")}


traj.append(snap(state))
for k in range(STEPS):
    t = k * DT
    # Each rotor its own frequency and phase: thrust, roll, pitch and yaw all move.
    cmd = hover * (1.0 + 0.03 * np.sin(2 * np.pi * np.array([1.1, 1.7, 2.3, 2.9]) * t
                                       + np.array([0.0, 1.0, 2.0, 3.0])))
    cmds.append(cmd.tolist())
    state = vehicle.step(state, {"cmd_motor_speeds": cmd}, DT)
    state["wind"] = WIND.copy()  # Environment assigns the wind each step; so does this.
    traj.append(snap(state))

params = {k: (v.tolist() if isinstance(v, np.ndarray) else v)
          for k, v in quad_params.items() if k != "rotor_pos"}
params["rotor_pos"] = [np.asarray(p, dtype=float).tolist() for p in quad_params["rotor_pos"].values()]
json.dump({"rotorpy": importlib.metadata.version("rotorpy"),
           "dt": DT, "wind": WIND.tolist(), "params": params, "cmds": cmds, "traj": traj},
          sys.stdout)
