"""springgrasp.sim.outcome_map: a tiny campaign round trip and the stored campaign document."""
from __future__ import annotations

import math

import pytest

from springgrasp import InvalidParameterError
from springgrasp.sim import simulate
from springgrasp.sim.outcome_map import default_data_path, load_campaign, run_campaign, save_campaign

from markers import requires_mujoco


# a state that settles in a 3-point grasp held by static friction (K = 4.5)
T3, Q3, K3 = math.radians(79.2857142857), 0.6875, 4.5


@requires_mujoco
def test_tiny_campaign_roundtrip_and_figures(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    from springgrasp.plotting.simulation import plot_agreement, plot_history, plot_outcome_maps

    doc = run_campaign([K3], theta2_deg=[math.degrees(T3), 100.0], p2_frac=[Q3], object_modes=("free",),
                       halving=False, fine_shape=(7, 6))
    path = save_campaign(doc, tmp_path / "c.json")
    back = load_campaign(path)
    ag = back["summary"]["agreement"]["free"][f"{K3:g}"]
    assert ag["cylinder_coulomb"]["n_feasible"] == 1
    assert ag["cylinder_coulomb"]["category_agreement"] == 1.0
    assert back["sim"]["free"][f"{K3:g}"]["outcome"][1][0] == "infeasible"
    plot_outcome_maps(back, "free", "paper")
    plot_agreement(back)
    plot_history(back["examples"][0])
    with pytest.raises(InvalidParameterError):
        plot_outcome_maps(back, "fixed")
    with pytest.raises(InvalidParameterError):
        load_campaign(tmp_path / "missing.json")


def test_saved_campaign_data_if_present():
    path = default_data_path()
    doc = load_campaign(path)
    s = doc["summary"]
    assert set(s) >= {"agreement", "equilibrium_error", "time_per_sim", "halving"}
    for mode in doc["sim"]:
        for Kk in doc["sim"][mode]:
            assert len(doc["sim"][mode][Kk]["outcome"]) == len(doc["config"]["theta2_deg"])
