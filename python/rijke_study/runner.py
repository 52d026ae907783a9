"""One sample: `rijke sample` in a subprocess (the FMUs run there, through our master, on the
worker's core), its JSON row with the sample's identifying columns in front."""

import json
import os
import shutil
import subprocess
from pathlib import Path

from .spec import SpecError

REPO = Path(__file__).resolve().parents[2]
PLANT_FMU = "AnnularRijke.fmu"
CONTROLLER_FMU = "ModalLQG.fmu"
# `rijke sample`'s exit status for a rig that is not physical (the row says why).
EXIT_INVALID_RIG = 3


class SampleFailed(RuntimeError):
    """`rijke sample` failed for a reason other than the rig (the study stops)."""


def find_rijke(path=None):
    """The `rijke` binary: `path`, $RIJKE_BIN, the repository's target/release/rijke, or
    `rijke` on PATH."""
    candidates = [path] if path else [os.environ.get("RIJKE_BIN"),
                                      str(REPO / "target" / "release" / "rijke"),
                                      shutil.which("rijke")]
    for c in candidates:
        if c and Path(c).is_file() and os.access(c, os.X_OK):
            return str(Path(c).resolve())
    if path:
        raise SpecError("--rijke %s: no such executable" % path)
    raise SpecError("cannot find the rijke binary: build it (cargo build --release) or give "
                    "--rijke PATH")


def find_fmus(fmu_dir=None):
    """Absolute paths of the FMI 2.0 plant and controller FMUs in `fmu_dir` (default: the
    repository's target/fmu/2.0, where `rijke package` writes them)."""
    d = Path(fmu_dir) if fmu_dir else REPO / "target" / "fmu" / "2.0"
    fmus = [d / PLANT_FMU, d / CONTROLLER_FMU]
    for f in fmus:
        if not f.is_file():
            raise SpecError("--fmu-dir %s: no %s there (run `rijke package`, which writes "
                            "target/fmu/2.0/)" % (d, f.name))
    return [str(f.resolve()) for f in fmus]


def make_task(rijke_spec, ident, rijke, fmus):
    spec = dict(rijke_spec, plant_fmu=fmus[0], controller_fmu=fmus[1])
    return {"rijke": rijke, "spec": spec, "ident": ident}


def run_sample(task):
    """Runs `rijke sample` on one task; the row (identifying columns, then rijke's row, then
    `error`). A rig that is not physical gives a row with status 'invalid_rig'; any other
    failure raises SampleFailed."""
    ident = task["ident"]
    proc = subprocess.run([task["rijke"], "sample", "-"], input=json.dumps(task["spec"]),
                          capture_output=True, text=True)
    lines = proc.stdout.strip().splitlines()
    if proc.returncode in (0, EXIT_INVALID_RIG) and lines:
        row = json.loads(lines[-1])
        error = row.pop("error", None)
        return dict(ident, **row, error=error)
    raise SampleFailed("rijke sample failed for point %d, sample %d (exit status %s): %s"
                       % (ident["point"], ident["sample"], proc.returncode,
                          proc.stderr.strip() or proc.stdout.strip()))


def start_values(task):
    """The start values `rijke sample` gives the FMUs for this task (`A.x=V` lines), from
    `rijke sample --starts`: what a plain `rijke cosim` of the same run needs."""
    proc = subprocess.run([task["rijke"], "sample", "--starts", "-"],
                          input=json.dumps(task["spec"]), capture_output=True, text=True)
    if proc.returncode != 0:
        raise SampleFailed("rijke sample --starts: %s" % proc.stderr.strip())
    return proc.stdout.split()
