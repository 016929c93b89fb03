#!/usr/bin/env bash
# Runs handrig's criterion benchmarks and writes the guide's one table of timings,
# book/src/generated/timings.md, stamped with the date, the commit and the machine.
#   bash book/bench.sh            # run every benchmark (several minutes), then write the table
#   bash book/bench.sh --no-run   # write the table from the estimates criterion last saved
# Timings vary from run to run and machine to machine: CI does not compare them.
set -euo pipefail
cd "$(dirname "$0")/.."
target="${CARGO_TARGET_DIR:-target}"
if [ "${1:-}" != "--no-run" ]; then
    for bench in static_model sweep_designs rig_pull figures; do
        cargo bench --locked --bench "$bench"
    done
fi
python3 - "$target/criterion" book/src/generated/timings.md <<'PY'
import datetime, json, os, platform, subprocess, sys

criterion, out = sys.argv[1:3]
rows = []
for d, _, fs in os.walk(criterion):
    if "estimates.json" in fs and os.path.basename(d) == "new":
        bench = json.load(open(os.path.join(d, "benchmark.json")))
        est = json.load(open(os.path.join(d, "estimates.json")))
        med = est["median"]
        lo, hi = med["confidence_interval"]["lower_bound"], med["confidence_interval"]["upper_bound"]
        thr = bench.get("throughput") or {}
        rows.append((bench["group_id"], bench.get("function_id") or "", bench.get("value_str") or "",
                     med["point_estimate"], lo, hi, thr.get("Elements")))
if not rows:
    sys.exit(f"bench: no criterion estimates under {criterion}: run `bash book/bench.sh` first")

def t(ns):
    for unit, f in (("s", 1e9), ("ms", 1e6), ("µs", 1e3)):
        if ns >= f:
            return f"{ns / f:.3g} {unit}"
    return f"{ns:.3g} ns"

git = lambda *a: subprocess.run(["git", *a], capture_output=True, text=True).stdout.strip()
commit = os.environ.get("HANDRIG_COMMIT") or git("rev-parse", "--short", "HEAD") or "unknown"
if not os.environ.get("HANDRIG_COMMIT") and git("status", "--porcelain", "--untracked-files=no"):
    commit += " with uncommitted changes"
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")),
           platform.processor()) if os.path.exists("/proc/cpuinfo") else platform.processor()
mem = ""
if os.path.exists("/proc/meminfo"):
    kb = int(next(l.split()[1] for l in open("/proc/meminfo") if l.startswith("MemTotal")))
    mem = f", {kb / 2**20:.0f} GiB"
today = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d")
lines = [
    "<!-- written by `bash book/bench.sh` from criterion's estimates; do not edit -->", "",
    f"Measured {today}, commit {commit}, on {os.cpu_count()} × {cpu}{mem} "
    f"({platform.system()} {platform.release()}); criterion medians with their 95 % intervals.", "",
    "| benchmark | median | interval | per second |", "|---|---|---|---|"]
for group, func, value, med, lo, hi, elements in sorted(rows):
    name = "/".join(x for x in (group, func, value) if x)
    rate = f"{elements / (med * 1e-9):.4g} designs/s" if elements else ""
    lines.append(f"| `{name}` | {t(med)} | {t(lo)} – {t(hi)} | {rate} |")
open(out, "w").write("\n".join(lines) + "\n")
print(f"wrote {out} ({len(rows)} benchmarks)")
PY
