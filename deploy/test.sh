#!/bin/bash
# SPDX-License-Identifier: MIT
# The README's test command: install what is missing, build with warnings as errors,
# run every test (unit, conformance, integration) through ctest, then list what was skipped
# and why. The W3C suites are found through RKG_W3C_DIR (default ../shared/w3c beside the
# checkout); without them their tests are skipped, not failed.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${RKG_BUILD_DIR:-$root/build}"
RKG_BUILD_DIR="$build" bash "$root/deploy/build.sh" -DRKG_WERROR=ON -DRKG_BUILD_TESTS=ON
junit="$build/Testing/ctest-junit.xml"
rm -f "$junit"
status=0
ctest --test-dir "$build" --output-on-failure -j"${RKG_JOBS:-$(nproc)}" --timeout 900 \
  --output-junit "$junit" || status=$?
python3 "$root/deploy/skipped_tests.py" "$junit" || true

# The SPARQL-only variant (-DRKG_ONLY=server: no executor, drivers or robot routes) must keep
# building and serving; storage and query objects come from ccache, only server/ recompiles.
if [ "${RKG_TEST_PARTIAL:-1}" = 1 ]; then
  partial="$build-sparql-only"
  echo "== SPARQL-only build (RKG_ONLY=server) in $partial"
  if cmake -S "$root" -B "$partial" -DCMAKE_BUILD_TYPE=Release -DRKG_WERROR=ON \
      -DRKG_BUILD_TESTS=OFF -DRKG_ONLY=server >/dev/null &&
    cmake --build "$partial" -j"${RKG_JOBS:-$(nproc)}" --target rkgd rkg >/dev/null &&
    RKGD="$partial/server/rkgd" RKG="$partial/server/rkg" bash "$root/deploy/partial_smoke.sh"; then
    echo "SPARQL-only build: ok"
  else
    echo "SPARQL-only build: FAILED"
    status=1
  fi
fi
exit "$status"
