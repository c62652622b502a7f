"""Flap I against flap II, with the wave's own loss between them taken out (solver.studies.flap_pair).

    python benchmarks/flap_pair_loss.py DUAL_RUN FLUME_RUN

DUAL_RUN is an ``owsc run`` folder of a two-flap case; FLUME_RUN one of the same tank without flaps
(``--set flaps.count=0 --set waves.structure_to_damping_wavelengths=S+1``, S the spacing in wavelengths, so
that its profile gauges reach the second flap's position). Prints the comparison and its JSON.
"""

import json
import sys
from pathlib import Path

from solver.studies.flap_pair import pair_loss


def main(argv=None):
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 2:
        raise SystemExit(__doc__)
    for a in args:
        if not (Path(a) / "summary.json").is_file():
            raise SystemExit(f"flap_pair_loss: {a} has no summary.json (not a finished owsc run folder)")
    dual, flume = (json.loads((Path(a) / "summary.json").read_text()) for a in args)
    r = pair_loss(dual, flume)
    p1, p2 = r["power_w"]
    print(f"flaps at x = {r['flaps_x_m'][0]:.3f}, {r['flaps_x_m'][1]:.3f} m")
    print(f"power: flap I {p1:.3f} W/m, flap II {p2:.3f} W/m, II/I {r['power_ratio_II_over_I']:.3f}")
    for gauge in ("surface", "volume"):
        g = r[gauge]
        h1, h2 = g["height_at_flaps_m"]
        print(f"empty flume, {gauge} gauges: H {h1 * 1000:.1f} mm at flap I, {h2 * 1000:.1f} mm at flap II, "
              f"(H_II/H_I)^2 {g['power_ratio_II_over_I']:.3f} (loss per wavelength {g['loss_per_wavelength']:.2%}); "
              f"flap II without it {g['power_II_undiminished_w']:.3f} W/m: flap I "
              f"{'better' if g['flap_I_better'] else 'not better'}")
    print(json.dumps(r))


if __name__ == "__main__":
    main()
