#!/usr/bin/env sh
# Creates tests/reference/.venv-pytopo3d with stock pytopo3d 0.3.0 (MIT) for the benchmark
# tests/reference/bench_topopt_pytopo3d.py (not a test). Run once: sh tests/reference/setup_pytopo3d.sh
set -eu
here=$(cd "$(dirname "$0")" && pwd)
python3 -m venv "$here/.venv-pytopo3d"
"$here/.venv-pytopo3d/bin/python" -m pip install --quiet pytopo3d==0.3.0
"$here/.venv-pytopo3d/bin/python" -c "import pytopo3d.core.optimizer; print('pytopo3d ready')"
