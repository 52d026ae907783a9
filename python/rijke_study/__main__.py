"""Command line of the study driver (`python -m rijke_study --help`)."""

import argparse
import sys
from pathlib import Path

from .spec import SpecError, StudySpec, parse_a0, parse_sigmas
from . import runner


def parser():
    p = argparse.ArgumentParser(
        prog="python -m rijke_study",
        description="Monte-Carlo study of per-tube spreads of the annular Rijke rig: each sample "
                    "runs `rijke sample` (plant + nominal modal LQG controllers through our "
                    "master; all controllers on at --duration) on a Dask cluster.",
        epilog="Quantities: Lt, xg, xm, Rt, T_us, T_ds, ct, heat_gain (relative sigma: tube k's "
               "value is nominal x (1 + sigma xi_k), xi_k standard normal). A list "
               "'heat_gain=0.001,0.005,0.02' makes a sweep. A rerun with the same spec and --out "
               "resumes.")
    p.add_argument("--samples", type=int, required=True, help="samples per sigma point")
    p.add_argument("--seed", type=int, default=1, help="study seed (default 1)")
    p.add_argument("--sigma", action="append", default=[], metavar="QUANTITY=VALUE[,VALUE...]",
                   help="relative standard deviation of a tube quantity (repeatable)")
    p.add_argument("--duration", type=float, default=10.0, metavar="SECONDS",
                   help="open loop before the controllers switch on (s; default 10)")
    p.add_argument("--closed-loop", type=float, default=3.0, metavar="SECONDS",
                   help="closed loop after the switch-on (s; default 3)")
    p.add_argument("--a0", default="50,50,100", metavar="A5C,A5S,A6C",
                   help="initial amplitudes along the unstable eigenvectors (Pa)")
    p.add_argument("--noise-rms", type=float, default=1e-5, help="grid noise RMS (m/s)")
    p.add_argument("--controllers", default="nominal", metavar="nominal|own",
                   help="the closed loop's controllers: the nominal design (default) or one "
                        "designed for each sampled rig (12-25 s more per sample)")
    p.add_argument("--out", required=True, metavar="DIR", help="output directory")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=2,
                       help="LocalCluster worker processes, one thread each (default 2)")
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="run on an existing dask.distributed scheduler")
    where.add_argument("--sequential", action="store_true",
                       help="no cluster: every sample in this process, one after the other")
    p.add_argument("--rijke", metavar="PATH",
                   help="the rijke binary (default: target/release/rijke, $RIJKE_BIN, PATH)")
    p.add_argument("--fmu-dir", metavar="DIR",
                   help="the FMI 2.0 FMUs (default: target/fmu/2.0)")
    p.add_argument("--no-figures", action="store_true", help="skip the figures")
    return p


def main(argv=None):
    p = parser()
    a = p.parse_args(argv)
    # Everything is checked before a cluster starts or a file is written.
    try:
        spec = StudySpec(samples=a.samples, seed=a.seed, points=tuple(parse_sigmas(a.sigma)),
                         open_loop_s=a.duration, closed_loop_s=a.closed_loop,
                         a0_pa=parse_a0(a.a0), noise_rms=a.noise_rms,
                         controllers=a.controllers)
        if not a.sequential and a.scheduler is None and a.workers < 1:
            raise SpecError("--workers %d: must be at least 1" % a.workers)
        runner.find_rijke(a.rijke)
        runner.find_fmus(a.fmu_dir)
    except SpecError as e:
        p.error(str(e))
    from .study import run_study
    from .summary import format_summary, summarise
    try:
        df = run_study(spec, a.out, rijke=a.rijke, fmu_dir=a.fmu_dir, workers=a.workers,
                       scheduler=a.scheduler, sequential=a.sequential,
                       figures=not a.no_figures)
    except SpecError as e:
        p.error(str(e))
    except runner.SampleFailed as e:
        print("%s: error: %s\n(the finished samples are kept in %s/parts: rerun to resume)"
              % (p.prog, e, a.out), file=sys.stderr)
        return 1
    except (OSError, TimeoutError) as e:
        if a.scheduler is None:
            raise
        print("%s: error: cannot use --scheduler %s: %s" % (p.prog, a.scheduler, e),
              file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("interrupted: the finished samples are in %s/parts; rerun the same command to "
              "resume" % a.out, file=sys.stderr)
        return 130
    print(format_summary(summarise(spec, df)))
    table = "samples.parquet" if (Path(a.out) / "samples.parquet").exists() else "samples.csv"
    print("wrote %s/%s (%d rows), summary.json%s" % (
        a.out, table, len(df), "" if a.no_figures else ", probabilities.png, reduction_db.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
