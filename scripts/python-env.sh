#!/usr/bin/env bash
# Creates (once) the project's Python virtual environment with what the tests and
# benchmarks need: fmpy (FMU validation and a second master), numpy and scipy (baselines).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$here/.venv"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
if ! "$venv/bin/python" -c "import fmpy, numpy, scipy" 2>/dev/null; then
  "$venv/bin/pip" install --quiet --upgrade pip
  "$venv/bin/pip" install --quiet -r "$here/scripts/requirements.txt"
fi
echo "$venv/bin/python"
