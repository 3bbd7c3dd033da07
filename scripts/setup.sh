#!/usr/bin/env bash
# Installs the Debian packages listed in scripts/packages.d/*.txt that are missing (one package a
# line, '#' starts a comment; each part of the project adds its own file), then runs
# scripts/setup.d/*.sh (what packages alone do not give). Idempotent, and quiet when there is
# nothing to do. Needs root or sudo only when something is missing.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
mapfile -t wanted < <(cat "$here"/packages.d/*.txt | sed 's/#.*//' | tr -s ' \t' '\n' |
  sed '/^$/d' | sort -u)
missing=()
for p in "${wanted[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
# Parts that need more than packages drop a script in setup.d/ (each idempotent and quiet).
extras() {
  for s in "$here"/setup.d/*.sh; do
    [ -e "$s" ] && bash "$s"
  done
  return 0
}
if [ ${#missing[@]} -eq 0 ]; then
  extras
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo=()
if [ "$(id -u)" -ne 0 ]; then
  if ! command -v sudo >/dev/null; then
    echo "setup: not root and no sudo; install these as root: apt-get install ${missing[*]}" >&2
    exit 1
  fi
  sudo=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
# A fresh machine has no package lists yet: update first, then install, logs shown on failure.
if ! "${sudo[@]}" apt-get update -qq >"$log" 2>&1 ||
  ! "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >>"$log" 2>&1; then
  cat "$log" >&2
  echo "setup: apt-get failed (log above)" >&2
  exit 1
fi
echo "setup: done"
extras
