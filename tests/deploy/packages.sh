#!/usr/bin/env bash
# The Debian packages as a drone and a ground station would get them: cpack -G DEB from this build
# into a temporary folder, then their contents, Depends and maintainer scripts read with dpkg-deb,
# and the units checked by systemd-analyze against the unpacked packages. Installs nothing.
#   packages.sh BUILD_DIR
set -euo pipefail
build="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

(cd "$build" && cpack -G DEB -B "$tmp" >"$tmp/cpack.log" 2>&1) || { cat "$tmp/cpack.log"; fail "cpack"; }
deb() { ls "$tmp"/deformguide-"$1"_*.deb; }
for p in common agent ground tools; do [ -f "$(deb $p)" ] || fail "no deformguide-$p package"; done

has() {  # has PACKAGE PATH...: each path is in the package
  local pkg="$1" list; shift
  list="$(dpkg-deb -c "$(deb "$pkg")" | awk '{print $6}' | sed 's|^\./|/|')"
  for f in "$@"; do grep -qxF "$f" <<<"$list" || fail "deformguide-$pkg lacks $f"; done
}
has common /usr/bin/dg-ctl /usr/share/deformguide/qos/local.xml /usr/share/deformguide/qos/lan.xml \
  /usr/share/deformguide/qos/5g.xml /etc/deformguide/deformguide.env /usr/lib/sysusers.d/deformguide.conf \
  /usr/share/doc/deformguide-common/deploy.md
has agent /usr/bin/dg-agent /usr/bin/dg-px4 /usr/lib/systemd/system/dg-agent@.service /usr/lib/systemd/system/dg-px4@.service
has ground /usr/bin/dg-mapper /usr/bin/dg-paas /usr/bin/dg-guidance /usr/bin/dg-record /usr/bin/dg-report /usr/bin/dg-ros2 \
  /usr/share/deformguide/report.js /usr/share/deformguide/foxglove/SceneUpdate.json \
  /usr/lib/systemd/system/dg-mapper.service /usr/lib/systemd/system/dg-paas.service \
  /usr/lib/systemd/system/dg-guidance.service /usr/lib/systemd/system/dg-record.service \
  /usr/lib/systemd/system/dg-discovery.service /usr/share/deformguide/shapes/ring.yaml
has tools /usr/bin/dg-launch /usr/bin/dg-sim /usr/bin/dg-run /usr/bin/dg-bench /usr/bin/dg-latency \
  /usr/bin/dg-netem /usr/bin/dg-netns /usr/share/deformguide/netem/dg-netns /usr/bin/dg-keys \
  /usr/share/deformguide/security/policy.yaml

# A drone needs only common + agent: the agent package must not drag in the ground or tools ones.
depends() { dpkg-deb -f "$(deb "$1")" Depends; }
for p in common agent ground tools; do
  grep -q 'libfastrtps2\.9' <<<"$(depends $p)" || fail "deformguide-$p does not depend on libfastrtps2.9: $(depends $p)"
done
grep -q 'deformguide-common (= ' <<<"$(depends agent)" || fail "agent: no deformguide-common: $(depends agent)"
grep -q 'deformguide-ground\|deformguide-tools' <<<"$(depends agent)" && fail "agent depends on ground/tools"
grep -q 'fastdds-tools' <<<"$(depends ground)" || fail "ground: no fastdds-tools (fast-discovery-server)"
grep -q 'liboctomap' <<<"$(depends ground)" || fail "ground: no liboctomap (dg-mapper): $(depends ground)"

# The settings survive an upgrade: a conffile; the service user comes with common.
dpkg-deb -e "$(deb common)" "$tmp/common.ctl"
grep -qxF /etc/deformguide/deformguide.env "$tmp/common.ctl/conffiles" || fail "env file is not a conffile"
grep -q systemd-sysusers "$tmp/common.ctl/postinst" || fail "common postinst does not create the user"

# Secured, each unit speaks as its role's identity (docs/security.md), and the env file names the
# host's keystore.
units="$tmp/root-units"
for p in agent ground; do dpkg-deb -x "$(deb $p)" "$units"; done
for unit_identity in dg-agent@.service:drone-%i dg-mapper.service:ground dg-paas.service:ground \
  dg-guidance.service:ground dg-record.service:recorder; do
  grep -qxF "Environment=DG_IDENTITY=${unit_identity#*:}" "$units/usr/lib/systemd/system/${unit_identity%%:*}" ||
    fail "${unit_identity%%:*} does not speak as ${unit_identity#*:}"
done
dpkg-deb --fsys-tarfile "$(deb common)" | tar -xOf - ./etc/deformguide/deformguide.env | grep -q '^DG_KEYSTORE=' ||
  fail "the env file has no DG_KEYSTORE"

# Every unpacked file where it will live, every dependency of the units present: systemd-analyze
# prints nothing for units it finds sound (unknown keys are only warnings, so any output fails).
root="$tmp/root"
for p in common agent ground tools; do dpkg-deb -x "$(deb $p)" "$root"; done
[ "$(readlink -f "$root/usr/bin/dg-netns")" = "$(readlink -f "$root/usr/share/deformguide/netem/dg-netns")" ] ||
  fail "dg-netns link broken"
if command -v systemd-analyze >/dev/null; then
  mkdir -p "$root/bin"
  cp /lib/systemd/system/*.target "$root/usr/lib/systemd/system/"
  cp "$(command -v fast-discovery-server)" "$root/usr/bin/"  # from fastdds-tools, not ours
  cp /bin/sh "$root/bin/sh"                                  # dg-record's ExecStart
  out="$(cd "$root/usr/lib/systemd/system" && systemd-analyze verify --root="$root" dg-agent@3.service dg-px4@3.service \
    dg-mapper.service dg-paas.service dg-guidance.service dg-record.service dg-discovery.service 2>&1)" ||
    fail "systemd-analyze: $out"
  [ -z "$out" ] || fail "systemd-analyze: $out"
fi
echo "packages ok: $(cd "$tmp" && ls *.deb | tr '\n' ' ')"
