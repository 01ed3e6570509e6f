#!/usr/bin/env bash
# Debian packages cohesim needs to build, test and report (run as root, or with sudo available).
#   build:   gcc make pkg-config libhdf5-dev libsqlite3-dev libyaml-dev
#   tools:   hdf5-tools (h5dump, used by tests), sqlite3 (the README's queries), gnuplot-nox (sweep report)
#   cluster: slurmctld slurmd slurm-client munge (the SLURM backend's integration tests)
set -euo pipefail
pkgs="gcc make pkg-config libhdf5-dev hdf5-tools libsqlite3-dev sqlite3 libyaml-dev gnuplot-nox
      slurmctld slurmd slurm-client munge"
missing=""
for p in $pkgs; do dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"; done
[ -z "$missing" ] && exit 0
SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
# wait out another apt (unattended upgrades on a fresh machine)
if command -v fuser >/dev/null; then
    for _ in $(seq 60); do fuser /var/lib/dpkg/lock-frontend >/dev/null 2>&1 || break; sleep 2; done
fi
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends $missing >/dev/null
