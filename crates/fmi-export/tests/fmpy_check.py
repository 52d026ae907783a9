#!/usr/bin/env python3
"""Check the toy FMU with an independent master (fmpy).

Usage (from the workspace root):

    python3 -m venv /work/venv-fmi && /work/venv-fmi/bin/pip install fmpy
    export CARGO_TARGET_DIR=/work/target-fmi
    cargo test -p rijke-fmi2 --test layer         # writes demo_plant_modelDescription.xml
    /work/venv-fmi/bin/python crates/fmi2/tests/fmpy_check.py [OUT_DIR]

It packages the toy FMU (cargo example `package_toy`), runs fmpy's validation on it and on
the plant-like demo description, simulates it (CLI and API, with an input signal and a
variable step), compares y with the exact solution, and exercises the FMU-state
functions through fmpy's FMU2Slave. Exit code 0 = all good.
"""
import math
import os
import shutil
import subprocess
import sys
import tempfile
import zipfile

import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
TARGET = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
VENV_BIN = os.path.dirname(sys.executable)


def run(cmd, **kw):
    print("+", " ".join(cmd), flush=True)
    return subprocess.run(cmd, check=True, cwd=ROOT, **kw)


def main():
    out_dir = sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp(prefix="fmpy-check-")
    os.makedirs(out_dir, exist_ok=True)
    fmu = os.path.join(out_dir, "toy_lowpass.fmu")
    run(["cargo", "build", "-p", "rijke-fmu-toy-lowpass"])
    run(["cargo", "run", "-q", "-p", "rijke-fmu-toy-lowpass", "--example", "package_toy", "--", fmu])

    # 1. Validation (CLI, as documented; exit code = number of problems).
    res = subprocess.run([os.path.join(VENV_BIN, "fmpy"), "validate", fmu], capture_output=True, text=True)
    print(res.stdout.strip())
    assert res.returncode == 0 and "No problems found" in res.stdout, res.stdout + res.stderr
    problems = validate_fmu(fmu)
    assert problems == [], problems

    # 1b. The plant-like demo description of the layer tests (arrays, dependencies lists,
    # calculated parameter, Integer/Boolean/String parameters).
    demo_xml = os.path.join(TARGET, "tmp", "demo_plant_modelDescription.xml")
    if os.path.exists(demo_xml):
        demo = os.path.join(out_dir, "demo_plant.fmu")
        with zipfile.ZipFile(fmu) as src, zipfile.ZipFile(demo, "w") as dst:
            dst.write(demo_xml, "modelDescription.xml")
            dst.writestr("binaries/linux64/demo_plant.so", src.read("binaries/linux64/toy_lowpass.so"))
        problems = validate_fmu(demo)
        print("demo_plant description:", "No problems found." if not problems else problems)
        assert problems == [], problems
    else:
        print("note: run `cargo test -p rijke-fmi2 --test layer` first to validate the demo description")

    # 2. Simulation via the CLI with start values.
    csv = os.path.join(out_dir, "toy_out.csv")
    run([os.path.join(VENV_BIN, "fmpy"), "simulate", fmu, "--start-values", "u", "1.0", "tau", "0.5",
         "--output-file", csv])
    data = np.genfromtxt(csv, delimiter=",", names=True)
    t_end, y_end = data["time"][-1], data["y"][-1]
    assert abs(t_end - 2.0) < 1e-12, t_end
    assert abs(y_end - (1 - math.exp(-2.0 / 0.5))) < 1e-9, y_end
    assert int(data["steps"][-1]) == 200
    print(f"simulate CLI: t = {t_end}, y = {y_end:.12f} (exact {1 - math.exp(-4):.12f}), steps = {int(data['steps'][-1])}")

    # 3. Simulation via the API with an input signal (step at t = 0.5) and another step size.
    sig = np.array([(0.0, 0.0), (0.5, 0.0), (0.5, 2.0), (3.0, 2.0)], dtype=[("time", float), ("u", float)])
    r = simulate_fmu(fmu, stop_time=3.0, output_interval=0.05, input=sig, start_values={"tau": 0.25, "gain[2]": -1.0})
    y = r["y"][-1]
    assert abs(r["time"][-1] - 3.0) < 1e-9
    assert abs(y - 2.0 * (1 - math.exp(-2.5 / 0.25))) < 1e-3, y
    assert abs(r["y_gain[2]"][-1] + y) < 1e-12
    print(f"simulate API with input: y(3) = {y:.6f}, y_gain[2] = {r['y_gain[2]'][-1]:.6f}")

    # 4. FMU state through fmpy's low-level API: save, continue, restore, continue again.
    md = read_model_description(fmu)
    unzipdir = tempfile.mkdtemp(prefix="toy-unzip-")
    with zipfile.ZipFile(fmu) as z:
        z.extractall(unzipdir)
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier="toy_lowpass", instanceName="i1")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.setReal([vrs["u"]], [1.0])
    t, h = 0.0, 0.01
    for _ in range(10):
        s.doStep(t, h)
        t += h
    st = s.getFMUstate()
    blob = s.serializeFMUstate(st)

    def advance(t0):
        tt, ys = t0, []
        for _ in range(10):
            s.doStep(tt, h)
            tt += h
            ys.append(s.getReal([vrs["y"]])[0])
        return ys

    a = advance(t)
    s.setFMUstate(st)
    b = advance(t)
    st2 = s.deSerializeFMUstate(blob)
    s.setFMUstate(st2)
    c = advance(t)
    assert a == b == c, (a, b, c)
    s.freeFMUstate(st)
    s.freeFMUstate(st2)
    s.terminate()
    s.freeInstance()
    shutil.rmtree(unzipdir, ignore_errors=True)
    print(f"FMU state via fmpy: {len(blob)} bytes serialized, continuation bit-identical")
    print("fmpy check: all good")


if __name__ == "__main__":
    main()
