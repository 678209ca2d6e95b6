#!/bin/bash
# SPDX-License-Identifier: MIT
# Builds rkg and installs rkgd + rkg, the ontology, the systemd unit and an example config;
# creates the rkg system user. Run as root. PREFIX (default /usr/local) and DESTDIR apply.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
prefix="${PREFIX:-/usr/local}"
dest="${DESTDIR:-}"
build="${RKG_BUILD_DIR:-$root/build}"

RKG_BUILD_DIR="$build" bash "$root/deploy/build.sh" -DRKG_BUILD_TESTS=OFF
install -d "$dest$prefix/bin" "$dest$prefix/share/rkg/ontology" "$dest/etc/rkg" "$dest/etc/systemd/system"
install -m 0755 "$build/server/rkgd" "$build/server/rkg" "$dest$prefix/bin/"
if [[ -d "$root/ontology" ]]; then
  cp -r "$root/ontology/." "$dest$prefix/share/rkg/ontology/"
fi
install -m 0644 "$root/README.md" "$dest$prefix/share/rkg/README.md"
sed "s#/usr/local/bin/rkgd#$prefix/bin/rkgd#g; s#/usr/local/share/rkg#$prefix/share/rkg#g" \
  "$root/deploy/rkgd.service" > "$dest/etc/systemd/system/rkgd.service"
chmod 0644 "$dest/etc/systemd/system/rkgd.service"
install -m 0644 "$root/deploy/rkgd.conf.example" "$dest/etc/rkg/rkgd.conf.example"
if [[ ! -e "$dest/etc/rkg/rkgd.conf" ]]; then
  install -m 0640 "$root/deploy/rkgd.conf.example" "$dest/etc/rkg/rkgd.conf"
fi
if [[ -z "$dest" ]]; then
  if ! id rkg >/dev/null 2>&1; then
    useradd --system --home-dir /var/lib/rkg --no-create-home --shell /usr/sbin/nologin rkg
  fi
  chgrp rkg /etc/rkg/rkgd.conf
  if command -v systemctl >/dev/null && [[ -d /run/systemd/system ]]; then
    systemctl daemon-reload
    echo "installed; start with: systemctl enable --now rkgd"
  fi
fi
echo "rkgd installed under $dest$prefix"
