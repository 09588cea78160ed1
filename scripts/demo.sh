#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build, and run the main job on the builtin
# demo scene: compile it, check two configurations statically, then check a batch of random
# motions dynamically (each certified free or colliding along its whole length) on 2 threads.
# (The DDS daemon and a remote client batch join this demo when the service lands.)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh > build.log 2>&1 || { tail -40 build.log >&2; echo "build failed (build.log)" >&2; exit 1; }
ADCC=build/cli/adcc
echo
echo "== adcc scene info --scene builtin:demo"
$ADCC scene info --scene builtin:demo
echo
echo "== adcc scene check: the home configuration, then the arm folded down into the table"
$ADCC scene check --scene builtin:demo --config 0,0,0,0,0,0
$ADCC scene check --scene builtin:demo --config 0,1.5,1.0,0,0,0
echo
echo "== adcc check: 16 random motions, adaptive bisection, epsilon 1e-3, 2 threads"
$ADCC check --scene builtin:demo --random 16 --seed 7 --threads 2
echo
echo "== adcc check: 6 random colliding motions: the pair, where, and the certified-free prefix"
$ADCC check --scene builtin:demo --random 6 --seed 7 --colliding --threads 2
