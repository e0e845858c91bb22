"""springgrasp.sim.area: the adaptive area of labelled regions, the labels, the seeds and the shifted
grid."""
from __future__ import annotations

import math

import pytest

from springgrasp import InvalidParameterError
from springgrasp.errors import InvalidParameterError
from springgrasp.sim import SimParams, simulate, theta2_limits
from springgrasp.sim.analytic import coulomb_outcomes
from springgrasp.sim.area import BIT, PlaneGrid, adaptive_area, coulomb_labeler, plane_grid, seed_points, sim_label

from markers import requires_mujoco


@pytest.mark.parametrize("K, feasible_only", [(3.0, False), (6.0, False)])
def test_adaptive_area_against_a_fine_uniform_grid(K, feasible_only):
    """Two refinements of a 24 x 24 grid give the area of a 384 x 384 grid
    within three standard errors, and within the bound."""
    lab = coulomb_labeler(None, "3-point", K, feasible_only=feasible_only)
    ref = adaptive_area(plane_grid(n_theta=384, n_p=384), lab, levels=0).area["3-point"]
    coarse = adaptive_area(plane_grid(), lab, levels=0)
    fine = adaptive_area(plane_grid(), lab, levels=2)
    err = abs(fine.area["3-point"] - ref)
    assert err <= 3 * fine.std_error["3-point"] + 1e-12
    assert err <= fine.error["3-point"]
    assert fine.std_error["3-point"] < coarse.std_error["3-point"] / 3
    assert fine.area["4-point"] == 0.0


def test_adaptive_area_of_a_known_rectangle():
    """A region whose boundary lies on cell edges is measured exactly."""
    plane = plane_grid(n_theta=8, n_p=8)
    t_mid = plane.centre(0, 4, 0)[0] - 0.5 * (plane.theta_top - plane.theta_lo) / 8
    res = adaptive_area(plane, lambda cells: [int(c[3] >= t_mid and c[4] >= 1.0) for c in cells], levels=1)
    inside = [(i, j) for i in range(4, 8) for j in range(4, 8) if plane.in_domain(*plane.centre(0, i, j))]
    assert res.area["3-point"] == pytest.approx(len(inside) * plane.cell_area(0))


@pytest.mark.parametrize("call, name", [
    (lambda: coulomb_outcomes(1.0, 1.0, None, "5-point", 2.0), "grasp_type"),
    (lambda: coulomb_outcomes(1.0, 1.0, None, "3-point", -2.0), "K"),
    (lambda: coulomb_outcomes(1.0, 1.0, None, "3-point", 2.0, metric="viscous"), "metric"),
    (lambda: plane_grid(n_theta=1), "n_theta"),
    (lambda: SimParams(decide=-1.0), "decide"),
])
def test_invalid_input_names_the_parameter(call, name):
    with pytest.raises(InvalidParameterError) as exc:
        call()
    assert exc.value.parameter == name


def test_sim_label():
    lim = theta2_limits()
    assert sim_label("3-point", 1.2, lim) == BIT["3-point"]
    assert sim_label("4-point", 1.2, lim) == BIT["4-point"]
    assert sim_label("3-point", lim[0] + 1e-3, lim) == 0  # on the stop
    assert sim_label("2-point", 1.2, lim) == 0
    assert sim_label("ejection", math.nan, lim) == 0
    # object held fixed: no palm, the distal phalanx alone is the 3-point plane's equilibrium
    assert sim_label("2-point", 1.2, lim, "fixed") == BIT["3-point"]
    assert sim_label("4-point", 1.2, lim, "fixed") == BIT["4-point"]


def test_seeds_find_an_island_the_centres_miss():
    """An island smaller than a level-0 cell, between the centres, is invisible to the
    plain refinement and found (and resolved) once a seed falls into it."""
    plane = plane_grid(n_theta=6, n_p=6)
    pts = seed_points(plane, 200)
    assert pts[:50] == seed_points(plane, 50)  # a prefix of the same stream
    r = 0.2 * min((plane.theta_top - plane.theta_lo) / 6, plane.L2 / 6)

    def centre_of(t, p):
        return plane.centre(0, *plane.cell_of(0, t, p))

    # the first seed inside the domain whose cell's centre lies outside an island of radius r around it
    t0, p0 = next((t, p) for t, p in pts if plane.in_domain(t, p) and math.dist(centre_of(t, p), (t, p)) > 1.5 * r)

    def label(cells):
        return [int(math.hypot(t - t0, p - p0) < r) for *_k, t, p in cells]

    plain = adaptive_area(plane, label, levels=4)
    seeded = adaptive_area(plane, label, levels=4, seeds=200)
    assert plain.area["3-point"] == 0.0
    exact = math.pi * r * r / plane.L2
    assert seeded.area["3-point"] > 0.0
    assert abs(seeded.area["3-point"] - exact) < 0.5 * exact


def test_shifted_grid_samples_the_same_plane():
    """The half-cell-shifted grid puts its centres between those of the plain one along
    theta2; centres beyond theta_top count for nothing; a region away from the theta2
    edges has the same area."""
    plain = plane_grid(n_theta=8, n_p=8)
    shifted = plane_grid(n_theta=8, n_p=8, shift=0.5)
    t, p = shifted.centre(0, 0, 0)
    dt, dp = (plain.theta_top - plain.theta_lo) / 8, plain.L2 / 8
    assert t == pytest.approx(plain.theta_lo + dt) and p == pytest.approx(0.5 * dp)
    assert shifted.in_domain(*shifted.centre(0, 1, 7))
    assert not shifted.in_domain(*shifted.centre(2, 31, 3))  # beyond theta_top
    assert shifted.cell_of(0, t, p) == (0, 0) and shifted.cell_of(2, *shifted.centre(2, 5, 9)) == (5, 9)
    disc = lambda cells: [int(math.hypot(t - 1.1, p - 1.0) < 0.45) for *_k, t, p in cells]  # noqa: E731
    a = adaptive_area(plain, disc, levels=3)
    b = adaptive_area(shifted, disc, levels=3)
    exact = math.pi * 0.45 ** 2 / plain.L2
    for res in (a, b):
        assert abs(res.area["3-point"] - exact) <= 2.0 * res.error["3-point"]
    assert PlaneGrid(**plain.to_dict()) == plain and "shift" not in plain.to_dict()
    assert PlaneGrid(**shifted.to_dict()) == shifted
    with pytest.raises(InvalidParameterError, match="shift"):
        plane_grid(shift=1.0)
