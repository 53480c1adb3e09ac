#!/usr/bin/env bash
# quadsag_keygen: writes a 64-hex-digit key with mode 0600, never overwrites, refuses a path in
# a git checkout, and explains bad usage.
set -uo pipefail
keygen="$1"; repo_work="$2"
# Keys outside any checkout (the build folder is inside this one, which keygen refuses).
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
rm -rf "$repo_work"; mkdir -p "$repo_work"
fail=0
check() { if ! eval "$2"; then echo "FAILED: $1"; fail=1; else echo "ok: $1"; fi; }

out="$("$keygen" "$work/bus.key" 2>&1)"; rc=$?
check "writes a key (exit 0)" '[[ $rc -eq 0 && "$out" == *"wrote a new bus key"* ]]'
check "64 hex digits" 'grep -qE "^[0-9a-f]{64}$" "$work/bus.key"'
check "mode 0600" '[[ "$(stat -c %a "$work/bus.key")" == 600 ]]'
before="$(cat "$work/bus.key")"
out="$("$keygen" "$work/bus.key" 2>&1)"; rc=$?
check "never overwrites (exit 2)" '[[ $rc -eq 2 && "$out" == *"never overwritten"* ]]'
check "the old key is kept" '[[ "$(cat "$work/bus.key")" == "$before" ]]'
"$keygen" "$work/second.key" >/dev/null
check "keys are random" '[[ "$(cat "$work/second.key")" != "$before" ]]'
mkdir -p "$work/repo/.git" "$work/repo/configs"
out="$("$keygen" "$work/repo/configs/bus.key" 2>&1)"; rc=$?
check "refuses a path inside a git checkout" '[[ $rc -eq 2 && "$out" == *"inside the git checkout"* && ! -e "$work/repo/configs/bus.key" ]]'
out="$("$keygen" "$repo_work/bus.key" 2>&1)"; rc=$?
check "refuses the build folder of this checkout" '[[ $rc -eq 2 && "$out" == *"inside the git checkout"* ]]'
out="$("$keygen" "$work/nodir/bus.key" 2>&1)"; rc=$?
check "a missing folder is named" '[[ $rc -eq 2 && "$out" == *"no folder"* ]]'
out="$("$keygen" 2>&1)"; rc=$?
check "no FILE: usage, exit 2" '[[ $rc -eq 2 && "$out" == *"usage: quadsag_keygen FILE"* ]]'
exit $fail
