#!/usr/bin/env bash
# Install craterlab's build and run dependencies from Debian's packages (idempotent).
#   --with-slurm    also SLURM's daemons and client, for the SLURM backend's test against a real
#                   single-node cluster (scripts/local_slurm.sh). CI uses it; a laptop need not.
#   --with-browser  also Debian's Chromium, which the tests render the study report in
#                   (tests/test_html_report.cpp); scripts/test.sh asks for it.
set -euo pipefail
pkgs=(build-essential cmake libeigen3-dev nlohmann-json3-dev libcli11-dev libsqlite3-dev
      sqlite3 libgtest-dev python3-matplotlib)
for flag in "$@"; do
  case "$flag" in
    --with-slurm) pkgs+=(slurmctld slurmd slurm-client munge) ;;
    --with-browser) pkgs+=(chromium) ;;
    *) echo "setup: unknown option $flag (expected --with-slurm, --with-browser)" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
