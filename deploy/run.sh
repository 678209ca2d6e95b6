#!/bin/bash
# SPDX-License-Identifier: MIT
# The README's run command: install what is missing, build, start rkgd on its embedded
# defaults (SQLite file under ./data, 127.0.0.1:7878). Arguments go to rkgd.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${RKG_BUILD_DIR:-$root/build}"
RKG_BUILD_DIR="$build" bash "$root/deploy/build.sh" -DRKG_BUILD_TESTS=OFF
mkdir -p "$root/data"
exec "$build/server/rkgd" --db "$root/data/rkg.db" "$@"
