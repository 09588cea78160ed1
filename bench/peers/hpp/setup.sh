#!/usr/bin/env bash
# Creates a Python virtual environment holding hpp-core 9 and its dependencies as cmeel wheels
# (C++ headers, shared libraries and CMake configs under site-packages/cmeel.prefix), for the
# hpp-core peer benchmark only. Never part of the product build or of CI (.ci/run).
#
#   bench/peers/hpp/setup.sh [VENV_DIR]      # default: build/venv-hpp
#
# Prints the cmeel prefix (for CMAKE_PREFIX_PATH) on its last line. Idempotent: an existing
# venv with the pinned hpp-core is reused. The versions are pinned in requirements.txt
# (a `pip freeze` of a clean `pip install hpp-core==9.0.2`, 2025 wheels, Python 3.11).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
venv="${1:-$root/build/venv-hpp}"
python="${PYTHON:-python3}"

if [[ ! -x "$venv/bin/python" ]]; then
  echo "setup.sh: creating $venv" >&2
  "$python" -m venv "$venv"
fi
if ! "$venv/bin/python" -c 'import importlib.metadata as m; assert m.version("hpp-core") == "9.0.2"' 2>/dev/null; then
  echo "setup.sh: pip install -r $here/requirements.txt (about 1.1 GB, a few minutes)" >&2
  "$venv/bin/pip" install --disable-pip-version-check -r "$here/requirements.txt" >&2
fi
"$venv/bin/python" -m cmeel cmake
