"""Per sigma point: how many samples, the fraction stable under the study's controllers, the
fraction of each open-loop type, the dB reduction's median and spread."""

import math

# The open-loop types `rijke sample` reports (src/experiment/study.rs).
OL_TYPES = ("cos6", "spinning_m5", "standing_m5", "mixed", "decaying")


def _num(x):
    x = float(x)
    return None if math.isnan(x) else x


def summarise(spec, df):
    points = []
    for j, sigma in enumerate(spec.points):
        rows = df[df["point"] == j] if len(df) else df
        ok = rows[rows["status"] == "ok"] if len(rows) else rows
        n_ok = len(ok)
        p = {
            "point": j,
            "sigma": dict(sorted(sigma.items())),
            "samples": int(len(rows)),
            "ok": int(n_ok),
            "invalid_rig": int(len(rows) - n_ok),
        }
        if n_ok:
            p["fraction_stable"] = float(ok["cl_stable"].astype(bool).mean())
            p["fraction_open_loop"] = {t: float((ok["ol_type"] == t).mean()) for t in OL_TYPES}
            red = ok["cl_reduction_db"].astype(float)
            p["reduction_db_median"] = _num(red.median())
            p["reduction_db_p10"] = _num(red.quantile(0.1))
            p["reduction_db_p90"] = _num(red.quantile(0.9))
            if "m5_split_hz" in ok:
                p["m5_split_hz_median"] = _num(ok["m5_split_hz"].astype(float).median())
        points.append(p)
    return {"spec": spec.to_json(), "points": points}


def format_summary(summary):
    lines = []
    controllers = summary["spec"].get("controllers", "nominal")
    for p in summary["points"]:
        sig = ", ".join("%s %g" % kv for kv in p["sigma"].items())
        if not p["ok"]:
            lines.append("sigma %s: %d samples, none valid" % (sig, p["samples"]))
            continue
        ol = ", ".join("%s %.0f %%" % (t, 100 * f) for t, f in p["fraction_open_loop"].items() if f)
        lines.append("sigma %s: %d samples (%d invalid rigs); stable under the %s "
                     "controllers %.0f %%; open loop: %s; reduction at mic 3: median %.1f dB "
                     "(10-90 %%: %.1f to %.1f)"
                     % (sig, p["samples"], p["invalid_rig"], controllers,
                        100 * p["fraction_stable"], ol,
                        p["reduction_db_median"], p["reduction_db_p10"], p["reduction_db_p90"]))
    return "\n".join(lines)
