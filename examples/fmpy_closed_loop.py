"""Load the two FMUs in fmpy (FMI 2.0 or 3.0) and run the paper's closed loop (Sect. 6.1) with a
plain Python master loop; writes out/fmpy_closed_loop.csv (time and the modal pressures, Pa).

    bash scripts/python-env.sh                 # .venv with fmpy
    cargo run --release -- package             # target/fmu/2.0/*.fmu, target/fmu/3.0/*.fmu
    .venv/bin/python examples/fmpy_closed_loop.py target/fmu/3.0
"""
import os
import sys

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

fmu_dir = sys.argv[1] if len(sys.argv) > 1 else "target/fmu/2.0"
h = 1.0 / 8192.0  # the controller's sample period: the natural communication step
stop = 15.0


def load(path, name):
    """Instantiate and enter initialization; returns (fmu, variables by name, is FMI 3)."""
    md = read_model_description(path)
    v3 = md.fmiVersion.startswith("3")
    cls, token = (FMU3Slave, md.instantiationToken) if v3 else (FMU2Slave, md.guid)
    fmu = cls(guid=token, unzipDirectory=extract(path),
              modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    fmu.instantiate()
    if v3:
        fmu.enterInitializationMode(startTime=0.0)
    else:
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
    return fmu, {v.name: v for v in md.modelVariables}, v3


def refs(vars_, v3, base, n):
    """Value references of an array: FMI 3.0 one for all elements, FMI 2.0 one per element."""
    if v3:
        return [vars_[base].valueReference]
    return [vars_[f"{base}[{k}]"].valueReference for k in range(1, n + 1)]


plant, pv, p3 = load(f"{fmu_dir}/AnnularRijke.fmu", "plant")
ctrl, cv, c3 = load(f"{fmu_dir}/ModalLQG.fmu", "controller")
get = {True: lambda f, r, n: f.getFloat64(r, nValues=n), False: lambda f, r, n: f.getReal(r)}
put = {True: lambda f, r, v: f.setFloat64(r, v), False: lambda f, r, v: f.setReal(r, v)}
# The paper's switch-on times: cos 6 at 4 s, cos 5 at 9 s, sin 5 at 11 s.
t_on = [cv[n].valueReference for n in ("t_on_m6c", "t_on_m5c", "t_on_m5s")]
put[c3](ctrl, t_on, [4.0, 9.0, 11.0])
plant.exitInitializationMode()
ctrl.exitInitializationMode()

p_out, p_in = refs(pv, p3, "p_mic", 12), refs(cv, c3, "p_mic", 12)
v_out, v_in = refs(cv, c3, "v_act", 6), refs(pv, p3, "v_act", 6)
modal = [pv[n].valueReference for n in ("p_m5c", "p_m5s", "p_m6c")]

n = int(round(stop / h))
amp = np.zeros((n, 3))
for k in range(n):
    t = k * h
    put[c3](ctrl, p_in, get[p3](plant, p_out, 12))  # microphones -> controller
    put[p3](plant, v_in, get[c3](ctrl, v_out, 6))   # speakers <- controller
    plant.doStep(t, h)
    ctrl.doStep(t, h)
    amp[k] = get[p3](plant, modal, 3)

for t0 in (3.0, 8.0, 10.0, 14.0):
    w = slice(int(t0 / h), int((t0 + 1.0) / h))
    print(f"{t0:4.1f}-{t0 + 1:4.1f} s: peak |p| cos5 {np.abs(amp[w, 0]).max():8.3f}  "
          f"sin5 {np.abs(amp[w, 1]).max():8.3f}  cos6 {np.abs(amp[w, 2]).max():8.3f} Pa")
os.makedirs("out", exist_ok=True)
t = (np.arange(n) + 1) * h
np.savetxt("out/fmpy_closed_loop.csv", np.column_stack([t, amp]), delimiter=",",
           header="time,p_m5c,p_m5s,p_m6c", comments="")
print("wrote out/fmpy_closed_loop.csv")
for f in (plant, ctrl):
    f.terminate()
    f.freeInstance()
