"""Load the two FMUs in fmpy and run the paper's closed loop (Sect. 6.1) with a plain
Python master loop.

    cargo run --release -- package            # writes target/fmu/*.fmu
    .venv/bin/python examples/fmpy_closed_loop.py target/fmu
"""
import sys

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

fmu_dir = sys.argv[1] if len(sys.argv) > 1 else "target/fmu"
h = 1.0 / 8192.0  # the controller's sample period: the natural communication step
stop = 15.0


def load(path, name):
    md = read_model_description(path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(path),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    return fmu, vr


plant, pv = load(f"{fmu_dir}/AnnularRijke.fmu", "plant")
ctrl, cv = load(f"{fmu_dir}/ModalLQG.fmu", "controller")
# The paper's switch-on times: cos 6 at 4 s, cos 5 at 9 s, sin 5 at 11 s.
ctrl.setReal([cv["t_on_m6c"], cv["t_on_m5c"], cv["t_on_m5s"]], [4.0, 9.0, 11.0])
plant.exitInitializationMode()
ctrl.exitInitializationMode()

p_mic = [f"p_mic[{k}]" for k in range(1, 13)]
v_act = [f"v_act[{j}]" for j in range(1, 7)]
p_out, p_in = [pv[n] for n in p_mic], [cv[n] for n in p_mic]
v_out, v_in = [cv[n] for n in v_act], [pv[n] for n in v_act]
modal = [pv["p_m5c"], pv["p_m5s"], pv["p_m6c"]]

n = int(round(stop / h))
amp = np.zeros((n, 3))
for k in range(n):
    t = k * h
    ctrl.setReal(p_in, plant.getReal(p_out))     # microphones -> controller
    plant.setReal(v_in, ctrl.getReal(v_out))     # speakers <- controller
    plant.doStep(t, h)
    ctrl.doStep(t, h)
    amp[k] = plant.getReal(modal)

for t0 in (3.0, 8.0, 10.0, 14.0):
    w = slice(int(t0 / h), int((t0 + 1.0) / h))
    print(f"{t0:4.1f}-{t0 + 1:4.1f} s: peak |p| cos5 {np.abs(amp[w, 0]).max():8.3f}  "
          f"sin5 {np.abs(amp[w, 1]).max():8.3f}  cos6 {np.abs(amp[w, 2]).max():8.3f} Pa")
for f in (plant, ctrl):
    f.terminate()
    f.freeInstance()
