#!/bin/bash
# SPDX-License-Identifier: MIT
# Stops and removes what install.sh installed. The store (/var/lib/rkg), the config
# (/etc/rkg) and the rkg user are kept unless --purge is given.
set -euo pipefail
prefix="${PREFIX:-/usr/local}"
purge=false
[[ "${1:-}" == "--purge" ]] && purge=true
if command -v systemctl >/dev/null && [[ -d /run/systemd/system ]]; then
  systemctl disable --now rkgd 2>/dev/null || true
fi
rm -f /etc/systemd/system/rkgd.service "$prefix/bin/rkgd" "$prefix/bin/rkg"
rm -rf "$prefix/share/rkg"
if command -v systemctl >/dev/null && [[ -d /run/systemd/system ]]; then systemctl daemon-reload; fi
if $purge; then
  rm -rf /etc/rkg /var/lib/rkg
  if id rkg >/dev/null 2>&1; then userdel rkg; fi
fi
echo "rkgd uninstalled$($purge && echo ' (store, config and user purged)')"
