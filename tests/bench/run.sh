#!/bin/bash
# SPDX-License-Identifier: MIT
# Runs every benchmark (needs a Release build in ./build). Results go to $RESULTS.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
bash "$here/load_bench.sh"
