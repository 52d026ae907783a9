"""fmpy checks of the two FMUs, driven by tests/fmpy.rs. Each subcommand prints one JSON
object with the measured figures on its last line and exits non-zero when a check fails."""
import json
import sys

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

H = 1.0 / 8192.0


def fail(msg, **figures):
    print(json.dumps(dict(ok=False, error=msg, **figures)))
    sys.exit(1)


def ok(**figures):
    print(json.dumps(dict(ok=True, **figures)))


class Slave:
    """One FMU instance driven step by step through fmpy's FMU2Slave."""

    def __init__(self, path, name, start=None):
        self.md = read_model_description(path)
        self.dir = extract(path)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName=name)
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        for k, v in (start or {}).items():
            if isinstance(v, bool):
                self.fmu.setBoolean([self.vr[k]], [v])
            else:
                self.fmu.setReal([self.vr[k]], [v])
        self.fmu.exitInitializationMode()

    def refs(self, names):
        return [self.vr[n] for n in names]


P_MIC = [f"p_mic[{k}]" for k in range(1, 13)]
V_ACT = [f"v_act[{j}]" for j in range(1, 7)]


def cmd_validate(paths):
    problems = {p: validate_fmu(p) for p in paths}
    bad = {p: v for p, v in problems.items() if v}
    if bad:
        fail("validation problems", problems=bad)
    ok(validated=list(problems))


def spectrum_peak(x, dt):
    x = np.asarray(x) * np.hanning(len(x))
    spec = np.abs(np.fft.rfft(x))
    f = np.fft.rfftfreq(len(x), dt)
    k = int(np.argmax(spec))
    return float(f[k]), spec


def cmd_open_loop(path, stop):
    res = simulate_fmu(path, stop_time=stop, output_interval=H,
                       output=["p_mic[3]", "p_m5c", "p_m5s", "p_m6c"])
    t = res["time"]
    last = t >= stop - 1.0
    prev = (t >= stop - 2.0) & (t < stop - 1.0)
    amp = {m: float(np.max(np.abs(res[m][last]))) for m in ("p_m5c", "p_m5s", "p_m6c")}
    amp_prev = float(np.max(np.abs(res["p_m6c"][prev])))
    f_peak, _ = spectrum_peak(res["p_mic[3]"][last], H)
    figures = dict(amplitude_last_second=amp, cos6_previous_second=amp_prev, peak_hz=f_peak,
                   initial_cos6=float(abs(res["p_m6c"][0])))
    limit = max(amp.values())
    if limit < 300.0:
        fail("no saturated limit cycle", **figures)
    if abs(amp["p_m6c"] - amp_prev) > 0.02 * amp["p_m6c"]:
        fail("amplitude still changing: not a limit cycle", **figures)
    if not 555.0 < f_peak < 565.0:
        fail("limit cycle not near 560 Hz", **figures)
    ok(**figures)


def cmd_closed_loop(plant_path, ctrl_path, stop):
    plant = Slave(plant_path, "plant")
    ctrl = Slave(ctrl_path, "controller")
    p_ref, vin_ref = plant.refs(P_MIC), plant.refs(V_ACT)
    c_in, c_out = ctrl.refs(P_MIC), ctrl.refs(V_ACT)
    n = int(round(stop / H))
    p3 = np.empty(n)
    m = np.empty((n, 3))
    modal_refs = plant.refs(["p_m5c", "p_m5s", "p_m6c"])
    t = 0.0
    for k in range(n):
        p = plant.fmu.getReal(p_ref)
        v = ctrl.fmu.getReal(c_out)
        ctrl.fmu.setReal(c_in, p)
        plant.fmu.setReal(vin_ref, v)
        plant.fmu.doStep(t, H)
        ctrl.fmu.doStep(t, H)
        t = (k + 1) * H
        p3[k] = plant.fmu.getReal(p_ref[2:3])[0]
        m[k] = plant.fmu.getReal(modal_refs)
    first = float(np.max(np.abs(p3[: int(0.05 / H)])))
    last = float(np.max(np.abs(p3[-int(0.5 / H):])))
    figures = dict(peak_first_50ms=first, peak_last_500ms=last, ratio_db=20 * np.log10(last / first))
    for s in (plant, ctrl):
        s.fmu.terminate()
        s.fmu.freeInstance()
    if not last < 1e-2 * first:
        fail("the oscillation does not decay under control", **figures)
    ok(**figures)


def cmd_plant_trace(path, steps, out):
    """Steps the plant with a deterministic voltage sequence; writes p_mic with repr()."""
    plant = Slave(path, "plant")
    p_ref, v_ref = plant.refs(P_MIC), plant.refs(V_ACT)
    with open(out, "w") as f:
        for k in range(steps):
            v = [((k * 7 + j * 3) % 11 - 5) * 0.01 for j in range(6)]
            plant.fmu.setReal(v_ref, v)
            plant.fmu.doStep(k * H, H)
            f.write(",".join(repr(x) for x in plant.fmu.getReal(p_ref)) + "\n")
    ok(steps=steps)


def cmd_state(path):
    """Get/set and serialize/deserialize the FMU state: the continuation must be identical."""
    a = Slave(path, "a")
    refs = a.refs(P_MIC)
    t = 0.0

    def run(slave, t0, n):
        out = []
        for k in range(n):
            slave.fmu.doStep(t0 + k * H, H)
            out.append(slave.fmu.getReal(refs))
        return out

    run(a, t, 1000)
    t = 1000 * H
    state = a.fmu.getFMUstate()
    blob = a.fmu.serializeFMUstate(state)
    first = run(a, t, 500)
    a.fmu.setFMUstate(state)
    again = run(a, t, 500)
    b = Slave(path, "b")
    restored = b.fmu.deSerializeFMUstate(blob)
    b.fmu.setFMUstate(restored)
    other = run(b, t, 500)
    a.fmu.freeFMUstate(state)
    b.fmu.freeFMUstate(restored)
    figures = dict(serialized_bytes=len(blob))
    if first != again:
        fail("get/set FMU state does not continue identically", **figures)
    if first != other:
        fail("serialize/deserialize does not continue identically", **figures)
    ok(**figures)


def main():
    cmd, args = sys.argv[1], sys.argv[2:]
    if cmd == "validate":
        cmd_validate(args)
    elif cmd == "open_loop":
        cmd_open_loop(args[0], float(args[1]))
    elif cmd == "closed_loop":
        cmd_closed_loop(args[0], args[1], float(args[2]))
    elif cmd == "plant_trace":
        cmd_plant_trace(args[0], int(args[1]), args[2])
    elif cmd == "state":
        cmd_state(args[0])
    else:
        fail(f"unknown command {cmd}")


if __name__ == "__main__":
    main()
