"""fmpy checks of the FMUs (FMI 2.0 and 3.0), driven by tests/fmpy.rs. Each subcommand prints
one JSON object with the measured figures on its last line and exits non-zero when a check
fails."""
import json
import sys

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

H = 1.0 / 8192.0


def fail(msg, **figures):
    print(json.dumps(dict(ok=False, error=msg, **figures)))
    sys.exit(1)


def ok(**figures):
    print(json.dumps(dict(ok=True, **figures)))


class Slave:
    """One FMU instance (FMI 2.0 or 3.0) driven step by step through fmpy's FMU2Slave or
    FMU3Slave. Signals are addressed by scalar name (`p_mic[3]`); for FMI 3.0 an array
    element is read and written with its array."""

    def __init__(self, path, name, start=None):
        self.md = read_model_description(path)
        self.dir = extract(path)
        self.v3 = self.md.fmiVersion.startswith("3")
        self.vars = {v.name: v for v in self.md.modelVariables}
        mid = self.md.coSimulation.modelIdentifier
        if self.v3:
            self.fmu = FMU3Slave(guid=self.md.instantiationToken, unzipDirectory=self.dir,
                                 modelIdentifier=mid, instanceName=name)
            self.fmu.instantiate()
            self.fmu.enterInitializationMode(startTime=0.0)
        else:
            self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                                 modelIdentifier=mid, instanceName=name)
            self.fmu.instantiate()
            self.fmu.setupExperiment(startTime=0.0)
            self.fmu.enterInitializationMode()
        for k, v in (start or {}).items():
            self.set_scalar(k, v)
        self.fmu.exitInitializationMode()

    def _element(self, name):
        """FMI 3.0: the variable and element index of the scalar `name`."""
        if name in self.vars:
            return self.vars[name], None
        base, idx = name[:-1].split("[")
        return self.vars[base], int(idx) - 1

    def _array(self, names):
        """FMI 3.0: the one array variable holding the scalars `names` (in order)."""
        base = {n.split("[")[0] for n in names}
        if len(base) != 1 or not names[0].endswith("]"):
            return None
        var = self.vars[base.pop()]
        idx = [int(n.split("[")[1][:-1]) - 1 for n in names]
        return var, idx

    def get(self, names):
        """Float values of the scalars `names` (FMI 3.0: each variable read once, whole)."""
        if not self.v3:
            return self.fmu.getReal([self.vars[n].valueReference for n in names])
        cache = {}
        out = []
        for n in names:
            var, idx = self._element(n)
            if var.name not in cache:
                count = int(var.dimensions[0].start) if var.dimensions else 1
                cache[var.name] = self.fmu.getFloat64([var.valueReference], nValues=count)
            out.append(cache[var.name][idx or 0])
        return out

    def set(self, names, values):
        """Set the float scalars `names` (FMI 3.0: whole arrays, in element order)."""
        if not self.v3:
            self.fmu.setReal([self.vars[n].valueReference for n in names], list(values))
            return
        arr = self._array(names)
        if arr:
            var, idx = arr
            if idx != list(range(len(idx))) or len(idx) != int(var.dimensions[0].start):
                raise ValueError("only whole arrays in element order")
            self.fmu.setFloat64([var.valueReference], list(values))
        else:
            self.fmu.setFloat64([self.vars[n].valueReference for n in names], list(values))

    def set_scalar(self, name, value):
        var = self.vars[name]
        vr = [var.valueReference]
        t = var.type
        if t == "Boolean":
            self.fmu.setBoolean(vr, [bool(value)])
        elif t in ("Integer", "Int32"):
            (self.fmu.setInt32 if self.v3 else self.fmu.setInteger)(vr, [int(value)])
        else:
            (self.fmu.setFloat64 if self.v3 else self.fmu.setReal)(vr, [float(value)])

    def step(self, t, h):
        self.fmu.doStep(t, h)

    def get_state(self):
        return self.fmu.getFMUState() if self.v3 else self.fmu.getFMUstate()

    def set_state(self, s):
        (self.fmu.setFMUState if self.v3 else self.fmu.setFMUstate)(s)

    def free_state(self, s):
        (self.fmu.freeFMUState if self.v3 else self.fmu.freeFMUstate)(s)

    def serialize(self, s):
        return (self.fmu.serializeFMUState if self.v3 else self.fmu.serializeFMUstate)(s)

    def deserialize(self, blob):
        return (self.fmu.deserializeFMUState if self.v3 else self.fmu.deSerializeFMUstate)(blob)

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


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
    v3 = read_model_description(path).fmiVersion.startswith("3")
    res = simulate_fmu(path, stop_time=stop, output_interval=H,
                       output=["p_mic" if v3 else "p_mic[3]", "p_m5c", "p_m5s", "p_m6c"])
    t = res["time"]
    p3 = res["p_mic"][:, 2] if v3 else res["p_mic[3]"]
    last = t >= stop - 1.0
    prev = (t >= stop - 2.0) & (t < stop - 1.0)
    amp = {m: float(np.max(np.abs(res[m][last]))) for m in ("p_m5c", "p_m5s", "p_m6c")}
    amp_prev = float(np.max(np.abs(res["p_m6c"][prev])))
    f_peak, _ = spectrum_peak(p3[last], H)
    figures = dict(amplitude_last_second=amp, cos6_previous_second=amp_prev, peak_hz=f_peak,
                   initial_cos6=float(abs(res["p_m6c"][0])), fmi_version="3.0" if v3 else "2.0")
    limit = max(amp.values())
    if limit < 300.0:
        fail("no saturated limit cycle", **figures)
    if abs(amp["p_m6c"] - amp_prev) > 0.02 * amp["p_m6c"]:
        fail("amplitude still changing: not a limit cycle", **figures)
    if not 555.0 < f_peak < 565.0:
        fail("limit cycle not near 560 Hz", **figures)
    ok(**figures)


def closed_loop(plant, ctrl, n, record=None):
    """The master's Jacobi scheme: exchange at t (outputs read, inputs set), step both."""
    t = 0.0
    for k in range(n):
        p = plant.get(P_MIC)
        v = ctrl.get(V_ACT)
        ctrl.set(P_MIC, p)
        plant.set(V_ACT, v)
        plant.step(t, H)
        ctrl.step(t, H)
        t = (k + 1) * H
        if record is not None:
            record(k)


def cmd_closed_loop(plant_path, ctrl_path, stop):
    plant = Slave(plant_path, "plant")
    ctrl = Slave(ctrl_path, "controller")
    n = int(round(stop / H))
    p3 = np.empty(n)

    def record(k):
        p3[k] = plant.get(["p_mic[3]"])[0]

    closed_loop(plant, ctrl, n, record)
    first = float(np.max(np.abs(p3[: int(0.05 / H)])))
    last = float(np.max(np.abs(p3[-int(0.5 / H):])))
    figures = dict(peak_first_50ms=first, peak_last_500ms=last,
                   ratio_db=20 * np.log10(last / first),
                   fmi_versions=[plant.md.fmiVersion, ctrl.md.fmiVersion])
    for s_ in (plant, ctrl):
        s_.close()
    if not last < 1e-2 * first:
        fail("the oscillation does not decay under control", **figures)
    ok(**figures)


def cmd_closed_loop_trace(plant_path, ctrl_path, starts_json, stop, out):
    """The closed loop with start values `{"AnnularRijke": {...}, "ModalLQG": {...}}`; writes
    time, p_mic[3] and the plant's modal pressures at every communication point with repr()
    (the master's recording: the exchange, then the values at t = 0, H, ...)."""
    starts = json.loads(starts_json)
    plant = Slave(plant_path, "AnnularRijke", starts.get("AnnularRijke"))
    ctrl = Slave(ctrl_path, "ModalLQG", starts.get("ModalLQG"))
    names = ["p_mic[3]", "p_m5c", "p_m5s", "p_m6c"]
    n = int(round(stop / H))
    rows = [[0.0] + plant.get(names)]

    def record(k):
        rows.append([(k + 1) * H] + plant.get(names))

    closed_loop(plant, ctrl, n, record)
    with open(out, "w") as f:
        for r in rows[:-1]:
            f.write(",".join(repr(float(x)) for x in r) + "\n")
    for s_ in (plant, ctrl):
        s_.close()
    ok(rows=len(rows) - 1, fmi_versions=[plant.md.fmiVersion, ctrl.md.fmiVersion])


def cmd_plant_trace(path, steps, out):
    """Steps the plant with a deterministic voltage sequence; writes p_mic with repr()."""
    plant = Slave(path, "plant")
    with open(out, "w") as f:
        for k in range(steps):
            v = [((k * 7 + j * 3) % 11 - 5) * 0.01 for j in range(6)]
            plant.set(V_ACT, v)
            plant.step(k * H, H)
            f.write(",".join(repr(x) for x in plant.get(P_MIC)) + "\n")
    ok(steps=steps)


def cmd_state(path):
    """Get/set and serialize/deserialize the FMU state: the continuation must be identical."""
    a = Slave(path, "a")
    outs = [v.name for v in a.md.modelVariables if v.causality == "output"
            and v.type in ("Real", "Float64")]
    t = 0.0

    def read(slave):
        if slave.v3:
            vrs = [slave.vars[o].valueReference for o in outs]
            n = sum(int(slave.vars[o].dimensions[0].start) if slave.vars[o].dimensions else 1
                    for o in outs)
            return list(slave.fmu.getFloat64(vrs, nValues=n))
        return slave.get(outs)

    def run(slave, t0, n):
        out = []
        for k in range(n):
            slave.step(t0 + k * H, H)
            out.append(read(slave))
        return out

    run(a, t, 1000)
    t = 1000 * H
    state = a.get_state()
    blob = a.serialize(state)
    first = run(a, t, 500)
    a.set_state(state)
    again = run(a, t, 500)
    b = Slave(path, "b")
    restored = b.deserialize(blob)
    b.set_state(restored)
    other = run(b, t, 500)
    a.free_state(state)
    b.free_state(restored)
    figures = dict(serialized_bytes=len(blob), fmi_version=a.md.fmiVersion)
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
    elif cmd == "closed_loop_trace":
        cmd_closed_loop_trace(args[0], args[1], args[2], float(args[3]), args[4])
    elif cmd == "plant_trace":
        cmd_plant_trace(args[0], int(args[1]), args[2])
    elif cmd == "state":
        cmd_state(args[0])
    else:
        fail(f"unknown command {cmd}")


if __name__ == "__main__":
    main()
