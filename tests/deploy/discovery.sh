#!/usr/bin/env bash
# The 5g profile discovers through a Fast DDS discovery server, not multicast: with
# fast-discovery-server on loopback, a goal from dg-ctl reaches a dg-ctl echo and dg-latency's
# pings come back; with the server gone, the same pair never meets; without ROS_DISCOVERY_SERVER a
# 5g participant refuses to start instead of falling back to multicast.
#   discovery.sh BIN_DIR
set -euo pipefail
bin="$1"
tmp="$(mktemp -d)"
pids=()
shm_before="$(ls /dev/shm)"
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$tmp"
  # fast-discovery-server runs on domain 0 with the default transports and leaves its shared
  # memory on SIGTERM: remove what appeared during the test that nobody holds (its port files are
  # domain 0's, 7410-7419, which no other test uses). Without fuser nothing is removed.
  command -v fuser >/dev/null || return 0
  for f in /dev/shm/fastrtps_port741* /dev/shm/sem.fastrtps_port741*_mutex /dev/shm/fastrtps_[0-9a-f]*; do
    [ -e "$f" ] || continue
    grep -qxF "$(basename "$f")" <<<"$shm_before" && continue
    fuser -s "$f" 2>/dev/null || rm -f "$f"
  done
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; for f in "$tmp"/*.log; do echo "== $f"; tail -5 "$f"; done >&2; exit 1; }

free_port() { python3 -c 'import socket; s=socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
port="$(free_port)"
export DG_PROFILE=5g DG_DOMAIN=$((100 + $$ % 120)) ROS_DISCOVERY_SERVER="127.0.0.1:$port"
unset DG_MISSION_T0_NS DG_MISSION_WALL0_NS DG_TIME_SCALE

fast-discovery-server -i 0 -l 127.0.0.1 -p "$port" >"$tmp/server.log" 2>&1 &
server=$!
pids+=("$server")
sleep 1
kill -0 "$server" 2>/dev/null || fail "fast-discovery-server did not start"

# A goal through the server: dg-ctl goal returns 0 only once a reader has acknowledged it.
"$bin/dg-ctl" echo dg/mission/goal --count 1 --timeout 15 >"$tmp/echo.out" 2>"$tmp/echo.log" &
echo_pid=$!
pids+=("$echo_pid")
"$bin/dg-ctl" goal 1,2,3 >"$tmp/goal.log" 2>&1 || fail "dg-ctl goal found no reader through the server"
wait "$echo_pid" || fail "dg-ctl echo got no goal"
grep -q '"position":\[1.0,2.0,3.0\]' "$tmp/echo.out" || fail "echo printed $(cat "$tmp/echo.out")"

# Clouds both ways: dg-latency starts its echo peer with this environment (profile 5g, the server).
"$bin/dg-latency" --points 100 --samples 5 --json "$tmp/latency.json" >"$tmp/latency.log" 2>&1 ||
  fail "dg-latency over the discovery server"
python3 - "$tmp/latency.json" <<'PY' || fail "latency rows: $(cat "$tmp/latency.json")"
import json, sys
row = json.load(open(sys.argv[1]))[0]
print(f"dg-latency through the discovery server: {row}")
assert row["points"] == 100 and row["samples"] == 5 and row["lost"] == 0 and row["mismatched"] == 0
PY

# The control: the server gone, the same pair must not meet (no multicast fallback).
kill "$server"
wait "$server" 2>/dev/null || true
"$bin/dg-ctl" echo dg/mission/goal --count 1 --timeout 8 >"$tmp/echo2.out" 2>"$tmp/echo2.log" &
echo_pid=$!
pids+=("$echo_pid")
if "$bin/dg-ctl" goal 1,2,3 >"$tmp/goal2.log" 2>&1; then fail "a goal was delivered without the server"; fi
wait "$echo_pid" && fail "dg-ctl echo got a goal without the server"
[ ! -s "$tmp/echo2.out" ] || fail "echo printed $(cat "$tmp/echo2.out") without the server"

# No address at all: refuse, naming the variable, rather than discover by multicast.
if ROS_DISCOVERY_SERVER= "$bin/dg-ctl" goal 1,2,3 >"$tmp/refuse.log" 2>&1; then fail "5g started without ROS_DISCOVERY_SERVER"; fi
grep -q ROS_DISCOVERY_SERVER "$tmp/refuse.log" || fail "refusal does not name ROS_DISCOVERY_SERVER"
echo "discovery server ok (port $port, domain $DG_DOMAIN)"
