#!/usr/bin/env bash
# Speed and memory of posebudget on this machine: the micro-benchmarks
# (fits, best-fit, FK, IK, one compensation iteration, one sample) and the
# baseline study end to end: samples/s on 1 and 2 threads, peak memory at
# 10^4 and 10^5 samples (from each run's manifest.json).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh >/dev/null
build/posebudget_benchmarks --benchmark_min_time=0.3 "$@"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf '\n%-10s %-8s %12s %14s\n' samples threads samples/s peak_memory_MB
for run in "10000 1" "10000 2" "100000 1" "100000 2"; do
  set -- $run
  build/posebudget run studies/baseline.yaml --samples "$1" --threads "$2" --quiet \
    --out "$out/$1_$2" >/dev/null
  manifest="$out/$1_$2/manifest.json"
  rate=$(grep -o '"samples_per_s": [0-9.]*' "$manifest" | cut -d' ' -f2)
  memory=$(grep -o '"peak_memory_mb": [0-9.]*' "$manifest" | cut -d' ' -f2)
  printf '%-10s %-8s %12.0f %14.1f\n' "$1" "$2" "$rate" "$memory"
done

# Importing a CAD hole list: `validate` of a study whose workpiece reads
# 5 000 drill holes from CSV (scripts/generate_own_cell_holes.py: 25 rows of
# 200 at 6 mm pitch on the own-cell panel), best of 3 wall-clock runs.
holes_dir="$out/holes_5000"
mkdir -p "$holes_dir"
python3 scripts/generate_own_cell_holes.py --rows 25 --per-row 200 --pitch-mm 6 --row-pitch-mm 25 \
  --holes "$holes_dir/holes.csv" --refs "$holes_dir/refs.csv"
cat >"$holes_dir/workpiece.yaml" <<'YAML'
name: flat panel, 5000 holes from CSV
reference_holes: {csv: refs.csv, units: mm}
drill_holes: {csv: holes.csv, units: mm, normals: out_of_skin, x_axis: {project: [0, -1, 0]}}
surface: {plane: {origin_mm: [0, 0, 0], u_axis: [1, 0, 0], v_axis: [0, 1, 0]}}
YAML
sed -e "s#^workpiece: .*#workpiece: workpiece.yaml#" -e "s#\.\./configs/#$PWD/configs/#g" \
  studies/baseline.yaml >"$holes_dir/study.yaml"
best=""
for _ in 1 2 3; do
  start=$(date +%s.%N)
  build/posebudget validate "$holes_dir/study.yaml" >"$holes_dir/validate.txt"
  seconds=$(echo "$(date +%s.%N) - $start" | bc)
  if [ -z "$best" ] || [ "$(echo "$seconds < $best" | bc)" = 1 ]; then best=$seconds; fi
done
printf '\nvalidate, 5000 CSV drill holes: %.3f s (best of 3)\n' "$best"
grep '^drill_holes:' "$holes_dir/validate.txt"
