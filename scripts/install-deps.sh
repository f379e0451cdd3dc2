#!/usr/bin/env bash
# Installs the Debian 12 packages swarmnav needs. Idempotent: does nothing when all are present.
set -euo pipefail
PKGS=(
  build-essential cmake ccache pkg-config
  libeigen3-dev libyaml-cpp-dev libspdlog-dev libfmt-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  python3 python3-numpy python3-scipy
  chromium
)
# Extra packages a caller may ask for. (chromium, above, runs the report's browser tests: `make test`
# on a fresh machine runs the same tests as CI.)
if [[ -n "${SWARMNAV_EXTRA_PKGS:-}" ]]; then
  read -r -a extra <<<"${SWARMNAV_EXTRA_PKGS}"
  PKGS+=("${extra[@]}")
fi
missing=()
for p in "${PKGS[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [[ ${#missing[@]} -eq 0 ]]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
