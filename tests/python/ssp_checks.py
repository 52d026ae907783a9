"""fmpy and lxml checks of the SSP package and of the FMI cross-check folder, driven by
tests/ssp.rs and tests/cross_check.rs. Each subcommand prints one JSON object with the
measured figures on its last line and exits non-zero when a check fails.

  validate SSP [--expect-invalid]     every .ssd/.ssv of the package against the SSP 1.0 XSDs
                                      (lxml, the schemas in fmpy's wheel), then fmpy's read_ssd;
                                      --expect-invalid: succeeds when a file is invalid
  simulate SSP SET START STOP OUT     fmpy's simulate_ssp(step_size=1/8192, parameter_set=SET,
                                      the .ssv in the package; '-': none) -> OUT.csv (time + every
                                      connector, full precision)
  cross_check DIR                     fmpy as an importing tool of DIR's FMUs, as fmpy.cross_check
                                      runs them; writes DIR/results/.../FMPy/<version>/...
"""
import json
import os
import sys
import time
import zipfile

import numpy as np

H = 1.0 / 8192.0


def fail(msg, **figures):
    print(json.dumps(dict(ok=False, error=msg, **figures)))
    sys.exit(1)


def ok(**figures):
    print(json.dumps(dict(ok=True, **figures)))


def validate(ssp, expect=None):
    from lxml import etree
    import fmpy.ssp
    from fmpy.ssp.ssd import read_ssd, read_ssv

    schema_dir = os.path.join(os.path.dirname(fmpy.ssp.__file__), "schema")
    schemas = {
        ".ssd": "SystemStructureDescription.xsd",
        ".ssv": "SystemStructureParameterValues.xsd",
    }
    files = {}
    with zipfile.ZipFile(ssp) as z:
        for name in z.namelist():
            ext = os.path.splitext(name)[1]
            if ext not in schemas:
                continue
            schema = etree.XMLSchema(file=os.path.join(schema_dir, schemas[ext]))
            try:
                valid = schema.validate(etree.fromstring(z.read(name)))
                files[name] = [str(e) for e in schema.error_log]
            except etree.XMLSyntaxError as e:
                valid, files[name] = False, [str(e)]
            if not valid:
                if expect == "--expect-invalid":
                    ok(invalid=name, errors=files[name])
                    return
                fail("%s is not valid against %s" % (name, schemas[ext]), errors=files[name])
        names = z.namelist()
    if expect == "--expect-invalid":
        fail("every file is valid", validated=sorted(files))
    # fmpy's own reader (it validates the SSD and every bound .ssv again).
    ssd = read_ssd(ssp)
    sys_ = ssd.system
    bindings = [b.source for b in sys_.parameterBindings]
    connectors = {
        c.name + "." + k.name: k.kind for c in sys_.elements for k in c.connectors
    }
    sets = {}
    for src in bindings:
        ps = read_ssv(ssp, resource=src)
        sets[src] = ps.name
    ok(
        validated=sorted(files),
        entries=names,
        connections=len(sys_.connections),
        connectors=len(connectors),
        units=sorted(u.name for u in ssd.units),
        components=[(c.name, c.source) for c in sys_.elements],
        bindings=bindings,
        parameter_sets=sets,
    )


def simulate(ssp, set_resource, start, stop, out):
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import read_ssv

    # '-': no parameter set (fmpy then runs the FMUs' defaults: it ignores the bindings).
    ps = None if set_resource == "-" else read_ssv(ssp, resource=set_resource)
    t0 = time.time()
    r = simulate_ssp(ssp, start_time=float(start), stop_time=float(stop), step_size=H,
                     parameter_set=ps)
    wall = time.time() - t0
    names = list(r.dtype.names)
    np.savetxt(out, np.column_stack([r[n] for n in names]), delimiter=",",
               header=",".join(names), comments="", fmt="%.17g")
    ok(rows=len(r), columns=names, seconds=wall, parameter_set=ps and ps.name,
       parameters=ps and len(ps.parameters))


def cross_check(repo):
    """What `python -m fmpy.cross_check --simulate` does for each FMU of the repository (that
    runner also plots each result, which needs plotly; the plot is left out), with the result
    written at full precision instead of %g, and the actual error against the reference."""
    import fmpy
    from fmpy.cross_check import validate_result
    from fmpy.util import read_csv, read_ref_opt_file

    models = {}
    fmus = os.path.join(repo, "fmus")
    for root, _, files in os.walk(fmus):
        parts = os.path.relpath(root, fmus).split(os.sep)
        if len(parts) != 6:
            continue
        fmi_version, fmi_type, platform, tool, tool_version, model = parts
        fmu = os.path.join(root, model + ".fmu")
        opt = read_ref_opt_file(os.path.join(root, model + "_ref.opt"))
        ref = read_csv(os.path.join(root, model + "_ref.csv"))
        in_path = os.path.join(root, model + "_in.csv")
        inputs = read_csv(in_path) if os.path.isfile(in_path) else None
        t0 = time.time()
        # The call of fmpy.cross_check's simulate(): no start values, no output interval
        # (fmpy takes the DefaultExperiment step, doubled while more than 1000 steps remain).
        res = fmpy.simulate_fmu(filename=fmu, validate=False, step_size=opt["StepSize"],
                                stop_time=opt["StopTime"], input=inputs,
                                output=ref.dtype.names[1:])
        wall = time.time() - t0
        problem = validate_result(result=res, reference=ref, t_start=opt["StartTime"],
                                  t_stop=opt["StopTime"])
        same_grid = len(res) == len(ref) and np.array_equal(res["time"], ref["time"])
        errors = {}
        if same_grid:
            for n in ref.dtype.names[1:]:
                err = float(np.max(np.abs(res[n] - ref[n])))
                rng = float(np.ptp(ref[n]))
                errors[n] = dict(max_abs=err, range=rng, max_rel_to_range=err / rng if rng else err)
        out_dir = os.path.join(repo, "results", fmi_version, fmi_type, platform, "FMPy",
                               fmpy.__version__, tool, tool_version, model)
        os.makedirs(out_dir, exist_ok=True)
        for f in ("passed", "failed"):
            if os.path.exists(os.path.join(out_dir, f)):
                os.remove(os.path.join(out_dir, f))
        verdict = "passed" if problem is None else "failed"
        open(os.path.join(out_dir, verdict), "w").close()
        names = list(res.dtype.names)
        np.savetxt(os.path.join(out_dir, model + "_out.csv"),
                   np.column_stack([res[n] for n in names]), delimiter=",",
                   header=",".join(names), comments="", fmt="%.17g")
        with open(os.path.join(out_dir, "ReadMe.txt"), "w") as f:
            f.write("Simulated with FMPy %s as fmpy.cross_check's runner does: simulate_fmu("
                    "validate=False, step_size=%r, stop_time=%r, input=%s_in.csv, output=the "
                    "columns of %s_ref.csv), by tests/python/ssp_checks.py cross_check.\n"
                    "Python %s\n" % (fmpy.__version__, opt["StepSize"], opt["StopTime"], model,
                                     model, sys.version.split()[0]))
        worst = max((e["max_rel_to_range"] for e in errors.values()), default=None)
        models[model] = dict(verdict=verdict, problem=problem, rows=len(res),
                             reference_rows=len(ref), same_time_grid=same_grid,
                             max_rel_to_range=worst, errors=errors, seconds=wall,
                             result_dir=out_dir)
    if not models:
        fail("no FMU found under %s" % fmus)
    bad = [m for m, v in models.items() if v["verdict"] != "passed" or not v["same_time_grid"]]
    if bad:
        fail("fmpy does not reproduce the reference of %s" % ", ".join(bad), models=models)
    ok(models=models, fmpy=fmpy.__version__)


def main():
    cmd, args = sys.argv[1], sys.argv[2:]
    {"validate": validate, "simulate": simulate, "cross_check": cross_check}[cmd](*args)


if __name__ == "__main__":
    main()
