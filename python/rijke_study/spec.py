"""The study's specification: what is varied, how much, how many samples, and the draws.

Everything here is checked before any work starts (before a cluster is started), and every
message names the bad option and value.

Draws. Sample i of a study with seed S draws from its own generator,
``numpy.random.default_rng(SeedSequence(S, spawn_key=(i,)))`` (what
``SeedSequence(S).spawn(n)[i]`` gives for any n > i): first a 8 x 12 array of standard
normals xi (one row per quantity in QUANTITIES order, one column per tube), then the plant's
noise seed. So sample i's rig does not depend on the number of samples, on the workers or on
the order in which samples finish, nor on which quantities are varied. Tube k's relative
deviation of quantity Q is ``sigma_Q * xi[Q, k]``; its value is ``nominal * (1 + d)``. At
every sigma point of a sweep, sample i uses the same xi and noise seed (common random
numbers): the curves against sigma differ by the spread alone.
"""

import hashlib
import json
import math
from dataclasses import dataclass, field

import numpy as np

# The tube quantities a study may vary: the plant FMU's per-tube parameters tube_<Q>[k].
QUANTITIES = ("Lt", "xg", "xm", "Rt", "T_us", "T_ds", "ct", "heat_gain")
N_TUBES = 12

# The limits `rijke sample` enforces (src/experiment/study.rs), checked here first.
MIN_OPEN_LOOP_S = 1.0
MIN_CLOSED_LOOP_S = 0.5
MAX_RUN_S = 600.0
MAX_NOISE_SEED = 2**31 - 1
# Which controllers close the loop (`rijke sample`'s "controllers").
CONTROLLERS = ("nominal", "own")


class SpecError(ValueError):
    """A bad study specification; the message names the option and the value."""


def _number(option, text):
    try:
        v = float(text)
    except (TypeError, ValueError):
        raise SpecError("%s %r: not a number" % (option, text)) from None
    if not math.isfinite(v):
        raise SpecError("%s %r: must be finite" % (option, text))
    return v


def parse_sigmas(items):
    """``['heat_gain=0.005', 'Lt=0.001,0.002']`` -> the sigma points, a list of
    ``{quantity: sigma}``. A list of values makes a sweep; all lists have the same length and
    a single value holds at every point."""
    if not items:
        raise SpecError("--sigma: give at least one QUANTITY=VALUE (valid quantities: %s)"
                        % ", ".join(QUANTITIES))
    lists = {}
    for item in items:
        if "=" not in item:
            raise SpecError("--sigma %r: expected QUANTITY=VALUE[,VALUE...]" % item)
        name, values = (s.strip() for s in item.split("=", 1))
        if name not in QUANTITIES:
            raise SpecError("--sigma %s: unknown quantity %r (valid: %s)"
                            % (item, name, ", ".join(QUANTITIES)))
        if name in lists:
            raise SpecError("--sigma %s: %s given twice" % (item, name))
        vals = []
        for v in values.split(","):
            s = _number("--sigma %s:" % item, v.strip())
            if s < 0:
                raise SpecError("--sigma %s: sigma must be >= 0, got %s" % (item, v.strip()))
            vals.append(s)
        lists[name] = vals
    n = max(len(v) for v in lists.values())
    for name, vals in lists.items():
        if len(vals) not in (1, n):
            raise SpecError(
                "--sigma %s: %d values, but another --sigma has %d: sweeps must have the same "
                "number of points (a single value holds at every point)" % (name, len(vals), n))
    return [{q: (v[j] if len(v) > 1 else v[0]) for q, v in lists.items()} for j in range(n)]


@dataclass(frozen=True)
class StudySpec:
    samples: int
    seed: int
    # One {quantity: sigma} per point of the sweep (one point without a sweep).
    points: tuple
    open_loop_s: float
    closed_loop_s: float
    a0_pa: tuple = (50.0, 50.0, 100.0)
    noise_rms: float = 1e-5
    # "nominal": the symmetric rig's controllers; "own": each sample designs its own.
    controllers: str = "nominal"
    version: int = field(default=1)

    def __post_init__(self):
        check(self)

    @property
    def quantities(self):
        """The quantities given a sigma (zero included), in QUANTITIES order."""
        return [q for q in QUANTITIES if any(q in p for p in self.points)]

    def to_json(self):
        return {
            "version": self.version,
            "samples": self.samples,
            "seed": self.seed,
            "points": [dict(sorted(p.items())) for p in self.points],
            "open_loop_s": self.open_loop_s,
            "closed_loop_s": self.closed_loop_s,
            "a0_pa": list(self.a0_pa),
            "noise_rms": self.noise_rms,
            # Only when not the default: a nominal study's spec.json stays as before.
            **({"controllers": self.controllers} if self.controllers != "nominal" else {}),
        }

    @classmethod
    def from_json(cls, d):
        return cls(
            samples=d["samples"],
            seed=d["seed"],
            points=tuple(dict(p) for p in d["points"]),
            open_loop_s=d["open_loop_s"],
            closed_loop_s=d["closed_loop_s"],
            a0_pa=tuple(d["a0_pa"]),
            noise_rms=d["noise_rms"],
            controllers=d.get("controllers", "nominal"),
            version=d.get("version", 1),
        )

    def results_key(self):
        """What the results depend on besides the sample index: everything but `samples`
        (sample i is the same in a study of any size)."""
        d = self.to_json()
        del d["samples"]
        return d

    def digest(self):
        return hashlib.sha256(json.dumps(self.results_key(), sort_keys=True).encode()).hexdigest()

    def tasks(self):
        """(point, sample) of every sample of the study."""
        return [(j, i) for j in range(len(self.points)) for i in range(self.samples)]


def check(spec):
    if not isinstance(spec.samples, int) or isinstance(spec.samples, bool) or spec.samples <= 0:
        raise SpecError("--samples %r: must be a positive integer" % (spec.samples,))
    if not isinstance(spec.seed, int) or isinstance(spec.seed, bool) or spec.seed < 0:
        raise SpecError("--seed %r: must be a non-negative integer" % (spec.seed,))
    if not spec.points:
        raise SpecError("--sigma: no sigma given")
    for p in spec.points:
        for q, s in p.items():
            if q not in QUANTITIES:
                raise SpecError("--sigma %s: unknown quantity %r (valid: %s)"
                                % (q, q, ", ".join(QUANTITIES)))
            if not (isinstance(s, (int, float)) and math.isfinite(s) and s >= 0):
                raise SpecError("--sigma %s=%r: sigma must be a finite number >= 0" % (q, s))
    for name, v, lo in (("--duration", spec.open_loop_s, MIN_OPEN_LOOP_S),
                        ("--closed-loop", spec.closed_loop_s, MIN_CLOSED_LOOP_S)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and lo <= v <= MAX_RUN_S):
            raise SpecError("%s %r: must be a number of seconds in [%g, %g]"
                            % (name, v, lo, MAX_RUN_S))
    if spec.open_loop_s + spec.closed_loop_s > MAX_RUN_S:
        raise SpecError("--duration + --closed-loop = %g s: at most %g s"
                        % (spec.open_loop_s + spec.closed_loop_s, MAX_RUN_S))
    if len(spec.a0_pa) != 3 or not all(math.isfinite(a) for a in spec.a0_pa):
        raise SpecError("--a0 %r: needs three finite amplitudes (cos 5, sin 5, cos 6; Pa)"
                        % (spec.a0_pa,))
    if not (math.isfinite(spec.noise_rms) and spec.noise_rms >= 0):
        raise SpecError("--noise-rms %r: must be >= 0" % (spec.noise_rms,))
    if spec.controllers not in CONTROLLERS:
        raise SpecError("--controllers %r: must be one of %s"
                        % (spec.controllers, ", ".join(CONTROLLERS)))


def parse_a0(text):
    parts = text.split(",")
    if len(parts) != 3:
        raise SpecError("--a0 %r: needs three values (cos 5, sin 5, cos 6; Pa), got %d"
                        % (text, len(parts)))
    return tuple(_number("--a0", p.strip()) for p in parts)


def draws(seed, index):
    """Sample `index`'s standard normals (QUANTITIES x tubes) and noise seed."""
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(index,)))
    xi = rng.standard_normal((len(QUANTITIES), N_TUBES))
    noise_seed = int(rng.integers(1, MAX_NOISE_SEED, endpoint=True))
    return xi, noise_seed


def sample_spec(spec, point, index):
    """The JSON spec of `rijke sample` for one sample (without the FMU paths) and the
    columns that identify it in the table."""
    xi, noise_seed = draws(spec.seed, index)
    sig = spec.points[point]
    deviations = {}
    ident = {"point": point, "sample": index}
    for q in spec.quantities:
        ident["sigma_" + q] = float(sig.get(q, 0.0))
    ident["noise_seed"] = noise_seed
    for qi, q in enumerate(QUANTITIES):
        s = sig.get(q, 0.0)
        if s > 0:
            d = [float(s * x) for x in xi[qi]]
            deviations[q] = d
    for q in spec.quantities:
        d = deviations.get(q, [0.0] * N_TUBES)
        for k in range(N_TUBES):
            ident["dev_%s_%d" % (q, k + 1)] = d[k]
    rijke = {
        "deviations": deviations,
        "open_loop_s": float(spec.open_loop_s),
        "closed_loop_s": float(spec.closed_loop_s),
        "a0_pa": [float(a) for a in spec.a0_pa],
        "noise_seed": noise_seed,
        "noise_rms": float(spec.noise_rms),
    }
    if spec.controllers != "nominal":
        rijke["controllers"] = spec.controllers
    return rijke, ident
