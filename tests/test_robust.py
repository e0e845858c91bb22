"""springgrasp.robust: the robust design refined until its answer stops changing."""
from __future__ import annotations

import math

import pytest

import springgrasp as sg
from springgrasp.design import robust_design
from springgrasp.robust import converged_robust_design


def test_refines_until_the_answer_stops_changing() -> None:
    # the designer's guide's box: the 3 x 3 grid finds a robust 3-point K that a finer grid
    # shows does not exist (some sample in the box has no 3-point range in common with the rest)
    crd = converged_robust_design(None, 1.0, 0.5, 1.5, mu_range=(0.3, 0.7), r_obj_range=(1.2, 1.6), n_k=101)
    ns = [n for n, _ in crd.history]
    assert ns[:2] == [3, 5] and all(b == 2 * a - 1 for a, b in zip(ns, ns[1:]))
    first, last = crd.history[0][1], crd.history[-1][1]
    assert not math.isnan(first["3-point"][0]) and math.isnan(last["3-point"][0])
    assert crd.all_converged and crd.converged["3-point"] == 5
    # the last grid is robust_design's own answer at that sample count
    n = ns[-1]
    rd = robust_design(None, 1.0, 0.5, 1.5, mu_range=(0.3, 0.7), r_obj_range=(1.2, 1.6), n_mu=n, n_r=n, n_k=101)
    assert rd.grasp_types["4-point"].K_worst == pytest.approx(last["4-point"][0], rel=0, abs=0)
    assert crd.spacing == pytest.approx((0.4 / (n - 1), 0.4 / (n - 1)))


@pytest.mark.parametrize("kw, name", [({"n_start": 1}, "n_start"), ({"n_max": 2}, "n_max"),
                                      ({"rtol": -1.0}, "rtol"), ({"atol": float("nan")}, "atol")])
def test_bad_input_names_the_parameter(kw, name) -> None:
    with pytest.raises(sg.InvalidParameterError, match=name):
        converged_robust_design(None, mu_range=(0.3, 0.7), **kw)
