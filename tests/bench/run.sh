#!/bin/bash
# SPDX-License-Identifier: MIT
# Runs every benchmark (needs a Release build in ./build). Results go under /tmp/rkg-bench-results.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
bash "$here/load_bench.sh"     # bulk load vs Virtuoso and Oxigraph, several runs of ours
bash "$here/peers_bench.sh"    # load + query mix over HTTP + writes, all engines in one run
