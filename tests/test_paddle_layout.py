"""The flap paddle's hinge seal (paddle.hinge_seal): no gap under the paddle that the fluid can reach."""

from collections import deque

import numpy as np
import pytest

from solver.bodies import flaps
from solver.config import load_config
from solver.core.constants import KIND_FLUID, KIND_MOVING
from solver.errors import ConfigError
from solver.scene.tank import PADDLE_SEAL_RADIUS_DP, build_tank

PADDLE = ["tank.length_m=1.0", "tank.height_m=0.4", "tank.water_depth_m=0.2", "sph.dp=0.01", "paddle.kind=flap",
          "paddle.amplitude=0.3", "run.duration_s=0.1"]


def _reachable_under_paddle(seal: bool, theta: float) -> int:
    """Probe points under the paddle turned by theta (behind its face, below its bottom face, above
    the bed face) that open water reaches through gaps wider than one spacing (a fluid particle's
    clearance dp / 2 from every boundary particle): where fluid gets in behind the paddle."""
    cfg = load_config(None, PADDLE + [f"paddle.hinge_seal={str(seal).lower()}"])
    lay = build_tank(cfg)
    dp, hinge = cfg.sph.dp, np.array([cfg.tank.x0_m, 0.0])
    paddle = lay.body_of == 0
    solid = np.concatenate([lay.pos[~paddle & (lay.kind != KIND_FLUID)],
                            flaps.from_body_frame(lay.pos[paddle] - hinge, hinge, theta)])
    solid = solid[np.hypot(*(solid - hinge).T) < 10 * dp]
    n = 121
    g = np.linspace(-6 * dp, 6 * dp, n)
    X, Z = np.meshgrid(g, g, indexing="ij")
    probe = hinge + np.column_stack([X.ravel(), Z.ravel()])
    clearance = np.min(np.linalg.norm(probe[:, None, :] - solid[None, :, :], axis=2), axis=1)
    free = (clearance > 0.5 * dp).reshape(n, n)
    start = (int(np.argmin(abs(g - 4 * dp))), int(np.argmin(abs(g - 4 * dp))))  # in the water in front
    assert free[start]
    seen = np.zeros_like(free)
    seen[start] = True
    todo = deque([start])
    while todo:
        i, k = todo.popleft()
        for a, b in ((i + 1, k), (i - 1, k), (i, k + 1), (i, k - 1)):
            if 0 <= a < n and 0 <= b < n and free[a, b] and not seen[a, b]:
                seen[a, b] = True
                todo.append((a, b))
    local = flaps.to_body_frame(probe, hinge, theta)
    under = (local[:, 0] < -dp / 2) & (local[:, 1] < 0) & (probe[:, 1] > 0)
    return int((seen.ravel() & under).sum())


@pytest.mark.parametrize("theta", [0.3, 0.45])
def test_hinge_seal_shuts_the_wedge_under_a_paddle_tipped_forward(theta):
    assert _reachable_under_paddle(seal=False, theta=theta) > 100  # the wedge the fluid left the tank through
    assert _reachable_under_paddle(seal=True, theta=theta) == 0


@pytest.mark.parametrize("theta", [-0.45, 0.2])
def test_hinge_seal_opens_nothing_elsewhere(theta):
    assert _reachable_under_paddle(seal=True, theta=theta) == 0


def test_hinge_seal_is_the_bed_half_disc_below_the_hinge():
    cfg = load_config(None, PADDLE)
    plain = build_tank(cfg)
    sealed = build_tank(load_config(None, PADDLE + ["paddle.hinge_seal=true"]))
    assert np.array_equal(plain.pos, sealed.pos)  # the seal re-labels bed particles, adds none
    changed = (plain.kind != sealed.kind)
    r = np.hypot(plain.pos[changed, 0] - cfg.tank.x0_m, plain.pos[changed, 1])
    assert np.all(sealed.kind[changed] == KIND_MOVING) and np.all(sealed.body_of[changed] == 0)
    assert np.all(plain.pos[changed, 1] < 0) and r.max() <= PADDLE_SEAL_RADIUS_DP * cfg.sph.dp * (1 + flaps.EDGE_TOLERANCE)
    assert changed.sum() == 6  # lattice points (i + 1/2, k + 1/2) dp within 2 dp of the hinge, below it


@pytest.mark.parametrize("extra", [["paddle.hinge_z_m=0.05"], ["paddle.kind=piston"], ["paddle.kind=none"],
                                   ["case=waves", "waves.paddle=piston"]])
def test_hinge_seal_needs_a_flap_paddle_hinged_on_the_bed(extra):
    with pytest.raises(ConfigError, match="paddle.hinge_seal"):
        load_config(None, PADDLE + ["paddle.hinge_seal=true"] + extra)
