"""springgrasp.replication.conventions: the readings of the linkage the text leaves open, the discrete
search over them and its stored rows, the tie rule of the best reading."""
from __future__ import annotations

import json
import math
from importlib import resources

import numpy as np
import pytest

from springgrasp import TABLE1, replication as rp
from springgrasp.kinematics import j2_entries, solve_linkage
from springgrasp.rbounds import r_bounds
from springgrasp.stiffness import k_ranges


DATA = resources.files("springgrasp").joinpath("data")


TABLE = json.loads(DATA.joinpath("reproduction.json").read_text())


SEARCH = json.loads(DATA.joinpath("convention_search.json").read_text())


@pytest.fixture(scope="module")
def full_search():
    return rp.discrete_search()


# --------------------------------------------------------------------------- the model path
def test_default_reading_is_the_library_model():
    """The default reading gives exactly what stiffness.k_ranges gives at the four bounds."""
    q = rp.quantities(rp.DEFAULT_READING)
    kr = k_ranges(TABLE1, mu=0.5, r_obj=1.5, Ta=1.0)
    for name, (gt, end) in rp.QUANTITY_BOUNDS.items():
        lib = float(kr[gt].K_at_R_min if end == "min" else kr[gt].K_at_R_max)
        assert q[name] == pytest.approx(lib, rel=1e-12)


@pytest.mark.parametrize("variant", ["derived", "printed"])
def test_section5_bounds_match_rbounds(variant):
    b = rp.section5_bounds(0.5, 1.5, variant)
    ref = r_bounds(TABLE1, 0.5, 1.5, variant=variant)
    for name, (gt, end) in rp.QUANTITY_BOUNDS.items():
        assert b[name]["R"] == pytest.approx(float(ref[gt][end].R), rel=1e-12)


@pytest.mark.parametrize("branch,offset,gsign,goff", [
    (1, -60.0, 1, 0.0), (1, -120.0, -1, 180.0), (-1, -60.0, 1, 180.0), (-1, -120.0, -1, 0.0), (1, 17.5, 1, 0.0),
])
def test_vectorised_offsets_match_geometry_path(branch, offset, gsign, goff):
    """The offset trick of _linkage (theta2 + offset at offset 0) equals a geometry with that psi and
    the library's own gamma convention, through stiffness.k_ranges."""
    rd = rp.Reading(branch=branch, phi3_offset_deg=offset, gamma_sign=gsign, gamma_offset_deg=goff)
    g = rd.geometry().replace(gamma_sign=gsign, gamma_offset_deg=goff)
    kr = k_ranges(g, mu=0.5, r_obj=1.5, Ta=1.0)
    q = rp.quantities(rd)
    for name, (gt, end) in rp.QUANTITY_BOUNDS.items():
        lib = float(kr[gt].K_at_R_min if end == "min" else kr[gt].K_at_R_max)
        if math.isnan(lib):
            assert math.isnan(q[name])
        else:
            assert q[name] == pytest.approx(lib, rel=1e-10)


# --------------------------------------------------------------------------- the search
def test_search_counts(full_search):
    assert full_search["n_readings"] == len(rp.discrete_readings(True)) == 2 * 4 * 6 * 2 * 2 * 5 * 2 * 2 * 3
    assert len(rp.discrete_readings(False)) == 64
    assert SEARCH["part2_readings_d0"]["summary"]["n_readings"] == full_search["n_readings"]


def test_stored_search_rows_decode_to_the_same_values():
    part = SEARCH["part2_readings_d0"]
    cols, codes = part["columns"], SEARCH["codes"]
    nq = len(rp.QUANTITIES)
    rows = part["rows"][::997]
    readings = []
    for row in rows:
        kw = {c: (codes[c][v] if c in codes else v) for c, v in zip(cols[:-nq], row[:-nq])}
        readings.append(rp.Reading(**kw))
    vals = rp.evaluate_readings(readings)
    for row, v in zip(rows, vals):
        for stored, new in zip(row[-nq:], v):
            if stored is None:
                assert not np.isfinite(new)
            else:
                assert new == pytest.approx(stored, rel=1e-6)


def test_ratio_depends_only_on_j2_at_the_five_point_pose(full_search):
    """K(R5min)/K(R5max): gamma, gamma0, its unit, the sign of Tk and the R-bound variant all cancel."""
    groups: dict[tuple, set] = {}
    for rd, v in zip(full_search["readings"], full_search["values"]):
        if np.isfinite(v[0]) and np.isfinite(v[1]):
            key = (rd.branch, rd.phi3_offset_deg, rd.j2_order, rd.mu_sign)
            groups.setdefault(key, set()).add(round(v[0] / v[1], 10))
    assert groups
    table = {(r["branch"], r["phi3_offset_deg"], r["j2_order"], r["mu_sign"]): r["ratio"] for r in rp.ratio_test()}
    for key, ratios in groups.items():
        assert len(ratios) == 1, key
        assert next(iter(ratios)) == pytest.approx(table[key], rel=1e-8)


def test_ratio_from_j2_alone_matches_a_direct_computation():
    """Independent path: solve_linkage + j2_entries at the 5-point pose, R bounds from rbounds."""
    b = r_bounds(TABLE1, 0.5, 1.5)
    lo, hi = b["5-point"]["min"], b["5-point"]["max"]
    pose = solve_linkage(float(lo.theta1), float(lo.theta2), TABLE1)
    X1, Y1, X2, Y2 = (float(v) for v in j2_entries(pose, TABLE1))

    def k_over_dgamma(R):
        return -(R * (Y2 - Y1) + Y1) / (R * (X2 + Y2 - X1 - Y1) + X1 + Y1)

    direct = k_over_dgamma(float(lo.R)) / k_over_dgamma(float(hi.R))
    row = [r for r in rp.ratio_test() if r["branch"] == 1 and r["phi3_offset_deg"] == -60.0
           and r["j2_order"] == "printed" and r["mu_sign"] == 1][0]
    assert row["ratio"] == pytest.approx(direct, rel=1e-12)
    q = rp.quantities()
    assert q["K(R5min)"] / q["K(R5max)"] == pytest.approx(direct, rel=1e-12)
    # with d = 0 the transmission sums are 1 (X1 + Y1 = X2 + Y2 = 1)
    assert X1 + Y1 == pytest.approx(1.0) and X2 + Y2 == pytest.approx(1.0)
    # and the ratio test's required Y2/Y1 gives back the paper ratio
    y = rp.required_y2_over_y1()
    R1, R2 = float(lo.R), float(hi.R)
    Y1t = 1.0
    Y2t = y * Y1t
    assert (R1 * (Y2t - Y1t) + Y1t) / (R2 * (Y2t - Y1t) + Y1t) == pytest.approx(rp.paper_ratio()["value"], rel=1e-12)


# --------------------------------------------------------------------------- machine independence
def test_best_reading_is_the_same_under_ulp_perturbations(full_search):
    """Equivalent readings give the same K up to a few ulp, so a bare argmin picks
    whichever is smaller on the machine at hand.  The stored best single reading
    of every quantity and the stored joint ranking must be what the tie rule
    (:data:`TIE_TOLERANCE`, then the simplest reading, then the order searched)
    gives when every K of the search moves by up to 8 ulp (16 draws); and the
    rule must have room: tied errors lie within 1e-12 of each other, the next
    reading at least 1e-6 away (a reading nearer than that would be a knife
    edge of the tie rule itself, and fails here)."""
    from springgrasp.replication.conventions import (TIE_TOLERANCE, _best_reading_index, _logerr, _n_differences,
                                                     _rank_readings)

    readings, vals = full_search["readings"], full_search["values"]
    tgt = rp.paper_targets()
    rng = np.random.default_rng(0)
    simple = np.array([_n_differences(r) for r in readings])
    top = [j["label"] for j in full_search["joint"]]

    def worst_of(v):
        with np.errstate(divide="ignore", invalid="ignore"):
            mag = np.abs(np.log(np.abs(v) / tgt[None, :]))
        return np.where(np.isfinite(mag), mag, np.inf).max(axis=1)

    n_bad = np.sum(~(vals > 0), axis=1)
    err = _logerr(vals, tgt[None, :])
    for k in range(len(rp.QUANTITIES)):  # the rule's room, per quantity
        e = np.sort(err[np.isfinite(err[:, k]), k])
        gaps = e - e[0]
        assert gaps[gaps <= TIE_TOLERANCE].max() < 1e-12 and gaps[gaps > TIE_TOLERANCE].min() > 1e-6
    w = worst_of(vals)
    for nb in np.unique(n_bad[np.argsort(w)][:50]):  # and in the joint ranking's leading groups
        g = np.sort(w[(n_bad == nb) & np.isfinite(w)])
        d = np.diff(g)
        assert not np.any((d > 1e-12) & (d <= 1e-6))
    argmin_picks = {q: set() for q in rp.QUANTITIES}
    for _ in range(16):
        v = vals * (1.0 + rng.integers(-8, 9, vals.shape) * np.finfo(float).eps)
        e = _logerr(v, tgt[None, :])
        for k, q in enumerate(rp.QUANTITIES):
            i = _best_reading_index(e[:, k], readings)
            assert readings[i].label() == full_search["per_quantity"][q]["best_reading_label"]
            argmin_picks[q].add(int(np.argmin(e[:, k])))
        order = _rank_readings(np.sum(~(v > 0), axis=1), worst_of(v), readings, simplicity=simple)[:len(top)]
        assert [readings[i].label() for i in order] == top
    # the rule is needed: a bare argmin is not stable under the same perturbations
    assert any(len(p) > 1 for p in argmin_picks.values())


def test_stored_best_readings_follow_the_tie_rule():
    """reproduction.json's best single readings are the ones the tie rule picks here."""
    from springgrasp.replication.conventions import _best_reading_index, _logerr

    readings = list(rp.discrete_readings(True))
    vals = rp.evaluate_readings(readings)
    for row in TABLE["rows"]:
        k = rp.QUANTITIES.index(row["quantity"])
        i = _best_reading_index(_logerr(row["Ta"] * vals[:, k], row["paper"]), readings)
        assert readings[i].label() == row["best_single_reading"], row["id"]
