#!/usr/bin/env bash
# The main job of `deploy/dg demo [SCENARIO]`: an emulated formation mission as separate processes
# over DDS — dg-sim (world, vehicles, LiDAR), dg-mapper, dg-paas, dg-guidance, dg-agent (hosting
# every drone) — driven by `dg-ctl start`, which plays the scenario's shape, start, goal and
# join/leave events. Default: four drones 3.5 m wide through a 1.7 m gap (paper Fig. 1).
# Everything runs on loopback in a DDS domain of its own; every process we start is stopped by PID.
set -euo pipefail
build="$1"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
scenario="${2:-$root/deploy/scenarios/diamond4-gap1.7.yaml}"
[ -f "$scenario" ] || scenario="$root/deploy/scenarios/$scenario.yaml"
[ -f "$scenario" ] || { echo "demo: no scenario '$2' (see deploy/scenarios/)" >&2; exit 2; }
bin="$build/bin"
out="$build/demo/$(basename "$scenario" .yaml)-$(date +%Y%m%d-%H%M%S)"
mkdir -p "$out"
export DG_PROFILE=local DG_DOMAIN="${DG_DOMAIN:-$((150 + $$ % 80))}"

# Every id the scenario ever uses: the initial 0..count-1 and the joiners.
count=$(grep -oE 'count: *[0-9]+' "$scenario" | head -1 | grep -oE '[0-9]+')
last=$( (echo $((count - 1)); grep -oE 'id: *[0-9]+' "$scenario" | grep -oE '[0-9]+' || true) | sort -n | tail -1)

pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT
start() { local name=$1; shift; "$bin/$name" "$@" >"$out/$name.log" 2>&1 & pids+=($!); }

echo "deformguide demo: $(basename "$scenario") with drones 0-$last, DDS domain $DG_DOMAIN; run folder $out"
start dg-sim "$scenario"
start dg-mapper --scenario "$scenario"
start dg-paas
start dg-guidance
start dg-agent --ids "0-$last"
"$bin/dg-ctl" --log-level warn echo dg/agent/odom >"$out/odom.jsonl" & pids+=($!)
"$bin/dg-ctl" echo dg/formation/assignment >"$out/assignments.jsonl" 2>/dev/null & pids+=($!)
sleep 1
"$bin/dg-ctl" start "$scenario" 2>&1 | tee "$out/dg-ctl.log"

echo
echo "where each drone ended (last odometry):"
for ((i = 0; i <= last; i++)); do
  line=$(grep "\"agent\":$i," "$out/odom.jsonl" | tail -1 || true)
  [ -n "$line" ] && printf '  drone %-3d at %s\n' "$i" "$(sed -E 's/.*"position":\[([^]]*)\].*/\1/' <<<"$line")"
done
echo
echo "assignments published: $(wc -l <"$out/assignments.jsonl")   logs: $out/*.log   odometry: $out/odom.jsonl"
