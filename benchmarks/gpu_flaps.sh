#!/usr/bin/env bash
# One device call for the flap checks (issue 4): free decay at paper scale, then the start of the
# convergence series (WC4, rectangular, nu = 20, single flap), resumable in scratch/ across warm calls.
# Usage on the GPU machine: bash benchmarks/gpu_flaps.sh OUT [HDP_LIST] [MAX_WALL_S] [SIZINGS]
# STOP_AFTER_S=N stops the convergence series after N seconds (SIGTERM: the running case checkpoints at its
# current sample, so the next call resumes without repeating anything);
# FREE_DECAY=0 skips the free decay (recorded in benchmarks/results/gpu_free_decay_d0448/).
# Across machines: every call leaves the unfinished runs of the series (config, time series,
# checkpoint) in OUT/resume.tar.part-* (15 MiB pieces, what a device call brings back); a later
# machine continues them with RESUME_FROM=DIR, DIR holding those pieces (carried with the call).
# A machine taken back mid-call returns nothing, so keep calls short (STOP_AFTER_S=240) and keep the
# latest pieces: each call then risks only its own minutes.
# Each convergence run writes VTK snapshots half a period apart near its end; the H/dp 15 sized run's
# become velocity/vorticity figures (benchmarks/plot_fields.py).
set -uo pipefail
out=${1:?output folder}; hdps=${2:-10,15,20}; budget=${3:-300}; sizings=${4:-sized,experiment}
export PYTHONUNBUFFERED=1
mkdir -p "$out" scratch
if [ -n "${RESUME_FROM:-}" ]; then
  # A missing or broken piece must stop the call: the series would otherwise restart from t = 0.
  compgen -G "$RESUME_FROM/resume.tar.part-*" > /dev/null \
    || { echo "RESUME_FROM=$RESUME_FROM: no resume.tar.part-* there" >&2; exit 2; }
  cat "$RESUME_FROM"/resume.tar.part-* | tar xf - -C scratch \
    || { echo "RESUME_FROM=$RESUME_FROM: the pieces do not unpack (one missing or cut?)" >&2; exit 2; }
  echo "resumed from $RESUME_FROM: $(cd scratch && ls -d flap_wc4/*/)"
fi
nvidia-smi --query-gpu=name --format=csv,noheader | tee "$out/gpu.txt"
if [ "${FREE_DECAY:-1}" = "0" ]; then
  echo "free decay skipped (FREE_DECAY=0)" | tee "$out/free_decay.txt"
elif [ -f scratch/free_decay/checkpoint.npz ] && [ ! -f scratch/free_decay/summary.json ]; then
  python3 -m solver.cli run --resume scratch/free_decay --device cuda > "$out/free_decay.log" 2>&1
elif [ ! -f scratch/free_decay/summary.json ]; then
  rm -rf scratch/free_decay
  python3 -m solver.cli run configs/validation/free_decay.yaml --device cuda --no-progress --out scratch/free_decay \
    --set run.checkpoint_every_s=60 > "$out/free_decay.log" 2>&1
fi
[ "${FREE_DECAY:-1}" = "0" ] || python3 - scratch/free_decay/summary.json <<'PY' | tee "$out/free_decay.txt"
import json, sys
s = json.load(open(sys.argv[1]))
print(json.dumps({k: s.get(k) for k in ("particles", "steps", "wall_time_s", "device", "diverged", "natural_period_s",
                                         "period_ratio_to_estimate", "log_decrement", "damping_ratio", "time_to_one_over_e_s",
                                         "creep_ratio_to_estimate", "estimate")}))
PY
# WC4 (T = 1.8 s, 20.54 s run): snapshots at 18.64 s and 19.54 s, half a period apart.
timeout "${STOP_AFTER_S:-0}" python3 benchmarks/flap_convergence.py --wc 4 --hdp "$hdps" --sizing "$sizings" --device cuda \
  --out scratch/flap_wc4 --max-wall-s "$budget" --set "run.vtk_times_s=[18.64, 19.54]" 2>&1 | grep -v "^Module" | tee "$out/convergence.txt"
python3 benchmarks/flap_convergence.py --wc 4 --out scratch/flap_wc4 --plot-only 2>&1 | grep -v "^Module" | tail -12 >> "$out/convergence.txt"
for f in scratch/flap_wc4/sized_hdp15/vtk/particles_t*.vtk; do
  [ -f "$f" ] && python3 benchmarks/plot_fields.py "$f" "$out/fields_$(basename "$f" .vtk).png"
done
tar czf "$out/flaps.tgz" --exclude="*.npz" --exclude="*.vtk" -C scratch $(cd scratch && ls -d free_decay flap_wc4 2>/dev/null)
unfinished=$(cd scratch && for d in flap_wc4/*/; do [ -f "$d/checkpoint.npz" ] && echo "$d"; done)
if [ -n "$unfinished" ]; then
  (cd scratch && tar cf - --exclude=vtk $unfinished) | split -b 15m - "$out/resume.tar.part-"
  echo "unfinished (packed in $out/resume.tar.part-*): $unfinished"
fi
