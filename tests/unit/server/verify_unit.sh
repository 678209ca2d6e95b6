#!/bin/bash
# SPDX-License-Identifier: MIT
# Validates the systemd unit with systemd-analyze verify; exits 77 (skip) without it.
set -uo pipefail
unit="$1"
if ! command -v systemd-analyze >/dev/null; then
  echo "SKIP: systemd-analyze is not installed"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# The unit names /usr/local/bin/rkgd; verify checks that ExecStart exists, so give it one.
mkdir -p "$work/bin"
sed "s#/usr/local/bin/rkgd#$work/bin/rkgd#g" "$unit" > "$work/rkgd.service"
printf '#!/bin/sh\n' > "$work/bin/rkgd"
chmod +x "$work/bin/rkgd"
out=$(SYSTEMD_LOG_LEVEL=warning systemd-analyze verify "$work/rkgd.service" 2>&1)
rc=$?
echo "$out"
# Without a running systemd (containers) verify may fail to connect to the manager; that is
# an environment limit, not a unit error.
if [[ $rc -ne 0 ]] && echo "$out" | grep -qiE "Failed to (connect|initialize manager)|System has not been booted"; then
  echo "SKIP: systemd-analyze cannot run here"
  exit 77
fi
if echo "$out" | grep -qi "rkgd.service"; then exit 1; fi
exit $rc
