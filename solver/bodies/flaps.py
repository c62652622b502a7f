"""OWSC flaps of the paper's Table 3: cross-section shapes, mass properties, particle layout (numpy).

Each flap is a fixed base (a column of width R from the bed to the hinge, wall particles) and a
moving part above the hinge (boundary particles of one hinged body). With ``hinge_seal`` the moving
part also owns the half-disc of the base below the hinge whose upper half lies inside the section
(radius R/2 for the rectangle): the body then always covers the whole disc round the hinge, so
turning it opens no wedge between its bottom face and the top of the base. Without the seal a
rectangular flap turned by theta lifts one bottom corner R/2 sin(theta) above the base; fluid flows
into that wedge and is squeezed when it closes (a density blow-up at the hinge once dp is fine enough
for particles to fit in, seen at H/dp 28.5 for WC4). Pressure on the disc acts through the hinge, so
the hinge torque leaves the seal's particles out (kernels/bodies.py). Shapes, in the x-z plane,
in flap coordinates (x across the flap from its centreline, s = height above the hinge, 0..l):

* rectangular: |x| <= R/2;
* cylindrical: the ellipse inscribed in R x l (a round-ended section);
* elliptical: the ellipse of horizontal axis D (``ellipse_axis_m``) and vertical axis l;
* diamond: the rhombus of diagonals R and l.

Table 3 gives two moments of inertia per shape (about the centre and about the hinge) and no mass.
With the centre of mass at s = l/2 the parallel-axis theorem gives m = (I_h - I_c) / (l/2)^2, and
the four pairs, taken in the table's order as rectangular, cylindrical, elliptical, diamond, then
give nearly one material density (mass over section area, per m of width: 126, 124, 118, 123
kg/m^3); the diamond's inertia is the smallest, as the paper's text says. That is our reading of
the table; each value can be overridden in ``flaps``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..config import FlapsConfig

FLAP_SHAPES_ORDER = ("rectangular", "cylindrical", "elliptical", "diamond")  # Table 3's order

# (I about the centre of mass, I about the hinge), kg m^2 per m of width, paper Table 3.
TABLE3_INERTIA = {
    "rectangular": (0.0456, 0.1276),
    "cylindrical": (0.0385, 0.1019),
    "elliptical": (0.0424, 0.1114),
    "diamond": (0.0236, 0.0638),
}


EDGE_TOLERANCE = 1e-7  # relative: keeps rounding from putting a lattice point inside on one side only


@dataclass
class FlapProperties:
    shape: str
    inertia_hinge_kg_m2: float  # per m of width
    mass_kg: float  # per m of width
    centre_of_mass_m: tuple[float, float]  # flap frame: (across, above the hinge)
    section_area_m2: float


def section_area(shape: str, f: FlapsConfig) -> float:
    R, L, D = f.thickness_m, f.length_m, f.ellipse_axis_m
    return {"rectangular": R * L, "cylindrical": math.pi * R * L / 4, "elliptical": math.pi * D * L / 4,
            "diamond": R * L / 2}[shape]


def inside_section(shape: str, f: FlapsConfig, x: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Mask of points (x across, s above the hinge, m) inside the moving part."""
    R, L, D = f.thickness_m, f.length_m, f.ellipse_axis_m
    u = (s - L / 2) / (L / 2)  # -1 at the hinge, +1 at the top
    one = 1 + EDGE_TOLERANCE  # lattice points on the outline count as inside, on both sides alike
    if shape == "rectangular":
        return (np.abs(x) / (R / 2) <= one) & (np.abs(u) <= one)
    if shape == "cylindrical":
        return (x / (R / 2)) ** 2 + u**2 <= one
    if shape == "elliptical":
        return (x / (D / 2)) ** 2 + u**2 <= one
    if shape == "diamond":
        return np.abs(x) / (R / 2) + np.abs(u) <= one
    raise ValueError(f"unknown flap shape {shape!r}")


def properties(f: FlapsConfig) -> FlapProperties:
    i_c, i_h = TABLE3_INERTIA[f.shape]
    if f.inertia_hinge_kg_m2 is not None:
        i_c, i_h = f.inertia_centre_kg_m2, f.inertia_hinge_kg_m2
    arm = f.length_m / 2
    mass = f.mass_kg if f.mass_kg is not None else (i_h - i_c) / arm**2
    return FlapProperties(f.shape, i_h, mass, (0.0, arm), section_area(f.shape, f))


def half_width(f: FlapsConfig) -> float:
    return (f.ellipse_axis_m if f.shape == "elliptical" else f.thickness_m) / 2


def footprint_half_width(f: FlapsConfig) -> float:
    """Half the width (m) the upright flap takes on the bed: its moving part or its base of width R."""
    return max(half_width(f), f.thickness_m / 2)


def to_body_frame(x: np.ndarray, pivot, angle: float) -> np.ndarray:
    """Body-frame offsets (across, above the pivot) of world points, for a body turned by angle."""
    rx, rz = x[:, 0] - pivot[0], x[:, 1] - pivot[1]
    ca, sa = math.cos(angle), math.sin(angle)
    return np.column_stack([rx * ca - rz * sa, rx * sa + rz * ca])


def from_body_frame(r: np.ndarray, pivot, angle: float) -> np.ndarray:
    """World positions of body-frame offsets r from the pivot, turned by angle (top towards +x)."""
    ca, sa = math.cos(angle), math.sin(angle)
    return np.column_stack([pivot[0] + r[:, 0] * ca + r[:, 1] * sa, pivot[1] - r[:, 0] * sa + r[:, 1] * ca])


def inside_moving_part(f: FlapsConfig, x: np.ndarray, s: np.ndarray, margin_m: float = 0.0) -> np.ndarray:
    """Mask of body-frame points (x across, s above the hinge, m) inside the moving part grown by a
    margin on every side: the section above the hinge and, with the hinge seal, the disc round it."""
    grown = dataclasses.replace(f, thickness_m=f.thickness_m + 2 * margin_m, length_m=f.length_m + 2 * margin_m,
                                ellipse_axis_m=f.ellipse_axis_m + 2 * margin_m)
    inside = inside_section(f.shape, grown, x, s + margin_m) & (s >= -margin_m)
    r_seal = hinge_seal_radius_m(f)
    if r_seal > 0:
        inside |= np.hypot(x, s) <= (r_seal + margin_m) * (1 + EDGE_TOLERANCE)
    return inside


def hinge_seal_radius_m(f: FlapsConfig) -> float:
    """Radius of the disc round the hinge that the moving part covers at every angle (0 = none).

    The largest half-disc above the hinge inside the section: R/2 for the rectangle (when it is at
    least that tall); the other shapes narrow to a point at the hinge and have none.
    """
    if not f.hinge_seal or f.shape != "rectangular":
        return 0.0
    return min(f.thickness_m / 2, f.length_m)


def flap_particles(f: FlapsConfig, hinge_x_m: float, x_lattice0: float, dp: float, top_m: float
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Lattice points (same lattice as the fluid: x0 + (i + 1/2) dp, (k + 1/2) dp) of one flap.

    Returns (base points, moving points). The base is the column |x - hinge_x| <= R/2 from the bed
    to the hinge; the moving part is the section above it and, with the hinge seal, the half-disc of
    the column below the hinge (``hinge_seal_radius_m``). ``top_m`` bounds the search in z.
    """
    w = footprint_half_width(f) + dp
    i_lo = int(math.floor((hinge_x_m - w - x_lattice0) / dp))
    i_hi = int(math.ceil((hinge_x_m + w - x_lattice0) / dp))
    xs = x_lattice0 + (np.arange(i_lo, i_hi + 1) + 0.5) * dp
    zs = (np.arange(int(math.ceil(top_m / dp))) + 0.5) * dp
    X, Z = np.meshgrid(xs, zs, indexing="ij")
    X, Z = X.ravel(), Z.ravel()
    hb = f.hinge_height_m
    moving = inside_moving_part(f, X - hinge_x_m, Z - hb)
    base = (np.abs(X - hinge_x_m) <= f.thickness_m / 2 * (1 + EDGE_TOLERANCE)) & (Z < hb) & ~moving
    return np.column_stack([X[base], Z[base]]), np.column_stack([X[moving], Z[moving]])
