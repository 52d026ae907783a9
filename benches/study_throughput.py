"""Throughput of the study driver against a plain `rijke cosim` of the same run (issue 13,
item 6), measured in one script on one machine:

  * cosim: median wall time of `rijke cosim` of one sample's run (the same FMUs, the same
    start values, from `rijke sample --starts`, the same duration, the same four recorded
    variables, CSV written), over the first samples of the study and the repeats;
  * study, 1 worker and 2 workers: samples/s of `run_study` on a LocalCluster of that many
    single-threaded worker processes (started before the clock starts: a long study pays it
    once), median over the repeats, each repeat a fresh output directory and cluster.

Reports per worker core = (1-worker samples/s) x (cosim median) (target >= 0.8) and the
scaling 2 workers / 1 worker (target >= 1.7).

    .venv/bin/python benches/study_throughput.py RIJKE FMU_DIR WORK [--samples 8]
        [--repeats 3] [--duration 10] [--closed-loop 3] [--sigma heat_gain=0.005]

`cargo bench --bench study` runs it with the packaged FMUs; it prints one JSON line last.
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import time
from pathlib import Path

from rijke_study import StudySpec, parse_sigmas, run_study
from rijke_study import runner
from rijke_study.spec import sample_spec

STEP = 1.0 / 8192.0
RECORD = ["AnnularRijke.p_mic[3]", "AnnularRijke.p_m5c", "AnnularRijke.p_m5s",
          "AnnularRijke.p_m6c"]


def cosim_wall(rijke, fmus, task, stop, out):
    starts = runner.start_values(task)
    cmd = [rijke, "cosim", fmus[0], fmus[1], "--stop", repr(stop), "--step", repr(STEP),
           "--out", str(out)]
    for s in starts:
        cmd += ["--start", s]
    for r in RECORD:
        cmd += ["--record", r]
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True)
    return time.perf_counter() - t0


def study_wall(spec, workers, rijke, fmu_dir, out):
    import logging
    from distributed import Client, LocalCluster

    shutil.rmtree(out, ignore_errors=True)
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      dashboard_address=None, silence_logs=logging.ERROR) as cluster, \
            Client(cluster) as client:
        client.wait_for_workers(workers)
        t0 = time.perf_counter()
        df = run_study(spec, out, rijke=rijke, fmu_dir=fmu_dir, client=client, figures=False,
                       log=lambda *_: None)
        wall = time.perf_counter() - t0
    assert len(df) == spec.samples and (df["status"] == "ok").all(), df
    return wall


def main():
    p = argparse.ArgumentParser()
    p.add_argument("rijke")
    p.add_argument("fmu_dir")
    p.add_argument("work")
    p.add_argument("--samples", type=int, default=8)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--duration", type=float, default=10.0)
    p.add_argument("--closed-loop", type=float, default=3.0)
    p.add_argument("--sigma", action="append", default=None)
    a = p.parse_args()
    work = Path(a.work)
    work.mkdir(parents=True, exist_ok=True)
    rijke = runner.find_rijke(a.rijke)
    fmus = runner.find_fmus(a.fmu_dir)
    spec = StudySpec(samples=a.samples, seed=11, points=tuple(parse_sigmas(a.sigma or ["heat_gain=0.005"])),
                     open_loop_s=a.duration, closed_loop_s=a.closed_loop)
    stop = a.duration + a.closed_loop
    print("machine: %d cores; %d samples of %g + %g s, sigma %s; %d repeats"
          % (os.cpu_count(), a.samples, a.duration, a.closed_loop, spec.points[0], a.repeats),
          flush=True)

    cosim = []
    for i in range(min(a.samples, 4)):
        task = runner.make_task(*sample_spec(spec, 0, i), rijke, fmus)
        for _ in range(a.repeats):
            cosim.append(cosim_wall(rijke, fmus, task, stop, work / "cosim.csv"))
    t_cosim = statistics.median(cosim)
    print("rijke cosim of one sample's run: median %.3f s (%d runs, %.3f to %.3f)"
          % (t_cosim, len(cosim), min(cosim), max(cosim)), flush=True)

    rates = {}
    for workers in (1, 2):
        walls = [study_wall(spec, workers, rijke, a.fmu_dir, work / ("study%d" % workers))
                 for _ in range(a.repeats)]
        rates[workers] = a.samples / statistics.median(walls)
        print("study on %d worker%s: median %.2f s for %d samples = %.3f samples/s "
              "(walls %s)" % (workers, "s" if workers > 1 else "", statistics.median(walls),
                              a.samples, rates[workers],
                              ", ".join("%.2f" % w for w in walls)), flush=True)
    per_core = rates[1] * t_cosim
    scaling = rates[2] / rates[1]
    print("per worker core: %.2f of one rijke cosim (target >= 0.8)" % per_core)
    print("2 workers / 1 worker: %.2fx (target >= 1.7)" % scaling)
    print(json.dumps({"cores": os.cpu_count(), "samples": a.samples, "repeats": a.repeats,
                      "run_s": stop, "cosim_median_s": t_cosim,
                      "samples_per_s_1_worker": rates[1], "samples_per_s_2_workers": rates[2],
                      "per_worker_core": per_core, "scaling_2_over_1": scaling,
                      "ok": per_core >= 0.8 and scaling >= 1.7}))


if __name__ == "__main__":
    main()
