#!/usr/bin/env bash
# Usage: scripts/leader_kill_campaign.sh BIN OUT
# In-process campaign of leader kills (docs/RELIABILITY.md): the default outdoor mission with its
# leader (agent 1) killed at t = 10, 20, ..., 150 s, on the default channel and at 30 % loss in
# bursts of 3 with tau_com = 0.3 s, the killed agent hovering or landing (on_failure). One run
# folder per case in OUT, then one line per case: channel, on_failure, kill time, success, the
# leaders, failover_s, two_leaders_s, closest pair (m), all home (s).
set -eu
BIN=$1; OUT=$2; mkdir -p "$OUT"
for ch in default lossy; do for pol in hover land; do for t in $(seq 10 10 150); do
  n=${ch}_${pol}_$t; f=$OUT/$n.yaml
  { echo "name: $n"; echo "mode: outdoor"; echo "on_failure: $pol"
    if [ "$ch" = lossy ]; then echo "channel: {loss: 0.3, burst_length: 3, tau_com: 0.3}"; fi
    echo "faults: [{t: $t, agent: 1, kind: kill}]"; } > "$f"
  "$BIN/swarmnav" run --inproc "$f" --out "$OUT/$n" > /dev/null 2>&1 || true
done; done; done
python3 - "$OUT" <<'PY'
import glob, json, os, sys
rows = []
for f in glob.glob(os.path.join(sys.argv[1], "*", "summary.json")):
    ch, pol, t = os.path.basename(os.path.dirname(f)).split("_")
    j = json.load(open(f))
    rows.append((ch, pol, int(t), j["success"], [l["id"] for l in j.get("leaders", [])],
                 [round(x, 1) if x is not None else None for x in j.get("failover_s", [])],
                 j.get("two_leaders_s"), round(j["min_distance"]["overall"], 2), j["times"]["all_home"]))
for r in sorted(rows): print(*r)
PY
