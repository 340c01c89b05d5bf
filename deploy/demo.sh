#!/usr/bin/env bash
# The main job of `deploy/dg demo`. Until the closed-loop mission exists (issue 7/9) this runs the
# most complete pipeline there is: the paper's heart mission membership changes (20 drones, +4, +6,
# -3, -4) sent over DDS by dg-ctl to a dg-paas process, which repartitions and reassigns each time.
# Everything runs on loopback in a DDS domain of its own; every process we start is stopped by PID.
set -euo pipefail
build="$1"
shape="${2:-heart}"
bin="$build/bin"
out="$build/demo/$(date +%Y%m%d-%H%M%S)"
mkdir -p "$out"
export DG_PROFILE=local DG_DOMAIN="${DG_DOMAIN:-$((150 + $$ % 80))}"

pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT

"$bin/dg-paas" --shape "$shape" >"$out/dg-paas.log" 2>&1 &
pids+=($!)
"$bin/dg-ctl" --log-level warn echo dg/formation/assignment --count 5 --timeout 60 >"$out/assignments.jsonl" &
echo_pid=$!
pids+=($echo_pid)

join() {  # join FIRST LAST X0: agents FIRST..LAST hovering in a row at x = X0
  local args=()
  for ((i = $1; i <= $2; i++)); do args+=(--id "$i" --at "$3,$(( (i - $1) * 2 - ($2 - $1) )),1.5"); done
  "$bin/dg-ctl" --log-level warn join "${args[@]}" --reason demo
}
leave() { local args=(); for i in "$@"; do args+=(--id "$i"); done; "$bin/dg-ctl" --log-level warn leave "${args[@]}" --reason demo; }

echo "deformguide demo: PAAS over DDS on '$shape' (domain $DG_DOMAIN), results in $out"
join 0 19 -7       # the initial 20
join 20 23 -12     # +4 (25 %)
join 24 29 -14     # +6
leave 3 11 17      # -3 (15 %)
leave 0 8 21 26    # -4
wait "$echo_pid" || { echo "demo: not every assignment arrived; see $out/dg-paas.log" >&2; exit 1; }

echo
printf '%-12s %-8s %-10s\n' assignment agents "r [m]"
while IFS= read -r line; do
  seq=$(sed -E 's/.*"seq":([0-9]+),"slots".*/\1/' <<<"$line")
  r=$(sed -E 's/.*"r":([0-9.e+-]+).*/\1/' <<<"$line")
  n=$(grep -o '"agent":' <<<"$line" | wc -l)
  printf '%-12s %-8s %-10.3f\n' "$seq" "$n" "$r"
done <"$out/assignments.jsonl"
echo
echo "logs: $out/dg-paas.log   assignments (JSON lines): $out/assignments.jsonl"
