#!/usr/bin/env bash
# Benchmark, not a test (kept out of CI): `medialcad reconstruct` on a SimJEB bracket, wall time
# per stage from summary.json (time_s), median over RUNS runs, the 1-minute load average before
# each run noted. Writes reports/bench_reconstruct.csv.
#
# Usage: bash scripts/bench_reconstruct.sh [INPUT] (default tests/data/simjeb/631.obj; RUNS=3)
set -euo pipefail
cd "$(dirname "$0")/.."
input="${1:-tests/data/simjeb/631.obj}"
runs="${RUNS:-3}"
cargo build --release --quiet -p medialcad
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
loads=()
for k in $(seq 1 "$runs"); do
  loads+=("$(cut -d' ' -f1 /proc/loadavg)")
  ./target/release/medialcad reconstruct -q "$input" -o "$work/run$k" >"$work/run$k.log" 2>&1 \
    || { cat "$work/run$k.log"; exit 1; }
done
python3 - "$input" "$work" "$runs" "${loads[*]}" <<'EOF'
import json, os, statistics, sys
input_path, work, runs, loads = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4].split()
per_run = [json.load(open(os.path.join(work, f"run{k}", "summary.json"))) for k in range(1, runs + 1)]
stages = [name for name, _ in per_run[0]["time_s"]]
times = {name: [] for name in stages}
for summary in per_run:
    for name, seconds in summary["time_s"]:
        times.setdefault(name, []).append(seconds)
totals = [sum(s for _, s in summary["time_s"]) for summary in per_run]
total = statistics.median(totals)
first = per_run[0]
rows = ["stage,median_s,min_s,max_s,share_of_total,runs,input,remeshed_triangles,cage_faces,control_faces,load_1min"]
def row(name, values):
    m = statistics.median(values)
    rows.append(
        f"{name},{m:.4f},{min(values):.4f},{max(values):.4f},{m / total:.4f},{len(values)},"
        f"{input_path},{first['remeshed_triangles']},{first['cage']['faces']},{first['control_faces']},"
        f"{' '.join(loads)}"
    )
for name in stages:
    row(name, times[name])
row("total", totals)
os.makedirs("reports", exist_ok=True)
tmp = "reports/bench_reconstruct.csv.tmp"
with open(tmp, "w") as f:
    f.write("\n".join(rows) + "\n")
os.replace(tmp, "reports/bench_reconstruct.csv")
print("\n".join(rows))
EOF
