#!/bin/bash
# SPDX-License-Identifier: MIT
# The README's test command: install what is missing, build with warnings as errors,
# run every test (unit, conformance, integration) through ctest.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${RKG_BUILD_DIR:-$root/build}"
RKG_BUILD_DIR="$build" bash "$root/deploy/build.sh" -DRKG_WERROR=ON -DRKG_BUILD_TESTS=ON
ctest --test-dir "$build" --output-on-failure -j"${RKG_JOBS:-$(nproc)}" --timeout 900
