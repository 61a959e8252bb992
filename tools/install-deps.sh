#!/usr/bin/env bash
# Installs the Debian packages armsim needs (the list lives in tools/debian-packages.txt).
#
# - Nothing missing: prints one short line, exits 0.
# - Something missing, running as root: apt-get update && apt-get install -y <missing>,
#   non-interactively; exits with apt-get's status.
# - Something missing, not root: prints the exact sudo command to run and exits 1.
#
# Environment:
#   ARMSIM_EXTRA_PACKAGES  space-separated extra packages to require on top of the list
#                          (handy for testing this script, e.g. ARMSIM_EXTRA_PACKAGES=no-such-pkg).
#   ARMSIM_PACKAGES_FILE   alternative package list (default: tools/debian-packages.txt).
set -euo pipefail

script_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
list_file="${ARMSIM_PACKAGES_FILE:-${script_dir}/debian-packages.txt}"

if [[ ! -r "${list_file}" ]]; then
  echo "install-deps: cannot read package list ${list_file}" >&2
  exit 2
fi

packages=()
while IFS= read -r line || [[ -n "${line}" ]]; do
  line="${line%%#*}"                # strip comments
  for word in ${line}; do           # split on whitespace; blank lines yield nothing
    packages+=("${word}")
  done
done <"${list_file}"
for word in ${ARMSIM_EXTRA_PACKAGES:-}; do
  packages+=("${word}")
done

missing=()
for pkg in "${packages[@]}"; do
  # grep without -q reads all its input, so pipefail never sees a SIGPIPE'd dpkg-query.
  if ! dpkg-query -W -f='${Status}' "${pkg}" 2>/dev/null | grep 'install ok installed' >/dev/null; then
    missing+=("${pkg}")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages installed."
  exit 0
fi

echo "install-deps: missing packages: ${missing[*]}"
if [[ "$(id -u)" -ne 0 ]]; then
  echo "install-deps: not root; install them with:" >&2
  echo "sudo apt-get update && sudo apt-get install -y ${missing[*]}"
  exit 1
fi

export DEBIAN_FRONTEND=noninteractive
status=0
apt-get update </dev/null || status=$?
if [[ ${status} -ne 0 ]]; then
  echo "install-deps: 'apt-get update' failed (exit ${status})." >&2
  exit "${status}"
fi
apt-get install -y "${missing[@]}" </dev/null || status=$?
if [[ ${status} -ne 0 ]]; then
  echo "install-deps: 'apt-get install -y ${missing[*]}' failed (exit ${status})." >&2
  exit "${status}"
fi
echo "install-deps: installed ${missing[*]}."
