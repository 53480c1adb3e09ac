#!/usr/bin/env bash
# Installs every Debian bookworm package QuadSAG needs. Idempotent: when everything is already
# present it only runs dpkg-query and exits. Works as root or through sudo.
# Usage: tools/install-deps.sh [--with-java]   (--with-java adds a JDK so lcm-spy can decode our types)
set -euo pipefail

packages=(
  build-essential cmake pkg-config git ninja-build
  liblcm-dev liblcm-bin libglib2.0-dev
  libeigen3-dev libopencv-dev libpcl-dev libode-dev libceres-dev
  libgtest-dev libgmock-dev libbenchmark-dev libyaml-cpp-dev
  libssl-dev  # HMAC-SHA256 of the authenticated bus (libcrypto)
  nlohmann-json3-dev  # JSON read by tools/bench (Google Benchmark output)
  iproute2 util-linux procps
  nftables  # sag run --inject loss:P where the kernel has no sch_netem (tc netem)
  clang-14 libclang-rt-14-dev  # tools/fuzz/run.sh: libFuzzer and the clang sanitizer runtimes
)
if [[ "${1:-}" == "--with-java" ]]; then
  packages+=(default-jdk-headless liblcm-java)
fi

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

if [[ $(id -u) -eq 0 ]]; then
  SUDO=()
elif command -v sudo >/dev/null 2>&1; then
  SUDO=(sudo)
else
  echo "install-deps: need root or sudo to install: ${missing[*]}" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${SUDO[@]}" apt-get update -q
"${SUDO[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "install-deps: done"
