#!/usr/bin/env bash
# Runs a command under the project's measurement lock, so that no two measurements, and no
# measurement and a build or test run through this same wrapper, share the machine's cores:
#   tools/quiet.sh bash docs/results/lavapipe/temporal/run.sh
#   tools/quiet.sh cargo build --release        # a build that must not disturb a measurement
# Waits for the lock; other processes on the machine are not stopped. SEPAO_LOCK names the lock
# file (default: sepao-measure.lock in the system's lock folder).
set -euo pipefail
[ $# -gt 0 ] || { echo "usage: tools/quiet.sh COMMAND [ARG…]" >&2; exit 2; }
lock=${SEPAO_LOCK:-/var/lock/sepao-measure.lock}
exec flock "$lock" "$@"
