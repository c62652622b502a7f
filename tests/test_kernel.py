"""Wendland C2 kernel: normalisation, gradient consistency and antisymmetry, EOS round trip."""

import numpy as np
import pytest
import warp as wp

from solver.config import load_config
from solver.core.kernels.common import SphParams, eos_pressure, wendland_grad_factor, wendland_w
from solver.core.model import make_params
from solver.core.layout import hydrostatic_density


@wp.kernel
def eval_kernel(r: wp.array(dtype=wp.vec2), p: SphParams, w: wp.array(dtype=float), grad: wp.array(dtype=wp.vec2)):
    i = wp.tid()
    x = r[i]
    r2 = wp.dot(x, x)
    w[i] = wendland_w(r2, p)
    grad[i] = x * wendland_grad_factor(r2, p)


@wp.kernel
def eval_eos(rho: wp.array(dtype=float), p: SphParams, out: wp.array(dtype=float)):
    i = wp.tid()
    out[i] = eos_pressure(rho[i], p)


def _params(coef_h=1.3, dp=0.01):
    cfg = load_config(None, [f"sph.coef_h={coef_h}", f"sph.dp={dp}"])
    return cfg, make_params(cfg, 10, 10)


def _eval(points, p):
    r = wp.array(points.astype(np.float32), dtype=wp.vec2, device="cpu")
    w = wp.zeros(len(points), float, device="cpu")
    g = wp.zeros(len(points), wp.vec2, device="cpu")
    wp.launch(eval_kernel, len(points), inputs=[r, p, w, g], device="cpu")
    return w.numpy().astype(np.float64), g.numpy().astype(np.float64)


@pytest.mark.parametrize("coef_h", [1.0, 1.3, 1.5])
def test_kernel_integrates_to_one_and_gradient_is_consistent(coef_h):
    _, p = _params(coef_h)
    h = p.h
    # Fine quadrature grid over the support: integral W = 1, integral (x grad_x W) = -1, odd moments 0.
    n = 801
    s = np.linspace(-2 * h, 2 * h, n)
    dx = s[1] - s[0]
    X, Z = np.meshgrid(s, s, indexing="ij")
    pts = np.column_stack([X.ravel(), Z.ravel()])
    w, g = _eval(pts, p)
    area = dx * dx
    assert abs(np.sum(w) * area - 1.0) < 2e-3
    assert abs(np.sum(pts[:, 0] * g[:, 0]) * area + 1.0) < 2e-3  # integral of x dW/dx = -integral W
    assert abs(np.sum(g[:, 0]) * area) < 1e-6 / h  # gradient integrates to zero
    assert abs(np.sum(pts[:, 0] * w) * area) < 1e-6


def test_kernel_support_and_gradient_antisymmetry():
    _, p = _params()
    rng = np.random.default_rng(1)
    pts = rng.uniform(-2.2 * p.h, 2.2 * p.h, size=(500, 2))
    w, g = _eval(pts, p)
    w_neg, g_neg = _eval(-pts, p)
    np.testing.assert_allclose(w, w_neg, rtol=1e-6)
    np.testing.assert_allclose(g, -g_neg, rtol=1e-6, atol=1e-9 * np.abs(g).max())
    outside = np.linalg.norm(pts, axis=1) >= 2 * p.h * (1 + 1e-6)
    assert np.all(w[outside] == 0) and np.all(g[outside] == 0)
    # The gradient points back to the origin (W decreases outward): grad . r <= 0.
    assert np.all(np.sum(g * pts, axis=1) <= 0)


def test_gradient_matches_finite_difference():
    _, p = _params()
    pts = np.array([[0.3, 0.1], [0.9, -0.7], [1.5, 0.4], [-0.2, 2.0]]) * p.h
    _, g = _eval(pts, p)
    eps = 1e-4 * p.h
    for k in range(2):
        e = np.zeros(2)
        e[k] = eps
        wp_, _ = _eval(pts + e, p)
        wm, _ = _eval(pts - e, p)
        fd = (wp_ - wm) / (2 * eps)
        np.testing.assert_allclose(g[:, k], fd, rtol=2e-2, atol=1e-3 * np.abs(g).max())


def test_hydrostatic_density_gives_hydrostatic_pressure():
    cfg, p = _params()
    depth = np.linspace(0.0, 0.3, 7)
    rho = hydrostatic_density(depth, cfg).astype(np.float32)
    out = wp.zeros(len(rho), float, device="cpu")
    wp.launch(eval_eos, len(rho), inputs=[wp.array(rho, float, device="cpu"), p, out], device="cpu")
    expected = 1000.0 * 9.81 * depth
    np.testing.assert_allclose(out.numpy(), expected, atol=0.02 * 1000 * 9.81 * 0.01 + 1.0)
