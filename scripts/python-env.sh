#!/usr/bin/env bash
# Creates (once) the project's Python virtual environment with what the tests and
# benchmarks need: fmpy (FMU validation and a second master), numpy and scipy (baselines),
# lxml (SSP schemas), and for the study driver `rijke_study` (python/, made importable by a
# .pth file): dask/distributed, pandas, pyarrow, matplotlib.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$here/.venv"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
# The package is used in place (like `pip install -e python/`, without a build backend).
site="$("$venv/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')"
echo "$here/python" > "$site/rijke_study.pth"
if ! "$venv/bin/python" -c "import fmpy, numpy, scipy, lxml, dask, distributed, pandas, pyarrow, matplotlib, rijke_study" 2>/dev/null; then
  "$venv/bin/pip" install --quiet --upgrade pip
  "$venv/bin/pip" install --quiet -r "$here/scripts/requirements.txt"
fi
echo "$venv/bin/python"
