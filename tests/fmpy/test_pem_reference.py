"""The TVMS engine (through the `tvms` example) against an independent scipy implementation of
the same potential-energy formulas (pem_reference.py): healthy pair, every angle class of the
revolution (double and single contact, both sides of each jump)."""

from __future__ import annotations

import math

import pem_reference as ref
from gearfmu import TVMS_STEP_DEG, tvms_example

# The engine's own accuracy target is 1e-6. It measures 1.36e-9 (at 232.36 deg): the cubic
# spline of its stiffness table (0.25 deg nodes); its quadrature alone agrees with this reference
# to 5e-14, and this reference's quad with a 120-point Gauss-Legendre rule to 4e-16
# (docs/stiffness.md, "The table").
TOLERANCE = 1e-7


def test_contact_ratio_matches_the_reference_geometry():
    assert abs(ref.EPS - 1.636757) < 1e-6


def test_healthy_tvms_matches_the_independent_reference():
    rows = tvms_example("healthy", TVMS_STEP_DEG)
    assert len(rows) > 900
    worst = max(
        (abs(k / ref.mesh_stiffness(math.radians(deg)) - 1.0), deg) for deg, k in rows
    )
    print(f"largest deviation from the reference: {worst[0]:.2e} at {worst[1]} deg")
    assert worst[0] < TOLERANCE, f"largest deviation {worst[0]:.3e} at theta = {worst[1]} deg"
