#!/usr/bin/env bash
# The runs that decide what the paper grid costs, in two device calls (about 4 and 6 minutes on an H100).
#   1. The knob map on the WC4 single flap at H/dp 15 with configs/paper's DBC walls and the sealed
#      paddle: baseline, Verlet (after its step fix), H/dp 12.5 (0.58 of the cost, if within 2 %) and half
#      the speed of sound (half the steps; +0.5 % with extrapolated walls).
#   2. The same map at CFL 0.4 for every variant (--set sph.cfl=0.4): baseline, H/dp 12.5 and half the
#      speed of sound (a quarter of the steps), the cheapest settings the grid could use.
#   3. The WC4 rectangular single-flap layout through owsc sweep, calibrated (its six dampings in one
#      batch): nu = 80 stopped there when the walls stood 3 H above the still water; they stand 4 H now.
#      Then the same at CFL 0.4 (its own calibration): does CFL 0.4 hold over the dampings?
#   4. (sound, not in all) Half the speed of sound (--set sph.coef_sound=5: 57 % of the time, +0.65 % on the
#      WC4 flap at nu = 20, session 34) over the dampings: WC4's rectangular layout, then WC2's, where held
#      flaps are overtopped and c0 = 10 sqrt(g d) left the density band at nu = 40-100 (a quarter of the
#      density fluctuation margin with half the sound speed). Compare with results/grid_hdp15 and
#      results/gpu_cost_checks_h100 (c0 = 10 sqrt(g d)); about 6 minutes.
#   5. (gradient, fourtakas; not in all) One neighbour pass fewer a step, over the dampings: the density
#      gradient summed by the force pass (--set sph.density_gradient=in_force_pass) or Fourtakas' diffusion,
#      which needs no gradient (--set sph.density_diffusion=fourtakas: 17 % less time at +0.6 % on the WC4 flap
#      at nu = 20, session 32). The gradient pass is 18 % of a batch's step (RESULTS, "Where a grid batch's
#      time goes"), what the grid would need to come within 4 GPU-hours. WC4's and WC2's rectangular layouts
#      at the grid's own paddle scales (read from results/grid_hdp15/results.parquet's calibration_factor),
#      so that each row compares with the grid's row of the same case and only the scheme differs; about 4
#      minutes each.
#      WCS="4 2" (the default) picks the conditions. (schemes, not in all) The grid's own scheme, then both, on WC4's
#      layout (WCS="4" default) in one call: wall times from one card where the card is not the grid's H100 (7 minutes).
#   6. (scene, not in all) The scene's lengths in wavelengths on the same WC4 flap as 1 (issue 22's map): the paddle
#      1.5 L and 1 L from the flap (against 2), the damping zone 0.5 L after it (against 1), the zone 1 L and 0.75 L
#      long (against 1.5), with the baseline again for this machine's wall times; about 4 minutes.
#   7. (band, not in all) The run-to-run band at H/dp 15 on the GPU, which one card cannot give by repeating a
#      run (it repeats bit for bit): the grid's scheme with its time step 0.1 % shorter and longer (--set sph.cfl=0.1998,
#      0.2002, as the CPU's band at H/dp 7.5 in RESULTS, "The run-to-run band") over WCS's rectangular layouts
#      (default "4") at the grid's paddle scale; compare each with the grid's table by benchmarks/compare_tables.py,
#      the yardstick for 5's schemes; about 5 minutes.
# Usage on the GPU machine: bash benchmarks/gpu_cost_checks.sh [maps|sweep|sound|gradient|fourtakas|schemes|band|scene|all]   (default all: 1-3, about
# 10 minutes: run maps and sweep as two calls to stay inside a call's 10 minutes)
# Writes to $OUT: knob_map.tgz and knob_map_cfl0.4.tgz (maps), sweep_wc4.tgz (sweep), sweep_sound5.tgz
# (sound), sweep_gradient.tgz, sweep_fourtakas.tgz, sweep_schemes.tgz, sweep_band.tgz, knob_map_scene.tgz (scene), log.txt; no VTK, no npz files (particles, checkpoints, warm starts).
set -uo pipefail
part=${1:-all}
case $part in maps|sweep|sound|gradient|fourtakas|schemes|band|scene|all) ;; *) echo "usage: $0 [maps|sweep|sound|gradient|fourtakas|schemes|band|scene|all]" >&2; exit 2;; esac
export PYTHONUNBUFFERED=1
work=/tmp/cost_checks
rm -rf "$work" && mkdir -p "$work" "$OUT"
exec > >(tee "$OUT/log.txt") 2>&1
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
status=0  # the first failing step's exit code; the script goes on with the others
keep() { local rc=${PIPESTATUS[0]}; if [ "$rc" -ne 0 ] && [ "$status" -eq 0 ]; then status=$rc; fi; }
quiet() { grep -v "^Module\|^Warp\|CUDA Toolkit\|Devices:\|\"cpu\"\|\"cuda:0\"\|Kernel cache\|/root/.cache"; }

pack() { local name=$1; shift; tar czf "$OUT/$name" --exclude=vtk --exclude='*.npz' -C "$work" "$@"; }
if [ "$part" = maps ] || [ "$part" = all ]; then
  python3 benchmarks/knob_map.py --case flap --hdp 15 --device cuda --out "$work/km" --set paddle.hinge_seal=true \
    --only baseline verlet hdp-12.5 sound-5 2>&1 | quiet; keep
  python3 benchmarks/knob_map.py --case flap --hdp 15 --device cuda --out "$work/km_cfl0.4" --set paddle.hinge_seal=true \
    --set sph.cfl=0.4 --only baseline hdp-12.5 sound-5 2>&1 | quiet; keep
  pack knob_map.tgz km
  pack knob_map_cfl0.4.tgz km_cfl0.4
fi
if [ "$part" = scene ]; then
  python3 benchmarks/knob_map.py --case flap --hdp 15 --device cuda --out "$work/km_scene" --set paddle.hinge_seal=true \
    --only baseline paddle-to-flap-1.5L paddle-to-flap-1L flap-to-damping-0.5L damping-1L damping-0.75L 2>&1 | quiet; keep
  pack knob_map_scene.tgz km_scene
fi
if [ "$part" = sweep ] || [ "$part" = all ]; then
  layout='single_wc-4_shape-rectangular_*'  # each run: OUTDIR/sweep (table) and OUTDIR/cache (calibration)
  bash benchmarks/gpu_sweep_layout.sh "$work/sweep" "$layout" --calibrate 2>&1 | quiet; keep
  bash benchmarks/gpu_sweep_layout.sh "$work/sweep_cfl0.4" "$layout" --calibrate --set sph.cfl=0.4 2>&1 | quiet; keep
  pack sweep_wc4.tgz sweep sweep_cfl0.4
fi
if [ "$part" = sound ]; then
  for wc in 4 2; do
    bash benchmarks/gpu_sweep_layout.sh "$work/sound5_wc$wc" "single_wc-${wc}_shape-rectangular_*" --calibrate \
      --set sph.coef_sound=5 2>&1 | quiet; keep
  done
  pack sweep_sound5.tgz sound5_wc4 sound5_wc2
fi
# One scheme over one condition's rectangular layout at the grid's own paddle scale (5 above; "grid" is the grid's
# own scheme, for wall times from the same card as the others: needed on any card but the grid's H100; cflC is the
# grid's scheme at CFL C, 7 above).
scheme_layout() {
  local name=$1 wc=$2 layout="single_wc-${2}_shape-rectangular_*" scheme=() scale
  case $name in gradient) scheme=(--set sph.density_gradient=in_force_pass);;
    fourtakas) scheme=(--set sph.density_diffusion=fourtakas);; cfl*) scheme=(--set "sph.cfl=${name#cfl}");; grid) ;; esac
  scale=$(python3 -c "import fnmatch, pyarrow.parquet as pq; t = pq.read_table('benchmarks/results/grid_hdp15/results.parquet')
print(repr(next(r['calibration_factor'] for r in t.to_pylist() if fnmatch.fnmatch(r['case'], '$layout'))))") || \
    { echo "no calibrated row of $layout in results/grid_hdp15" >&2; [ "$status" -ne 0 ] || status=2; return; }
  bash benchmarks/gpu_sweep_layout.sh "$work/${name}_wc$wc" "$layout" \
    "${scheme[@]}" --set "waves.generation_height_scale=$scale" 2>&1 | quiet; keep
}
if [ "$part" = gradient ] || [ "$part" = fourtakas ]; then
  for wc in ${WCS:-4 2}; do scheme_layout "$part" "$wc"; done
  pack "sweep_$part.tgz" $(cd "$work" && ls -d "${part}"_wc*)
fi
if [ "$part" = schemes ]; then  # the grid's scheme and both one-pass-fewer schemes in one call, one condition each
  for wc in ${WCS:-4}; do for name in grid gradient fourtakas; do scheme_layout "$name" "$wc"; done; done
  pack sweep_schemes.tgz $(cd "$work" && ls -d grid_wc* gradient_wc* fourtakas_wc*)
fi
if [ "$part" = band ]; then
  for wc in ${WCS:-4}; do for name in cfl0.1998 cfl0.2002; do scheme_layout "$name" "$wc"; done; done
  pack sweep_band.tgz $(cd "$work" && ls -d cfl*_wc*)
fi
ls -la "$OUT"
echo "exit $status (the first failing step's; the sweep exits 1 where a case diverged)"
exit "$status"
