"""solver.studies.flap_pair: flap II's power with the flume's own loss between the flaps taken out."""

import pytest

from solver.studies.flap_pair import pair_loss


def summaries(p1, p2, h_at, flaps_x=(2.0, 3.0)):
    xs = [1.0, 2.0, 3.0, 4.0]
    return ({"wave_scene": {"flaps_x_m": list(flaps_x)}, "mean_power_w": [p1, p2]},
            {"profile": {"x_m": xs, "height_m": [h_at(x) for x in xs], "height_volume_m": [0.95 * h_at(x) for x in xs],
                         "height_loss_per_wavelength": 0.05, "height_loss_per_wavelength_volume": 0.05}})


def test_flume_loss_is_taken_out_of_flap_two():
    # The wave loses 5 % of its height between the flaps: flap II's 8 W/m is 8 / 0.95^2 = 8.86 undiminished.
    dual, flume = summaries(10.0, 8.0, lambda x: 0.1 * 0.95 ** (x - 2.0))
    r = pair_loss(dual, flume)
    for gauge in ("surface", "volume"):
        assert r[gauge]["power_ratio_II_over_I"] == pytest.approx(0.95**2)
        assert r[gauge]["power_II_undiminished_w"] == pytest.approx(8.0 / 0.95**2)
        assert r[gauge]["flap_I_better"]
    assert r["power_ratio_II_over_I"] == pytest.approx(0.8)


def test_a_gap_the_flume_explains_is_not_flap_one_better():
    # Flap II's 15 % deficit is all the flume's: (0.92)^2 = 0.846 < 0.85.
    dual, flume = summaries(10.0, 8.5, lambda x: 0.1 * 0.92 ** (x - 2.0))
    assert not pair_loss(dual, flume)["surface"]["flap_I_better"]


def test_profile_short_of_flap_two_is_refused():
    dual, flume = summaries(10.0, 8.0, lambda x: 0.1, flaps_x=(2.0, 4.5))
    with pytest.raises(ValueError, match="structure_to_damping_wavelengths"):
        pair_loss(dual, flume)
