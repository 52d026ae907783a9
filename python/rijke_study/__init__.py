"""Monte-Carlo studies of asymmetric annular Rijke rigs on Dask.

    python -m rijke_study --samples N --seed S --sigma heat_gain=0.005 [--sigma Q=V ...]
        --duration SECONDS --out DIR [--workers N | --scheduler ADDRESS | --sequential]

Each sample is one `rijke sample` run (the FMUs through our master); see study.py for the
output directory and spec.py for the draws.
"""

from .spec import QUANTITIES, SpecError, StudySpec, draws, parse_sigmas, sample_spec
from .study import load, run_study
from .summary import OL_TYPES, format_summary, summarise

__all__ = ["QUANTITIES", "OL_TYPES", "SpecError", "StudySpec", "draws", "parse_sigmas",
           "sample_spec", "load", "run_study", "summarise", "format_summary"]
