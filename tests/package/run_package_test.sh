#!/usr/bin/env bash
# Installs the build tree into a scratch prefix and builds a downstream project against it.
set -euo pipefail
build_dir="$1" source_dir="$2" work="$3"
rm -rf "$work" && mkdir -p "$work"
cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$source_dir/tests/package/consumer" -B "$work/consumer" -G Ninja \
  -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log"
cmake --build "$work/consumer" > "$work/build.log"
"$work/consumer/consumer" "$source_dir/configs/robot/robot.yaml"
