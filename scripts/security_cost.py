#!/usr/bin/env python3
"""Cost of DDS-Security on the default outdoor mission (docs/PERFORMANCE.md "DDS-Security").

For N agents, with and without security, REPEAT times each:
  - discovery: the sim's "all N agents ready in X s" (sim start to the last agent's ready, lockstep);
  - CPU: a real-time run (clock: realtime, --speed SPEED) of the same mission; the CPU time of every
    process of the run (launcher, discovery server when there is one, sim, agents: the children's
    rusage) per agent and per wall-clock second.
Usage: scripts/security_cost.py BUILD_DIR N [REPEAT] [SPEED] [DURATION]
  (run it under flock /tmp/swarmnav-cpu.lock). DURATION (s of sim time, the scenario's `duration`)
  shortens the runs; a run that ends at it is a failed mission (exit 2) and still measured.
"""
import os, re, resource, subprocess, sys, tempfile, time

build, n = sys.argv[1], int(sys.argv[2])
repeat = int(sys.argv[3]) if len(sys.argv) > 3 else 3
speed = sys.argv[4] if len(sys.argv) > 4 else "4"
duration = f"duration: {sys.argv[5]}\n" if len(sys.argv) > 5 else ""
swarmnav = os.path.join(build, "bin", "swarmnav")
work = tempfile.mkdtemp(prefix="swarmnav-security-cost-")
pki = os.path.join(work, "pki")
subprocess.run([swarmnav, "pki", "init", pki, "--swarm", "cost", "--agents", f"1-{n}"], check=True,
               stdout=subprocess.DEVNULL)
lockstep = os.path.join(work, "lockstep.yaml")
realtime = os.path.join(work, "realtime.yaml")
with open(lockstep, "w") as f:
    f.write(f"mode: outdoor\n{duration}agents:\n  count: {n}\n")
with open(realtime, "w") as f:
    f.write(f"mode: outdoor\nclock: realtime\n{duration}agents:\n  count: {n}\n")


def run(scenario, secure, out):
    args = [swarmnav, "run", scenario, "--out", out, "--force"]
    if secure:
        args += ["--secure", pki]
    if scenario == realtime:
        args += ["--speed", speed]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    p = subprocess.run(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wall = time.monotonic() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if p.returncode not in (0, 2):  # 2: the mission ran and did not succeed (e.g. cut by DURATION)
        raise SystemExit(f"run failed ({p.returncode}): {' '.join(args)}\n{p.stderr[-2000:]}")
    return wall, cpu


def ready_s(out):
    with open(os.path.join(out, "logs", "sim.log")) as f:
        m = re.search(r"all \d+ agents ready in ([0-9.]+) s", f.read())
    return float(m.group(1))


def mission_wall(out):
    with open(os.path.join(out, "logs", "sim.log")) as f:
        m = re.search(r"after ([0-9.]+) s wall", f.read())
    return float(m.group(1))


print(f"N = {n}, {repeat} runs each; load before: {open('/proc/loadavg').read().split()[:3]}")
for secure in (False, True):
    disc, cpu_rate = [], []
    for r in range(repeat):
        out = os.path.join(work, f"lockstep-{secure}-{r}")
        run(lockstep, secure, out)
        disc.append(ready_s(out))
        out = os.path.join(work, f"realtime-{secure}-{r}")
        wall, cpu = run(realtime, secure, out)
        cpu_rate.append(100.0 * cpu / wall / n)
    label = "secure" if secure else "plain "
    print(f"{label}: discovery (all ready) s: {' '.join(f'{x:.2f}' for x in disc)}; "
          f"CPU per agent (% of a core, real time x{speed}): {' '.join(f'{x:.1f}' for x in cpu_rate)}")
print(f"load after: {open('/proc/loadavg').read().split()[:3]}")
