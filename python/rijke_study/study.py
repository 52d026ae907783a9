"""Runs a study: the samples on a dask.distributed cluster (a LocalCluster of single-threaded
worker processes by default, an existing scheduler, or sequentially in this process), each
finished sample written at once, the table merged, the figures drawn.

Output directory:
  spec.json         the study's spec; a rerun must give the same one (the number of samples
                    may change: sample i is the same in a study of any size)
  parts/            one JSON file per finished sample (written atomically): the study's
                    progress; a rerun computes only the samples without one
  samples.parquet   the table, one row per sample, sorted by (point, sample); rewritten
                    atomically as results arrive and at the end (samples.csv without pyarrow)
  summary.json      per sigma point: counts, fractions, median dB
  *.png             the figures (see figures.py)
"""

import json
import os
import time
from pathlib import Path

from . import runner
from .spec import SpecError, StudySpec, sample_spec

PARTS = "parts"


def _atomic_write(path, data, mode="w"):
    tmp = path.with_name(".%s.tmp%d" % (path.name, os.getpid()))
    with open(tmp, mode) as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def part_path(out, point, sample):
    return Path(out) / PARTS / ("p%03d-s%06d.json" % (point, sample))


def prepare(spec, out):
    """Creates `out` or checks that it holds the same study; writes spec.json. Returns the
    (point, sample) pairs already finished."""
    out = Path(out)
    stored = out / "spec.json"
    if stored.exists():
        try:
            old = StudySpec.from_json(json.loads(stored.read_text()))
        except (ValueError, KeyError, TypeError) as e:
            raise SpecError("%s: not a study spec (%s); use another --out" % (stored, e))
        if old.results_key() != spec.results_key():
            a, b = old.results_key(), spec.results_key()
            diff = ", ".join("%s: %s there, %s now" % (k, json.dumps(a.get(k)), json.dumps(b.get(k)))
                             for k in sorted(set(a) | set(b)) if a.get(k) != b.get(k))
            raise SpecError("%s holds a different study (%s): give the same spec to resume it, "
                            "or another --out" % (stored, diff))
    (out / PARTS).mkdir(parents=True, exist_ok=True)
    _atomic_write(stored, json.dumps(spec.to_json(), indent=1) + "\n")
    return done(spec, out)


def done(spec, out):
    """The (point, sample) pairs of `spec` with a readable part file."""
    have = set()
    for point, sample in spec.tasks():
        p = part_path(out, point, sample)
        if p.exists():
            try:
                json.loads(p.read_text())
                have.add((point, sample))
            except ValueError:
                pass  # written atomically, so only a foreign file: recompute
    return have


def merge(spec, out):
    """Writes the table of every finished sample (sorted), atomically. Returns it."""
    import pandas as pd

    out = Path(out)
    rows = [json.loads(part_path(out, j, i).read_text()) for j, i in sorted(done(spec, out))]
    # Column order from the complete rows first, so that it does not depend on which
    # sample is first.
    cols = []
    for r in sorted(rows, key=lambda r: r.get("status") != "ok"):
        cols += [c for c in r if c not in cols]
    df = pd.DataFrame(rows, columns=cols)
    try:
        import pyarrow  # noqa: F401
        tmp = out / (".samples.parquet.tmp%d" % os.getpid())
        df.to_parquet(tmp, index=False)
        os.replace(tmp, out / "samples.parquet")
    except ImportError:
        _atomic_write(out / "samples.csv", df.to_csv(index=False))
    return df


def load(out):
    """The table of a study directory."""
    import pandas as pd

    out = Path(out)
    if (out / "samples.parquet").exists():
        return pd.read_parquet(out / "samples.parquet")
    return pd.read_csv(out / "samples.csv")


def tasks(spec, rijke, fmus, todo):
    return [runner.make_task(*sample_spec(spec, j, i), rijke, fmus) for j, i in todo]


def _key(spec, task):
    ident = task["ident"]
    return "rijke-sample-%s-p%d-s%d" % (spec.digest()[:12], ident["point"], ident["sample"])


def run_study(spec, out, *, rijke=None, fmu_dir=None, workers=2, scheduler=None,
              sequential=False, client=None, on_result=None, figures=True, flush_s=5.0,
              log=print):
    """Runs the samples of `spec` not yet finished in `out`, then merges the table (and
    draws the figures). Returns the table (a pandas DataFrame).

    One of: `sequential` (in this process), `client` (an existing dask Client), `scheduler`
    (the address of a running scheduler), else a LocalCluster of `workers` single-threaded
    worker processes. `on_result(row, client)` is called after each finished sample (client
    None when sequential)."""
    rijke = runner.find_rijke(rijke)
    fmus = runner.find_fmus(fmu_dir)
    have = prepare(spec, out)
    todo = [t for t in spec.tasks() if t not in have]
    total = len(spec.tasks())
    log("study %s: %d samples x %d sigma points; %d finished before, %d to run"
        % (out, spec.samples, len(spec.points), len(have), len(todo)))
    work = tasks(spec, rijke, fmus, todo)
    state = {"n": len(have), "flushed": time.monotonic()}

    def finished(row, client):
        _atomic_write(part_path(out, row["point"], row["sample"]), json.dumps(row) + "\n")
        state["n"] += 1
        if row.get("status") != "ok":
            log("  point %d sample %d: %s" % (row["point"], row["sample"], row.get("error")))
        if time.monotonic() - state["flushed"] > flush_s:
            merge(spec, out)
            state["flushed"] = time.monotonic()
            log("  %d of %d samples" % (state["n"], total))
        if on_result is not None:
            on_result(row, client)

    if work:
        if sequential:
            for t in work:
                finished(runner.run_sample(t), None)
        else:
            _run_dask(spec, work, finished, workers=workers, scheduler=scheduler, client=client)
    df = merge(spec, out)
    if figures:
        from .figures import draw
        draw(spec, df, out)
    from .summary import summarise
    summary = summarise(spec, df)
    _atomic_write(Path(out) / "summary.json", json.dumps(summary, indent=1) + "\n")
    return df


def _run_dask(spec, work, finished, *, workers, scheduler, client):
    import logging
    from distributed import Client, LocalCluster, as_completed

    cluster = own = None
    try:
        if client is None:
            if scheduler:
                client = own = Client(scheduler)
            else:
                # Single-threaded worker processes: each runs one `rijke sample` at a time,
                # which runs the FMUs in its own process (no threads in the FMUs).
                cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                       dashboard_address=None, silence_logs=logging.ERROR)
                client = own = Client(cluster)
        futures = [client.submit(runner.run_sample, t, key=_key(spec, t)) for t in work]
        try:
            for fut in as_completed(futures):
                finished(fut.result(), client)
                fut.release()
        except BaseException:
            client.cancel(futures)
            raise
    finally:
        if own is not None:
            own.close()
        if cluster is not None:
            cluster.close()
