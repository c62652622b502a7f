#!/usr/bin/env bash
# One device call: the env's speed against the batch size, `owsc evaluate` against `owsc run` on the
# sealed WC4 H/dp 15 case (same damping, same power window), and a seeded vector-env episode twice.
# Usage on the GPU machine: bash benchmarks/gpu_env.sh OUTDIR [RUN_DIR]
#   RUN_DIR: an `owsc run` of benchmarks/results/gpu_flap_wc4_seal/sized_hdp15/config.yaml on this card
#   (default: the recorded one).
set -uo pipefail
out=${1:?output folder}
run_dir=${2:-benchmarks/results/gpu_flap_wc4_seal/sized_hdp15}
mkdir -p "$out"
export PYTHONUNBUFFERED=1
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader | tee "$out/gpu.txt"
wc4="--config configs/paper/wc4.yaml --set flaps.count=1 --set pto.damping=[20]"
{
  echo "== env speed, WC4, one flap, dp 0.03 m (H/dp 4.9), control interval 0.1 s"
  python3 benchmarks/bench_env.py $wc4 --set waves.height_over_dp=4.9 --device cuda --num-envs 1,16,64,256 \
    --control-interval-s 0.1 --steps 5 --warm-phases 2 --out "$out/bench_env_dp0.03.json"
  echo "== env speed, WC4, one flap, H/dp 15 (the sweep's resolution)"
  python3 benchmarks/bench_env.py $wc4 --set waves.height_over_dp=15 --device cuda --num-envs 1,16,64 \
    --control-interval-s 0.1 --steps 3 --warm-phases 1 --out "$out/bench_env_hdp15.json"
  echo "== owsc evaluate against owsc run ($run_dir)"
  window=$(python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print(s['power_window_s'][0], s['power_window_s'][1])" "$run_dir/summary.json")
  set -- $window
  python3 -m agents.cli evaluate "$run_dir/config.yaml" --policy constant --damping 20 --warmup-s "$1" \
    --episode-s "$(python3 -c "print(round($2 - $1, 6))")" --warm-phases 1 --control-interval-s 0.1 --device cuda \
    --cache-dir "$out/cache" --out "$out/evaluate_wc4_hdp15" 2>&1 | grep -v "^Module"
  python3 - "$run_dir/summary.json" "$out/evaluate_wc4_hdp15/summary.json" <<'PY'
import json, sys
run, ev = (json.load(open(f)) for f in sys.argv[1:])
p_run, p_env = run["mean_power_w"][0], ev["mean_power_w"][0]
print(f"owsc run P_e {p_run:.4f} W/m over {run['power_window_s']}; owsc evaluate {p_env:.4f} W/m over "
      f"{ev['episodes'][0]['power_window_s']}: {100 * (p_env / p_run - 1):+.2f} %")
PY
  echo "== seeded vector-env episode, twice (fresh warm-up each)"
  python3 benchmarks/env_repeat.py "$out/repeat_a.npz" --device cuda --cache-dir "$out/cache_a"
  python3 benchmarks/env_repeat.py "$out/repeat_b.npz" --device cuda --cache-dir "$out/cache_b"
  python3 benchmarks/env_repeat.py --compare "$out/repeat_a.npz" "$out/repeat_b.npz"
} 2>&1 | tee "$out/session.txt"
rm -rf "$out/cache" "$out/cache_a" "$out/cache_b"
