#!/usr/bin/env bash
# Installs dependencies, builds, and starts liqsphd in the foreground with its defaults:
# http://127.0.0.1:8080, data in ./var/ (SQLite queue + one folder per job), one worker.
# Extra arguments go to liqsphd (e.g. --port 9000, --config deploy/liqsphd.conf).
# Ctrl-C (or SIGTERM) drains: running jobs go back to the queue and resume on the next start.
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/build.sh
exec ./build/server/liqsphd --cases-dir cases "$@"
