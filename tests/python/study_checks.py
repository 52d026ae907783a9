"""Checks of the study driver (python/rijke_study), driven by tests/study.rs. Each subcommand
prints one JSON object on its last line and exits non-zero when a check fails.

  equality RIJKE FMU_DIR WORK     a 6-sample study on a 2-worker LocalCluster gives exactly
                                  the table of the same study run sequentially in one
                                  process (grown from 3 to 6 samples: sample i does not
                                  depend on the study's size)
  worker_loss RIJKE FMU_DIR WORK  a worker process killed (SIGKILL) while it runs a sample:
                                  the table is complete, each sample once, and equals the
                                  sequential one
  bad_spec RIJKE FMU_DIR WORK     bad specs are refused with a message naming the value,
                                  before any work starts (no output directory, no cluster);
                                  a rerun with a different spec is refused
  resume RIJKE FMU_DIR WORK       a study killed after k samples, rerun: only the missing
                                  samples run (invocations of rijke counted), the table is
                                  the uninterrupted one; a third run runs nothing
"""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd

import rijke_study
from rijke_study import StudySpec, parse_sigmas, run_study

# Short runs: the checks are about the driver, not the physics.
OPEN_LOOP_S = 1.5
CLOSED_LOOP_S = 1.0
SIGMA = ["heat_gain=0.005"]


def fail(msg, **figures):
    print(json.dumps(dict(ok=False, error=msg, **figures), default=str))
    sys.exit(1)


def ok(**figures):
    print(json.dumps(dict(ok=True, **figures), default=str))


def spec(samples=6, seed=7, sigma=SIGMA, open_loop_s=OPEN_LOOP_S):
    return StudySpec(samples=samples, seed=seed, points=tuple(parse_sigmas(sigma)),
                     open_loop_s=open_loop_s, closed_loop_s=CLOSED_LOOP_S)


def quiet(*_):
    pass


def same_table(a, b):
    """None when equal (values, dtypes, column and row order), else the difference."""
    try:
        pd.testing.assert_frame_equal(a, b, check_exact=True)
        return None
    except AssertionError as e:
        return str(e)


def complete(df, s):
    keys = list(zip(df["point"], df["sample"]))
    want = s.tasks()
    if sorted(keys) != sorted(want):
        return "rows %s, want %s" % (sorted(keys), want)
    if len(set(keys)) != len(keys):
        return "duplicate rows: %s" % keys
    if not (df["status"] == "ok").all():
        return "failed samples: %s" % df[df["status"] != "ok"][["sample", "error"]].values
    return None


def equality(rijke, fmu_dir, work):
    from distributed import Client, LocalCluster

    work = Path(work)
    s = spec()
    t0 = time.monotonic()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        workers = len(client.scheduler_info()["workers"])
        cluster_table = run_study(s, work / "cluster", rijke=rijke, fmu_dir=fmu_dir,
                                  client=client, figures=False, log=quiet)
    t_cluster = time.monotonic() - t0
    # Sequentially, first 3 samples, then grown to 6 in the same directory.
    run_study(spec(samples=3), work / "sequential", rijke=rijke, fmu_dir=fmu_dir,
              sequential=True, figures=False, log=quiet)
    seq_table = run_study(s, work / "sequential", rijke=rijke, fmu_dir=fmu_dir,
                          sequential=True, figures=False, log=quiet)
    if workers != 2:
        fail("the LocalCluster has %d workers, not 2" % workers)
    for name, t in (("cluster", cluster_table), ("sequential", seq_table)):
        why = complete(t, s)
        if why:
            fail("%s table incomplete: %s" % (name, why))
    if cluster_table["dev_heat_gain_1"].nunique() != len(cluster_table):
        fail("the samples' rigs are not different", devs=list(cluster_table["dev_heat_gain_1"]))
    diff = same_table(cluster_table, seq_table)
    if diff:
        fail("the 2-worker table differs from the sequential one: " + diff)
    # The stored table is the returned one.
    diff = same_table(rijke_study.load(work / "cluster"), cluster_table)
    if diff:
        fail("samples.parquet differs from the returned table: " + diff)
    ok(rows=len(cluster_table), columns=len(cluster_table.columns), cluster_s=round(t_cluster, 2),
       ol_types=sorted(set(cluster_table["ol_type"])))


def worker_loss(rijke, fmu_dir, work):
    from distributed import Client, LocalCluster

    work = Path(work)
    # Longer samples, so that both workers are busy when one is killed.
    s = spec(open_loop_s=3.0)
    killed = {}

    def kill_a_busy_worker(row, client):
        if killed:
            return
        busy = {w: list(keys) for w, keys in client.processing().items() if keys}
        if not busy:
            return  # wait for the next result
        target = sorted(busy)[0]
        pid = client.run(os.getpid, workers=[target])[target]
        os.kill(pid, signal.SIGKILL)
        killed.update(worker=target, pid=pid, running=busy[target], after=row["sample"])

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        table = run_study(s, work / "cluster", rijke=rijke, fmu_dir=fmu_dir, client=client,
                          on_result=kill_a_busy_worker, figures=False, log=quiet)
    if not killed:
        fail("no worker was busy after any result: nothing was killed")
    why = complete(table, s)
    if why:
        fail("table incomplete after the worker loss: " + why, killed=killed)
    seq = run_study(s, work / "sequential", rijke=rijke, fmu_dir=fmu_dir, sequential=True,
                    figures=False, log=quiet)
    diff = same_table(table, seq)
    if diff:
        fail("the table after a worker loss differs from the sequential one: " + diff)
    ok(rows=len(table), killed=killed)


def cli(args, env=None):
    t0 = time.monotonic()
    p = subprocess.run([sys.executable, "-m", "rijke_study"] + args, capture_output=True,
                       text=True, env=env)
    return p, time.monotonic() - t0


def bad_spec(rijke, fmu_dir, work):
    work = Path(work)
    base = ["--duration", str(OPEN_LOOP_S), "--closed-loop", str(CLOSED_LOOP_S),
            "--rijke", rijke, "--fmu-dir", fmu_dir]
    cases = [
        (["--samples", "6", "--sigma", "heat_gain=-0.005"], "heat_gain=-0.005: sigma must be >= 0"),
        (["--samples", "6", "--sigma", "heat_gian=0.005"], "unknown quantity 'heat_gian'"),
        (["--samples", "6", "--sigma", "heat_gain=0.005", "--sigma", "Lt=-1e-3"],
         "Lt=-1e-3: sigma must be >= 0"),
        (["--samples", "0", "--sigma", "heat_gain=0.005"], "--samples 0: must be a positive"),
        (["--samples", "-3", "--sigma", "heat_gain=0.005"], "--samples -3: must be a positive"),
        (["--samples", "6", "--sigma", "heat_gain=abc"], "'abc': not a number"),
        (["--samples", "6", "--sigma", "heat_gain=0.001,0.01", "--sigma", "ct=0.1,0.2,0.3"],
         "same number of points"),
        (["--samples", "6", "--sigma", "heat_gain=0.005", "--duration", "0.2"],
         "--duration 0.2: must be a number of seconds"),
        (["--samples", "6"], "--sigma: give at least one"),
        (["--samples", "6", "--sigma", "heat_gain=0.005", "--workers", "0"],
         "--workers 0: must be at least 1"),
        (["--samples", "6", "--sigma", "heat_gain=0.005", "--rijke", str(work / "nothing")],
         "no such executable"),
    ]
    seen = []
    for i, (args, want) in enumerate(cases):
        out = work / ("bad%d" % i)
        p, _ = cli(base + args + ["--out", str(out)])
        if p.returncode != 2:
            fail("%s: exit status %d, want 2 (usage error)" % (args, p.returncode),
                 stdout=p.stdout, stderr=p.stderr)
        if want not in p.stderr:
            fail("%s: the message does not say %r" % (args, want), stderr=p.stderr)
        if out.exists():
            fail("%s: %s was created before the spec was checked" % (args, out))
        if "distributed" in p.stderr or "Worker" in p.stderr:
            fail("%s: a cluster was started" % args, stderr=p.stderr)
        seen.append(p.stderr.strip().splitlines()[-1])
    # The API refuses the same before anything runs.
    for kwargs, want in ((dict(samples=6, sigma=["heat_gain=-1"]), "sigma must be >= 0"),
                         (dict(samples=0), "--samples 0")):
        try:
            spec(**kwargs)
            fail("StudySpec(%s) was accepted" % kwargs)
        except rijke_study.SpecError as e:
            if want not in str(e):
                fail("StudySpec(%s): %r does not say %r" % (kwargs, str(e), want))
    # A different study in an existing directory.
    out = work / "existing"
    good = ["--samples", "1", "--sigma", SIGMA[0], "--sequential", "--no-figures",
            "--out", str(out)]
    p, _ = cli(base + good + ["--seed", "1"])
    if p.returncode != 0:
        fail("a 1-sample study failed", stderr=p.stderr)
    parts_before = sorted(os.listdir(out / "parts"))
    p, _ = cli(base + good + ["--seed", "2"])
    if p.returncode != 2 or "holds a different study (seed: 1 there, 2 now)" not in p.stderr:
        fail("a rerun with another seed was not refused clearly", code=p.returncode,
             stderr=p.stderr)
    if sorted(os.listdir(out / "parts")) != parts_before:
        fail("the refused rerun changed the results")
    seen.append(p.stderr.strip().splitlines()[-1])
    ok(cases=len(seen), messages=seen)


def resume(rijke, fmu_dir, work):
    work = Path(work)
    count = work / "invocations"
    wrapper = work / "rijke-counting"
    # Counts the invocations, slowed a little so that the study can be killed midway.
    wrapper.write_text("#!/bin/sh\necho x >> '%s'\nsleep 0.2\nexec '%s' \"$@\"\n" % (count, rijke))
    wrapper.chmod(0o755)
    n = 6
    k = 2
    args = ["--samples", str(n), "--seed", "3", "--sigma", SIGMA[0], "--duration",
            str(OPEN_LOOP_S), "--closed-loop", str(CLOSED_LOOP_S), "--rijke", str(wrapper),
            "--fmu-dir", fmu_dir, "--sequential", "--no-figures"]
    out = work / "study"
    proc = subprocess.Popen([sys.executable, "-m", "rijke_study"] + args + ["--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    parts = out / "parts"
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline:
        # Finished parts only: a part being written is a hidden temporary file.
        if parts.exists() and len([p for p in os.listdir(parts) if p.endswith(".json")]) >= k:
            break
        if proc.poll() is not None:
            fail("the study ended before it could be interrupted", stderr=proc.stderr.read())
        time.sleep(0.01)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    done_before = len([p for p in os.listdir(parts) if p.endswith(".json")])
    if not k <= done_before < n:
        fail("interrupted with %d of %d samples finished, want %d to %d"
             % (done_before, n, k, n - 1))
    time.sleep(1.0)  # let the killed run's last rijke finish (it cannot report any more)
    first_run = len(count.read_text().split())
    p = subprocess.run([sys.executable, "-m", "rijke_study"] + args + ["--out", str(out)],
                       capture_output=True, text=True)
    if p.returncode != 0:
        fail("the rerun failed", stderr=p.stderr)
    second_run = len(count.read_text().split()) - first_run
    if second_run != n - done_before:
        fail("the rerun ran rijke %d times, want %d (the %d missing samples)"
             % (second_run, n - done_before, n - done_before))
    p = subprocess.run([sys.executable, "-m", "rijke_study"] + args + ["--out", str(out)],
                       capture_output=True, text=True)
    third_run = len(count.read_text().split()) - first_run - second_run
    if p.returncode != 0 or third_run != 0:
        fail("a third run ran rijke %d times (exit %d)" % (third_run, p.returncode),
             stderr=p.stderr)
    table = rijke_study.load(out)
    s = spec(samples=n, seed=3)
    why = complete(table, s)
    if why:
        fail("resumed table incomplete: " + why)
    fresh = run_study(s, work / "fresh", rijke=rijke, fmu_dir=fmu_dir, sequential=True,
                      figures=False, log=quiet)
    diff = same_table(table, fresh)
    if diff:
        fail("the resumed table differs from an uninterrupted run: " + diff)
    ok(samples=n, finished_before_kill=done_before, first_run_invocations=first_run,
       rerun_invocations=second_run, third_run_invocations=third_run)


if __name__ == "__main__":
    cmd, rijke, fmu_dir, work = sys.argv[1:5]
    Path(work).mkdir(parents=True, exist_ok=True)
    {"equality": equality, "worker_loss": worker_loss, "bad_spec": bad_spec,
     "resume": resume}[cmd](rijke, fmu_dir, work)
