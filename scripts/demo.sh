#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build, and run the main job on the
# built-in demo scene.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh > build.log 2>&1 || { tail -40 build.log >&2; echo "build failed (build.log)" >&2; exit 1; }
ADCC=build/cli/adcc
echo
echo "== adcc scene info --scene builtin:demo"
$ADCC scene info --scene builtin:demo
echo
echo "== adcc scene check at the home configuration and at a colliding one"
DOF=$($ADCC scene info --scene builtin:demo --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["dof"])')
HOME_Q=$(python3 -c "print(','.join(['0']*$DOF))")
$ADCC scene check --scene builtin:demo --config "$HOME_Q"
