"""The study's figures, written into the output directory:

  probabilities.png  probability of closed-loop stability under the study's controllers and
                     of each open-loop limit-cycle type against sigma (a bar chart for a
                     single sigma point), with 95 % Wilson intervals
  reduction_db.png   histogram of the dB reduction at microphone 3, one per sigma point
"""

import math
from pathlib import Path

from .summary import OL_TYPES


def wilson(k, n, z=1.96):
    """95 % Wilson score interval of a binomial fraction k / n."""
    if n == 0:
        return (math.nan, math.nan)
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (max(0.0, c - h), min(1.0, c + h))


def _axis(spec):
    """The swept quantity (the first whose sigma changes between points) and its values."""
    for q in spec.quantities:
        vals = [p.get(q, 0.0) for p in spec.points]
        if len(set(vals)) > 1:
            return q, vals
    q = spec.quantities[0] if spec.quantities else None
    return q, [p.get(q, 0.0) for p in spec.points] if q else [0.0] * len(spec.points)


def _label(spec):
    return ", ".join("%s %g" % (q, s) for q, s in sorted(spec.points[0].items()))


def draw(spec, df, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out)
    ok = df[df["status"] == "ok"] if len(df) else df
    q, xs = _axis(spec)
    series = [("stable (closed loop, %s controllers)" % spec.controllers,
                lambda r: r["cl_stable"].astype(bool))]
    series += [("open loop: %s" % t, (lambda t: lambda r: r["ol_type"] == t)(t)) for t in OL_TYPES]

    fig, ax = plt.subplots(figsize=(10.5, 5) if len(spec.points) > 1 else (8, 5))
    if len(spec.points) > 1:
        for name, f in series:
            ps, lo, hi = [], [], []
            for j in range(len(spec.points)):
                r = ok[ok["point"] == j]
                k, n = (int(f(r).sum()), len(r)) if len(r) else (0, 0)
                ps.append(k / n if n else math.nan)
                a, b = wilson(k, n)
                lo.append(max(0.0, ps[-1] - a))
                hi.append(max(0.0, b - ps[-1]))
            ax.errorbar(xs, ps, yerr=[lo, hi], marker="o", capsize=3, label=name)
        ax.set_xlabel("relative standard deviation sigma of %s" % q)
        if min(xs) > 0:
            ax.set_xscale("log")
        # Outside the axes: inside, it covers points wherever it goes.
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
        ax.set_title("Probabilities against sigma (%d samples per point, 95 %% Wilson intervals)"
                     % spec.samples, fontsize=10)
    else:
        names, ps, lo, hi = [], [], [], []
        n = len(ok)
        for name, f in series:
            k = int(f(ok).sum()) if n else 0
            p = k / n if n else math.nan
            a, b = wilson(k, n)
            names.append(name)
            ps.append(p)
            lo.append(max(0.0, p - a))
            hi.append(max(0.0, b - p))
        ax.bar(range(len(names)), ps, yerr=[lo, hi], capsize=3, color="tab:blue")
        ax.set_xticks(range(len(names)))
        ax.set_xticklabels(names, rotation=20, ha="right", fontsize=8)
        ax.set_title("Probabilities at sigma: %s (%d samples, 95 %% Wilson intervals)"
                     % (_label(spec), n), fontsize=10)
    ax.set_ylabel("probability")
    ax.set_ylim(-0.02, 1.02)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "probabilities.png", dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 5))
    for j, sig in enumerate(spec.points):
        r = ok[ok["point"] == j]["cl_reduction_db"].astype(float).dropna() if len(ok) else []
        if len(r) == 0:
            continue
        lab = ", ".join("%s %g" % kv for kv in sorted(sig.items()))
        ax.hist(r, bins=max(5, min(40, len(r) // 4)), histtype="step", linewidth=1.5,
                label="sigma %s (median %.1f dB, %d samples)" % (lab, r.median(), len(r)))
    ax.set_xlabel("reduction of the PSD peak at microphone 3 (dB), %s controllers"
                  % spec.controllers)
    ax.set_ylabel("samples")
    ax.set_title("Distribution of the dB reduction", fontsize=10)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "reduction_db.png", dpi=110)
    plt.close(fig)
