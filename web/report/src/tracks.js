// Where a drone is at time t, from its recorded track (10 Hz), linearly between samples. A drone
// is there only while it flies: from its first to its last sample.
const EPS = 0.051;

export function positionAt(track, t) {
  const ts = track.t;
  if (!ts.length || t < ts[0] - EPS || t > ts[ts.length - 1] + EPS) return null;
  let lo = 0, hi = ts.length - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (ts[mid] <= t) lo = mid;
    else hi = mid;
  }
  const span = ts[hi] - ts[lo];
  const a = span > 0 ? Math.min(1, Math.max(0, (t - ts[lo]) / span)) : 0;
  return [0, 1, 2].map((k) => {
    const v = [track.x, track.y, track.z][k];
    return v[lo] + a * (v[hi] - v[lo]);
  });
}

// Number of samples at or before t (how much of the trail is flown).
export function samplesUntil(track, t) {
  let n = 0;
  while (n < track.t.length && track.t[n] <= t + 1e-9) n++;
  return n;
}

export function endTime(data) {
  return Math.max(0, ...data.agents.map((a) => (a.t.length ? a.t[a.t.length - 1] : 0)));
}
