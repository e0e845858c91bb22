"""springgrasp.sim.conditions: the design of experiments, each condition one change of the reference."""
from __future__ import annotations

import pytest

from springgrasp.errors import InvalidParameterError
from springgrasp.sim.area import AREA_MASKS
from springgrasp.sim.conditions import GROUPS, condition_cases, conditions


#: The setting each factor of the design changes (besides the sampling: K, levels, seeds, patch).
FACTOR_SETTINGS = {"r_obj": {"r_obj"}, "grid": {"shift"}, "set-up": {"variant", "setup"}, "settling": {"variant"},
                   "protocol": {"variant"}, "threshold": {"tip"}, "engine": {"params"}, "reading": {"geometry"}}


def _settings(c) -> dict:
    """What a condition runs under, apart from the sampling (K, levels, seeds, patch)."""
    g = GROUPS[c.group]
    return {"r_obj": g.r_obj, "shift": g.shift, "geometry": g.geometry, "params": g.params, "variant": c.variant,
            "tip": c.tip, "mu": c.mu, "Ta": c.Ta, "setup": c.setup}


def test_conditions_are_one_change_each():
    """Every condition names its records group; each changes exactly one setting of the reference,
    the one its factor names (the onset only samples the reference more finely); the reference's
    closings are the stored campaign's."""
    conds = conditions()
    assert set(AREA_MASKS) >= {"3-point", "4-point"}
    for name, c in conds.items():
        grp, cases = condition_cases(name)
        assert grp is GROUPS[c.group] and len(cases) == len(c.K)
    ref = conds["reference"]
    assert ref.variant == "base" and GROUPS[ref.group].r_obj == 1.5 and GROUPS[ref.group].shift == 0.0
    base = _settings(ref)
    for name, c in conds.items():
        changed = {k for k, v in _settings(c).items() if v != base[k]}
        if c.factor in ("reference", "onset"):
            assert not changed, name
        else:
            assert len(changed) == 1 and changed <= FACTOR_SETTINGS[c.factor], (name, changed)
    assert GROUPS["pymunk"].params == GROUPS["reference"].params.replace(engine="pymunk")
    with pytest.raises(InvalidParameterError, match="name"):
        condition_cases("nonsense")
