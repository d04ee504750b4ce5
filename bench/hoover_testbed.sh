#!/usr/bin/env bash
# The model's segmentation on the paper's testbed, scored against the scan's label image
# (Hoover et al. 1996, T = 0.8), side by side: default, and with --no-plane-merge. One line per
# seed and the totals; the README's "Segmentation, scored" table comes from seeds 1-12.
# Usage: bench/hoover_testbed.sh [ARTISAN_BINARY] [SEEDS...]
#   default binary build/cli/artisan, default seeds 1 2 3
set -euo pipefail
bin="${1:-build/cli/artisan}"
shift || true
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(1 2 3)
[ -x "$bin" ] || { echo "hoover_testbed: $bin: not an executable (build first)" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
correct() {  # correct EVAL_JSON: the number of correct detections
  python3 -c 'import json,sys; h=json.load(open(sys.argv[1]))["hoover"]; print(h["correct"], h["truth_regions"])' "$1"
}
total_default=0 total_off=0 total_truth=0
printf '%-6s %-18s %-18s\n' seed default --no-plane-merge
for s in "${seeds[@]}"; do
  d="$work/$s"
  "$bin" scan testbed --frames 16 --seed "$s" -o "$d" >/dev/null
  for variant in default off; do
    flags=()
    [ "$variant" = off ] && flags=(--no-plane-merge)
    "$bin" model "$d"/frame-*.pcd "${flags[@]}" --segmentation "$d/$variant.pgm" \
      -o "$d/$variant.json" >/dev/null
    "$bin" eval "$d/$variant.json" --truth testbed --labels "$d/frame-000-label.pgm" \
      --segmentation "$d/$variant.pgm" --json >"$d/$variant.eval.json"
  done
  read -r c_default truth < <(correct "$d/default.eval.json")
  read -r c_off _ < <(correct "$d/off.eval.json")
  printf '%-6s %-18s %-18s\n' "$s" "$c_default of $truth" "$c_off of $truth"
  total_default=$((total_default + c_default))
  total_off=$((total_off + c_off))
  total_truth=$((total_truth + truth))
done
printf '%-6s %-18s %-18s\n' all "$total_default of $total_truth" "$total_off of $total_truth"
