#!/usr/bin/env bash
# Installs the Debian packages named that are not installed yet (as root, or through sudo); prints what it does.
# Shared by deploy/setup.sh (the build's packages) and deploy/fuzz.sh (clang and libFuzzer).
#   deploy/install_packages.sh PACKAGE...
set -euo pipefail
missing=()
for p in "$@"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "install_packages: installing ${missing[*]}" >&2
  sudo=""
  if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "install_packages: all present ($*)" >&2
fi
