#!/usr/bin/env bash
# An authenticated bus against forged-but-valid messages: the bottle mission with a key, and
# forgeries (valid messages stamped with the sim time, no key) at 100 Hz on the state, the
# commands and the supervisor's command. Passes when the bottle is grasped and every receiver
# of each forged channel counted the forgeries as unauthenticated.
set -uo pipefail
run="$1"; keygen="$2"; scenario="$3"; log="$4"
keys="$(mktemp -d)"  # outside the checkout (the build folder is inside it)
trap 'rm -rf "$keys"' EXIT
"$keygen" "$keys/bus.key" >/dev/null || exit 1
channels=(ROBOT_STATE LEG_COMMAND ARM_COMMAND BASE_COMMAND SAG_COMMAND)
args=()
for c in "${channels[@]}"; do args+=(--inject "forge:$c@100"); done
line="$("$run" run "$scenario" --key "$keys/bus.key" "${args[@]}" --log "$log" | tail -1)"
rc=$?
echo "$line"
fail=0
[[ $rc -eq 0 ]] || { echo "FAILED: not grasped (exit $rc)"; fail=1; }
drops="$(python3 -c 'import json,sys; print(json.loads(sys.argv[1]).get("drops",""))' "$line")"
for c in "${channels[@]}"; do
  part="$(tr ';' '\n' <<<"$drops" | grep "^ *$c:")"
  if [[ "$part" != *unauthenticated* ]]; then
    echo "FAILED: no receiver of $c counted unauthenticated forgeries: '$part'"; fail=1
  fi
done
exit $fail
