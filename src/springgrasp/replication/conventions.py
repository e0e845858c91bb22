"""The search over the conventions the paper leaves unstated (Section 5).

:class:`Reading` is one choice of every unstated convention and of every
alternative reading of the text; :func:`evaluate_readings` and
:func:`quantities` evaluate the four :data:`~springgrasp.replication.paper.QUANTITIES`
for many readings at once (Eq. 11 at the pose of each R bound);
:func:`discrete_search` is the systematic search; :func:`ratio_test` the
ratio ``K(R5min) / K(R5max)``, which depends only on J2 at the 5-point pose.

All angles in a :class:`Reading` are in degrees.  ``phi3_offset_deg`` is the
constant ``phi3 - (theta1 + theta2)`` of :mod:`springgrasp.geometry`
(``psi_sign * psi - 180``; Table 1 with ``psi_sign = +1`` gives -60).
Units: K in [N m/rad], Ta in [N m], lengths [L].
"""
from __future__ import annotations

import copy
import functools
import itertools
import math
from dataclasses import asdict, dataclass
from typing import Any, Iterable, Sequence

import numpy as np
from numpy.typing import NDArray

from .._validation import int_arg, real_array, real_scalar
from ..geometry import TABLE1, FingerGeometry
from ..kinematics import j2_entries, solve_linkage, wrap_angle
from ..grasptypes import _eq48_square, _eqs46_47
from ..rbounds import _eq35, _eq37, _eq42, r_bounds
from ..statics import _c_f1, _c_f2, _friction_lever, _friction_lever_cs, _stiffness_for_ratio
from .paper import QUANTITIES, QUANTITY_BOUNDS, paper_ratio, paper_targets, section5_inputs, within_printed_precision

__all__ = [
    "Reading",
    "DEFAULT_READING",
    "READING_REASONS",
    "OFFSET_GEOMETRY",
    "readings_searched",
    "section5_bounds",
    "evaluate_readings",
    "quantities",
    "discrete_readings",
    "discrete_search",
    "TIE_TOLERANCE",
    "ratio_test",
    "solve_ratio_offsets",
    "input_scan",
    "required_y2_over_y1",
]

_GAMMA_DEFS = ("signed", "interior", "unsigned")
_GAMMA0_DEFS = ("table", "initial")
_UNITS = ("rad", "deg")
_J2_ORDERS = ("printed", "rows swapped", "columns swapped", "rows and columns swapped", "transposed")
_VARIANTS = ("derived", "printed", "printed, R3max by Eqs. 46-47")

#: Why each alternative reading is plausible: the textual reason.
READING_REASONS: dict[str, str] = {
    "branch": "Fig. 1 does not say on which side of the line M-B the a-b joint lies (assembly branch of the a-b dyad).",
    "phi3_offset_deg": "Section 2 says only that link c and L2 are 'bounded together with a constant angle psi' (psi = 120 deg, "
                       "Table 1); whether psi is measured on one side or the other and from which end of c gives "
                       "phi3 - (theta1 + theta2) = -60, +60 (psi), -120 or +120 deg (its supplement 60 deg).",
    "gamma_def=signed": "Section 2: 'link a and phalange b are connected together with a varied angle gamma'; the signed "
                        "direction of b relative to a, with gamma_sign +/-1 and zero 0 or 180 deg (the direction of a "
                        "or of the link a seen from the joint).",
    "gamma_def=interior": "The 'angle between link a and b' read as the interior angle of the linkage at their joint, "
                          "pi - |phi2 - phi1| in [0, pi].",
    "gamma_def=unsigned": "The angle between the directions of a and b, |phi2 - phi1| in [0, pi].",
    "gamma0_def=table": "Table 1 lists gamma0 = 90 deg.",
    "gamma0_def=initial": "Eq. (6): 'gamma0 is the initial value of gamma' - read as gamma at the finger's initial "
                          "(open, straight) pose theta2 = 0, with Table 1's 90 deg being a nominal value.",
    "dgamma_unit=deg": "Table 1 gives gamma0 and psi in degrees; Eq. (6) does not say in which unit Delta gamma enters, "
                       "and K in N m per degree is a common spring catalogue unit.",
    "j2_order": "Eq. (3b) defines J2 row by row from f4 and f3; J1 (Eq. 3a) requires the rows in the order (phi4, phi3) "
                "and J3 (Eq. 3c) the columns in the order (phi1, phi2).  An implementation with the rows or columns "
                "in the other order (or J2 transposed) is a plausible slip that the printed equations do not exclude.",
    "tk_sign": "Fig. 1 does not give the positive direction of Tk; Eq. (1) uses t = [Ta, Tk] conjugate to J3's inputs, "
               "but a spring torque counted the other way flips the sign of K.",
    "mu_sign": "Section 4.2 uses mu = +/-0.2 and +/-0.5 (Fig. 10): the friction on the distal contact may point either "
               "way along the phalanx; mu = -0.5 is the other direction.",
    "variant=printed": "The R bounds as printed (Eq. 42 with L1 (cos th1 + mu sin th1), a misprint).",
    "variant=printed, R3max by Eqs. 46-47": "As printed, and R3max from the case L1 > L2 - L0 (Eqs. 46-47 as printed): "
                                             "Table 1 sits exactly on the boundary L1 = L2 - L0 of Eq. (43)'s cases.",
    "d, alpha": "The fixed link d and its angle alpha appear in Eq. (4) but not in Table 1; the paper's remark that "
                "'the term gamma is the functions of theta2' holds for every theta1 only with d = 0 (the library's "
                "default assumption), but Section 2 calls d 'a fixed link', so d != 0 is explored as a fit parameter, "
                "not as a reading.",
}


#: How each phi3 offset of the search is reached with the geometry's fields
#: (``phi3 - (theta1 + theta2) = psi_sign * psi - 180 deg``).
OFFSET_GEOMETRY = {
    -60.0: "psi_deg = 120, psi_sign = +1 (library default)",
    60.0: "psi_deg = 120, psi_sign = -1",
    -120.0: "psi_deg = 60 (the supplement of 120), psi_sign = +1",
    120.0: "psi_deg = 60 (the supplement of 120), psi_sign = -1",
}


def readings_searched() -> list[dict[str, Any]]:
    """The axes of the discrete search, their options and the textual reason for each (for the book)."""
    return [
        {"axis": "branch", "options": [1, -1], "reason": READING_REASONS["branch"]},
        {"axis": "phi3_offset_deg", "options": list(OFFSET_GEOMETRY),
         "realised_by": {f"{k:g}": v for k, v in OFFSET_GEOMETRY.items()}, "reason": READING_REASONS["phi3_offset_deg"]},
        {"axis": "gamma", "options": ["signed: gamma_sign +1/-1, zero 0/180 deg (4)", "interior", "unsigned"],
         "reason": " ".join(READING_REASONS[f"gamma_def={g}"] for g in _GAMMA_DEFS)},
        {"axis": "gamma0_def", "options": list(_GAMMA0_DEFS),
         "reason": " ".join(READING_REASONS[f"gamma0_def={g}"] for g in _GAMMA0_DEFS)},
        {"axis": "dgamma_unit", "options": list(_UNITS), "reason": READING_REASONS["dgamma_unit=deg"]},
        {"axis": "j2_order", "options": list(_J2_ORDERS), "reason": READING_REASONS["j2_order"]},
        {"axis": "tk_sign", "options": [1, -1], "reason": READING_REASONS["tk_sign"]},
        {"axis": "mu_sign", "options": [1, -1], "reason": READING_REASONS["mu_sign"]},
        {"axis": "variant", "options": list(_VARIANTS),
         "reason": " ".join(READING_REASONS[f"variant={v}"] for v in _VARIANTS[1:])},
        {"axis": "d, alpha_deg (fits only)", "options": "continuous", "reason": READING_REASONS["d, alpha"]},
    ]


@dataclass(frozen=True)
class Reading:
    """One choice of every unstated convention and text reading (angles [deg]).

    Attributes
    ----------
    branch : {+1, -1}
        Assembly branch of the a-b dyad (:class:`FingerGeometry.branch`).
    phi3_offset_deg : float
        ``phi3 - (theta1 + theta2)`` [deg]; Table 1 default -60.
    gamma_def : {"signed", "interior", "unsigned"}
        ``"signed"``: ``gamma = gamma_sign (phi2 - phi1) + gamma_offset``;
        ``"interior"``: ``pi - |phi2 - phi1|``; ``"unsigned"``: ``|phi2 - phi1|``
        (``phi2 - phi1`` wrapped to ``(-pi, pi]``).
    gamma_sign : {+1, -1}
        Only for ``"signed"``.
    gamma_offset_deg : float
        Only for ``"signed"`` [deg].
    gamma0_def : {"table", "initial"}
        ``gamma0 = 90 deg`` (Table 1), or ``gamma`` at ``theta2 = 0`` (same
        ``theta1`` as the pose; irrelevant when ``d = 0``).
    dgamma_unit : {"rad", "deg"}
        Unit of ``gamma - gamma0`` in Eq. (6).
    j2_order : str
        ``"printed"`` (Eq. 3b), ``"rows swapped"``, ``"columns swapped"``,
        ``"rows and columns swapped"``, ``"transposed"``.
    tk_sign : {+1, -1}
        Sign of the spring torque: ``K`` is multiplied by it.
    mu_sign : {+1, -1}
        Sign of the friction coefficient used in the R bounds.
    variant : str
        R bounds ``"derived"``, ``"printed"`` (Eq. 42 misprint), or
        ``"printed, R3max by Eqs. 46-47"``.
    d : float
        Fixed link [L]; 0 for every discrete reading.
    alpha_deg : float
        Direction of ``d`` [deg].
    """

    branch: int = 1
    phi3_offset_deg: float = -60.0
    gamma_def: str = "signed"
    gamma_sign: int = 1
    gamma_offset_deg: float = 0.0
    gamma0_def: str = "table"
    dgamma_unit: str = "rad"
    j2_order: str = "printed"
    tk_sign: int = 1
    mu_sign: int = 1
    variant: str = "derived"
    d: float = 0.0
    alpha_deg: float = 0.0

    def __post_init__(self) -> None:
        for name, allowed in (("gamma_def", _GAMMA_DEFS), ("gamma0_def", _GAMMA0_DEFS), ("dgamma_unit", _UNITS),
                              ("j2_order", _J2_ORDERS), ("variant", _VARIANTS)):
            if getattr(self, name) not in allowed:
                raise ValueError(f"{name} must be one of {allowed}, got {getattr(self, name)!r}")
        for name in ("branch", "gamma_sign", "tk_sign", "mu_sign"):
            if getattr(self, name) not in (1, -1):
                raise ValueError(f"{name} must be +1 or -1")

    def geometry(self, base: FingerGeometry = TABLE1) -> FingerGeometry:
        """The :class:`FingerGeometry` of this reading (linkage part).  ``gamma`` is
        computed by this module, so the geometry's own gamma convention is the default."""
        return base.replace(branch=self.branch, psi_deg=self.phi3_offset_deg + 180.0, psi_sign=1,
                            d=self.d, alpha_deg=self.alpha_deg)

    def label(self) -> str:
        """Short human-readable description of what differs from :data:`DEFAULT_READING`."""
        parts = []
        for k, v in asdict(self).items():
            if v != getattr(DEFAULT_READING, k):
                if k in ("gamma_sign", "gamma_offset_deg") and self.gamma_def != "signed":
                    continue
                parts.append(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}")
        return ", ".join(parts) if parts else "default conventions"

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


#: The library's default conventions (TABLE1): this model.
DEFAULT_READING = Reading()

# --------------------------------------------------------------------------- R bounds at the poses
def section5_bounds(mu: float = 0.5, r_obj: float = 1.5, variant: str = "derived",
                    geometry: FingerGeometry = TABLE1) -> dict[str, dict[str, float]]:
    """R bound and pose of each of :data:`QUANTITIES`, for a friction coefficient of either sign.

    The poses (Eqs. 22-23, 39-41, 44-48) do not depend on ``mu``; they come
    from :func:`springgrasp.rbounds.r_bounds` (with ``|mu|``).  The R values
    are re-evaluated from the closed forms with the signed ``mu`` (Eqs. 36,
    37, 42, 43); for ``mu >= 0`` they equal :mod:`springgrasp.rbounds`'s
    (tested).  Cached; a fresh copy is returned.

    Parameters
    ----------
    mu : float
        Friction coefficient, either sign [dimensionless].
    r_obj : float
        Object radius [L].
    variant : {"derived", "printed", "printed, R3max by Eqs. 46-47"}
        R-bound formulas.
    geometry : FingerGeometry
        Only ``L0``, ``L1``, ``L2`` are used.

    Returns
    -------
    dict
        ``{quantity: {"R", "theta1", "theta2", "p1", "p2", "feasible"}}`` (angles [rad]).
    """
    mu = real_scalar("mu", mu)
    r_obj = real_scalar("r_obj", r_obj, positive=True)
    return copy.deepcopy(_section5_bounds_cached(mu, r_obj, variant, geometry))


@functools.lru_cache(maxsize=256)
def _section5_bounds_cached(mu: float, r_obj: float, variant: str, geometry: FingerGeometry):
    return _section5_bounds(mu, r_obj, variant, geometry)


def _section5_bounds(mu: float = 0.5, r_obj: float = 1.5, variant: str = "derived",
                     geometry: FingerGeometry = TABLE1) -> dict[str, dict[str, float]]:
    """Uncached body of :func:`section5_bounds`."""
    g = geometry
    base_variant = "derived" if variant == "derived" else "printed"
    b = r_bounds(g, abs(mu), r_obj, variant=base_variant)
    out: dict[str, dict[str, float]] = {}
    for q, (gt, end) in QUANTITY_BOUNDS.items():
        bp = b[gt][end]
        out[q] = {k: float(getattr(bp, k)) for k in ("R", "theta1", "theta2", "p1", "p2")}
        out[q]["feasible"] = bool(bp.feasible)
    L0, L1, L2 = g.L0, g.L1, g.L2
    # 5-point pose: p1 = L0, p2 = L1 - L0 (Eq. 15)
    t1, t2 = out["K(R5min)"]["theta1"], out["K(R5min)"]["theta2"]
    p1, p2 = out["K(R5min)"]["p1"], out["K(R5min)"]["p2"]
    G = float(_friction_lever(t2, mu))
    cf1 = float(_c_f1(t1, mu))  # Eq. 13
    cf2 = float(_c_f2(t1, t2, mu))  # Eq. 14
    num, den = _eq35(L1, p2, G)
    out["K(R5max)"]["R"] = num / den  # Eq. 36
    num, den = _eq37(L1, p1, p2, G, cf1, cf2)
    out["K(R5min)"]["R"] = num / den  # Eq. 37
    # enveloping pose (Eqs. 39-41), Eq. 42
    e = out["K(R4min)"]
    t1, t2, p2 = e["theta1"], e["theta2"], e["p2"]
    cf1 = float(_c_f1(t1, mu))  # Eq. 13
    lever = float(_friction_lever(t2, mu)) if variant == "derived" else cf1
    num, den = _eq42(L1, p2, lever, cf1, mu)
    e["R"] = num / den  # Eq. 42
    # 3-point maximum (Eq. 43)
    t = out["K(R3max)"]
    if variant == "printed, R3max by Eqs. 46-47":
        H3 = math.sqrt(max(_eq48_square(L0, L1, L2, r_obj), 0.0))  # Eq. 48
        c2, _, s2 = _eqs46_47(L0, L1, L2, r_obj, H3)  # Eqs. 46, 47 as printed
        num, den = _eq35(L1, L2, _friction_lever_cs(c2, s2, mu))
    else:
        num, den = _eq35(L1, t["p2"], float(_friction_lever(t["theta2"], mu)))
    t["R"] = num / den  # Eq. 43
    return out


# --------------------------------------------------------------------------- evaluation
def _linkage(theta1: NDArray, theta2: NDArray, branch: int, offsets_deg: NDArray, d: float = 0.0,
             alpha_deg: float = 0.0, base: FingerGeometry = TABLE1):
    """phi1, phi2 and J2 at poses for many phi3 offsets at once, shape ``(n_offsets, n_poses)``.

    ``phi3 = theta1 + theta2 + offset`` enters the loop only through
    ``theta2 + offset``, so a geometry with offset 0 evaluated at
    ``theta2 + offset`` gives every offset in one vectorised call.
    """
    g0 = base.replace(branch=branch, psi_deg=180.0, psi_sign=1, d=d, alpha_deg=alpha_deg)
    off = np.radians(np.atleast_1d(np.asarray(offsets_deg, dtype=float)))[:, None]
    th1 = np.broadcast_to(np.asarray(theta1, dtype=float)[None, :], (off.shape[0], len(theta1)))
    th2 = np.asarray(theta2, dtype=float)[None, :] + off
    pose = solve_linkage(th1, th2, g0, strict=False)
    X1, Y1, X2, Y2 = j2_entries(pose, g0)
    return pose.phi1, pose.phi2, X1, Y1, X2, Y2, pose.closes


def _j2_reorder(order: str, X1, Y1, X2, Y2):
    if order == "printed":
        return X1, Y1, X2, Y2
    if order == "rows swapped":
        return X2, Y2, X1, Y1
    if order == "columns swapped":
        return Y1, X1, Y2, X2
    if order == "rows and columns swapped":
        return Y2, X2, Y1, X1
    return X1, X2, Y1, Y2  # transposed


def _gamma(defn: str, sign: int, offset_deg: float, phi1, phi2):
    rel = wrap_angle(phi2 - phi1)
    if defn == "signed":
        return wrap_angle(sign * rel + math.radians(offset_deg))
    if defn == "interior":
        return math.pi - np.abs(rel)
    return np.abs(rel)


def evaluate_readings(readings: Sequence[Reading], Ta: float = 1.0, mu: float | None = None,
                      r_obj: float | None = None, geometry: FingerGeometry = TABLE1) -> NDArray[np.float64]:
    """The four :data:`QUANTITIES` for each reading, shape ``(len(readings), 4)`` [N m / rad].

    Parameters
    ----------
    readings : sequence of Reading
        The readings to evaluate.
    Ta : float
        Motor torque [N m]; K is proportional to it.
    mu, r_obj : float, optional
        Friction coefficient (its sign is taken from each reading's ``mu_sign``) and object radius;
        default Section 5's 0.5 and 1.5.
    geometry : FingerGeometry
        Lengths (Table 1 default); the linkage conventions come from the readings.

    Returns
    -------
    ndarray
        NaN where the linkage cannot close at a pose or Eq. (11) is singular.  The
    linkage is solved once per (branch, phi3 offset, d, alpha) group.
    """
    Ta = real_scalar("Ta", Ta, positive=True)
    mu = None if mu is None else real_scalar("mu", mu)
    r_obj = None if r_obj is None else real_scalar("r_obj", r_obj, positive=True)
    inp = section5_inputs()
    mu = inp["mu"] if mu is None else mu
    r_obj = inp["r_obj"] if r_obj is None else r_obj
    bounds_cache: dict[tuple[int, str], dict] = {}
    out = np.full((len(readings), len(QUANTITIES)), np.nan)
    groups: dict[tuple, list[int]] = {}
    for i, rd in enumerate(readings):
        groups.setdefault((rd.branch, rd.d, rd.alpha_deg), []).append(i)
    # poses are the same for every variant and sign of mu
    ref = section5_bounds(abs(mu), r_obj, "derived", geometry)
    th1 = np.array([ref[q]["theta1"] for q in QUANTITIES])
    th2 = np.array([ref[q]["theta2"] for q in QUANTITIES])
    th1_all = np.concatenate([th1, th1])
    th2_all = np.concatenate([th2, np.zeros_like(th2)])  # second half: initial poses theta2 = 0
    for (branch, d, alpha), idx in groups.items():
        offs = sorted({readings[i].phi3_offset_deg for i in idx})
        phi1, phi2, X1, Y1, X2, Y2, closes = _linkage(th1_all, th2_all, branch, np.array(offs), d, alpha, geometry)
        row_of = {o: j for j, o in enumerate(offs)}
        for i in idx:
            rd = readings[i]
            key = (rd.mu_sign, rd.variant)
            if key not in bounds_cache:
                bounds_cache[key] = section5_bounds(rd.mu_sign * abs(mu), r_obj, rd.variant, geometry)
            R = np.array([bounds_cache[key][q]["R"] for q in QUANTITIES])
            j = row_of[rd.phi3_offset_deg]
            p1, p2 = phi1[j], phi2[j]
            gam = _gamma(rd.gamma_def, rd.gamma_sign, rd.gamma_offset_deg, p1, p2)
            gamma0 = gam[4:] if rd.gamma0_def == "initial" else geometry.gamma0
            dg = wrap_angle(gam[:4] - gamma0)
            if rd.dgamma_unit == "deg":
                dg = np.degrees(dg)
            x1, y1, x2, y2 = _j2_reorder(rd.j2_order, X1[j, :4], Y1[j, :4], X2[j, :4], Y2[j, :4])
            K = rd.tk_sign * _stiffness_for_ratio(R, Ta, dg, x1, y1, x2, y2)
            K = np.where(closes[j, :4] & np.isfinite(K), K, np.nan)
            out[i] = K
    return out


def quantities(reading: Reading = DEFAULT_READING, Ta: float = 1.0, **kw: Any) -> dict[str, float]:
    """The four :data:`QUANTITIES` for one reading, as a dict [N m / rad].

    Parameters
    ----------
    reading : Reading
        Default: :data:`DEFAULT_READING` (this model).
    Ta : float
        Motor torque [N m].
    **kw
        ``mu``, ``r_obj``, ``geometry`` as in :func:`evaluate_readings`.
    """
    v = evaluate_readings([reading], Ta=Ta, **kw)[0]
    return {q: float(x) for q, x in zip(QUANTITIES, v)}


# --------------------------------------------------------------------------- discrete search
def discrete_readings(full: bool = True) -> list[Reading]:
    """All discrete readings with ``d = 0``.

    Parameters
    ----------
    full : bool
        Conventions and readings (True) or the 64 conventions only (False).

    ``full=False``: the conventions only (search part 1): branch (2) x phi3
    offset in {-60, +60, -120, +120} (4; covers psi_sign = +/-1 with psi = 120
    and its supplement) x gamma_sign (2) x gamma zero in {0, 180} (2) x R-bound
    variant {derived, printed} (2) = 64.  ``full=True`` adds the readings
    (part 2): gamma definition {signed (4 sign/zero combinations), interior,
    unsigned}, gamma0 {Table 1, initial pose}, Delta gamma in {rad, deg}, five
    J2 orders, spring-torque sign, friction sign and a third R-bound variant:
    2 x 4 x 6 x 2 x 2 x 5 x 2 x 2 x 3 = 11520.
    """
    out = []
    offsets = (-60.0, 60.0, -120.0, 120.0)
    if not full:
        for br, off, gs, go, var in itertools.product((1, -1), offsets, (1, -1), (0.0, 180.0), ("derived", "printed")):
            out.append(Reading(branch=br, phi3_offset_deg=off, gamma_sign=gs, gamma_offset_deg=go, variant=var))
        return out
    gammas = [("signed", gs, go) for gs in (1, -1) for go in (0.0, 180.0)] + [("interior", 1, 0.0), ("unsigned", 1, 0.0)]
    for br, off, (gd, gs, go), g0, unit, j2, tk, ms, var in itertools.product(
        (1, -1), offsets, gammas, _GAMMA0_DEFS, _UNITS, _J2_ORDERS, (1, -1), (1, -1), _VARIANTS
    ):
        out.append(Reading(branch=br, phi3_offset_deg=off, gamma_def=gd, gamma_sign=gs, gamma_offset_deg=go,
                           gamma0_def=g0, dgamma_unit=unit, j2_order=j2, tk_sign=tk, mu_sign=ms, variant=var))
    return out


def _logerr(K: NDArray, target: NDArray) -> NDArray:
    """``|log(K / target)|``; inf where K is not positive or not finite."""
    with np.errstate(divide="ignore", invalid="ignore"):
        e = np.abs(np.log(K / target))
    return np.where(np.isfinite(e) & (K > 0), e, np.inf)


#: Two readings whose log-errors (``|log(K / K_paper)|``) differ by less than this are tied
#: [dimensionless].  Equivalent readings (the same K through a different but equivalent set of
#: conventions) differ by a few ulp, and which of them wins an ``argmin`` depends on the CPU's
#: floating point; genuinely different readings differ by more than 1e-6 in the search.
TIE_TOLERANCE = 1e-9


def _n_differences(reading: Reading) -> int:
    """How many conventions of ``reading`` differ from :data:`DEFAULT_READING` (the parts of its label)."""
    n = 0
    for k, v in asdict(reading).items():
        if v != getattr(DEFAULT_READING, k):
            if k in ("gamma_sign", "gamma_offset_deg") and reading.gamma_def != "signed":
                continue  # not part of an unsigned reading (as in Reading.label)
            n += 1
    return n


def _best_reading_index(err: NDArray, readings: Sequence[Reading], tol: float = TIE_TOLERANCE) -> int:
    """Index of the reading with the smallest error, ties broken by a stated rule.

    Every reading whose error lies within ``tol`` of the smallest is tied;
    among them the simplest wins (the fewest conventions that differ from
    :data:`DEFAULT_READING`), then the first in the order of ``readings``.
    The pick is therefore the same on every machine, where a bare ``argmin``
    picks whichever of two equivalent readings is a few ulp smaller there.

    Parameters
    ----------
    err : array, shape (n,)
        Error of each reading [dimensionless]; ``inf`` for an undefined one.
    readings : sequence of Reading, length n
    tol : float
        Tie tolerance on ``err`` [dimensionless].

    Returns
    -------
    int
    """
    err = np.asarray(err, dtype=float)
    m = float(np.min(err))
    if not math.isfinite(m):
        return 0
    tied = np.flatnonzero(err <= m + tol)
    return int(min(tied, key=lambda i: (_n_differences(readings[i]), int(i))))


def _rank_readings(n_bad: NDArray, worst: NDArray, readings: Sequence[Reading],
                   tol: float = TIE_TOLERANCE, simplicity: NDArray | None = None) -> NDArray:
    """Order of ``readings`` by ``n_bad`` (ascending), then ``worst`` with ties within ``tol``.

    Readings with the same ``n_bad`` whose ``worst`` values lie within ``tol``
    of the first of their run (in ascending order of ``worst``) form one tied
    group; a group is ordered by the rule of :func:`_best_reading_index`
    (simplest first, then the order of ``readings``).  ``simplicity`` (the
    :func:`_n_differences` of every reading) may be given to save its
    computation.

    Returns
    -------
    array of int
        A permutation of ``range(len(readings))``.
    """
    n_bad = np.asarray(n_bad)
    worst = np.asarray(worst, dtype=float)
    order = np.lexsort((worst, n_bad))
    nb, w = n_bad[order], worst[order]
    group = np.empty(len(order), dtype=np.int64)
    g, start_nb, start_w = -1, None, None
    for j in range(len(order)):
        if start_nb is None or nb[j] != start_nb or not (w[j] <= start_w + tol or w[j] == start_w):
            g += 1
            start_nb, start_w = nb[j], w[j]
        group[order[j]] = g
    if simplicity is None:
        simplicity = np.array([_n_differences(r) for r in readings], dtype=np.int64)
    return np.lexsort((np.arange(len(readings)), simplicity, group))


def discrete_search(readings: Sequence[Reading] | None = None, top: int = 10) -> dict[str, Any]:
    """Evaluate every reading and summarise.

    Parameters
    ----------
    readings : sequence of Reading, optional
        Default: :func:`discrete_readings` ``(full=True)``.
    top : int
        Number of best joint readings to list.

    Returns a dict with ``n_readings``, ``n_distinct_outcomes``, ``values``
    (array ``(n, 4)``), ``readings``, ``per_quantity`` (best reading for each
    quantity alone: cherry-picked, and how many readings fall within 2 % /
    10 % / printed precision of it), ``joint`` (the ``top`` readings with the
    smallest worst log-error over all four quantities), and ``sign`` counts.
    """
    top = int_arg("top", top, 1)
    readings = list(discrete_readings(True) if readings is None else readings)
    vals = evaluate_readings(readings)
    tgt = paper_targets()
    err = _logerr(vals, tgt[None, :])
    rounded = np.where(np.isfinite(vals), np.round(np.where(np.isfinite(vals), vals, 0.0), 9), np.inf)
    n_distinct = len({tuple(r) for r in rounded})
    per_q = {}
    for k, q in enumerate(QUANTITIES):
        i = _best_reading_index(err[:, k], readings)
        rel = vals[:, k] / tgt[k] - 1
        per_q[q] = {
            "best_value": float(vals[i, k]),
            "best_rel_error": float(rel[i]),
            "best_reading": readings[i].to_dict(),
            "best_reading_label": readings[i].label(),
            "n_within_printed_precision": int(sum(within_printed_precision(v, tgt[k]) for v in vals[:, k])),
            "n_within_2pct": int(np.sum(np.abs(rel) < 0.02)),
            "n_within_10pct": int(np.sum(np.abs(rel) < 0.10)),
            "n_positive": int(np.sum(vals[:, k] > 0)),
            "n_finite": int(np.sum(np.isfinite(vals[:, k]))),
        }
    worst = err.max(axis=1)
    # rank: first by the number of quantities with the wrong sign (or undefined), then by the
    # worst |log(|K| / K_paper)|, so that a ranking exists even where no reading is all-positive
    n_bad = np.sum(~(vals > 0), axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        mag = np.abs(np.log(np.abs(vals) / tgt[None, :]))
    mag_worst = np.where(np.isfinite(mag), mag, np.inf).max(axis=1)
    order = _rank_readings(n_bad, mag_worst, readings)[:top]
    joint = [{
        "reading": readings[i].to_dict(),
        "label": readings[i].label(),
        "values": {q: float(vals[i, k]) for k, q in enumerate(QUANTITIES)},
        "rel_errors": {q: float(vals[i, k] / tgt[k] - 1) for k, q in enumerate(QUANTITIES)},
        "n_wrong_sign_or_undefined": int(n_bad[i]),
        "worst_abs_log_error": float(worst[i]),
        "worst_factor": float(math.exp(worst[i])) if math.isfinite(worst[i]) else None,
        "worst_factor_ignoring_sign": float(math.exp(mag_worst[i])) if math.isfinite(mag_worst[i]) else None,
    } for i in order]
    n_all_positive = int(np.sum(np.all(vals > 0, axis=1)))
    return {
        "n_readings": len(readings),
        "n_distinct_outcomes": n_distinct,
        "n_all_four_positive": n_all_positive,
        "n_all_four_within_2pct": int(np.sum(np.all(np.abs(vals / tgt - 1) < 0.02, axis=1))),
        "n_all_four_within_factor_2": int(np.sum(worst < math.log(2.0))),
        "per_quantity": per_q,
        "joint": joint,
        "values": vals,
        "readings": readings,
    }


# --------------------------------------------------------------------------- ratio test
def _ratio_from_j2(R5min, R5max, X1, Y1, X2, Y2):
    num = lambda R: R * (Y2 - Y1) + Y1  # noqa: E731
    den = lambda R: R * (X2 + Y2 - X1 - Y1) + X1 + Y1  # noqa: E731
    with np.errstate(divide="ignore", invalid="ignore"):
        return (num(R5min) / den(R5min)) / (num(R5max) / den(R5max))


def _five_point_ratio(offsets_deg, branch: int, j2_order: str = "printed", mu_sign: int = 1, d: float = 0.0,
                      alpha_deg: float = 0.0, geometry: FingerGeometry = TABLE1) -> NDArray[np.float64]:
    inp = section5_inputs()
    b = section5_bounds(mu_sign * inp["mu"], inp["r_obj"], "derived", geometry)
    p = b["K(R5min)"]
    _, _, X1, Y1, X2, Y2, closes = _linkage(np.array([p["theta1"]]), np.array([p["theta2"]]), branch,
                                            np.asarray(offsets_deg, dtype=float), d, alpha_deg, geometry)
    x1, y1, x2, y2 = _j2_reorder(j2_order, X1[:, 0], Y1[:, 0], X2[:, 0], Y2[:, 0])
    r = _ratio_from_j2(b["K(R5min)"]["R"], b["K(R5max)"]["R"], x1, y1, x2, y2)
    return np.where(closes[:, 0], r, np.nan)

def required_y2_over_y1(ratio: float | None = None, mu: float | None = None, r_obj: float | None = None) -> float:
    """``Y2 / Y1`` at the 5-point pose that a ``d = 0`` linkage needs for a given
    ``K(R5min) / K(R5max)`` (default: the paper's), with the derived R5min, R5max.

    With ``d = 0``, ``X1 + Y1 = X2 + Y2 = 1``, the denominator of Eq. (11) is
    ``gamma - gamma0`` at both bounds, and the ratio is
    ``(R5min s + Y1) / (R5max s + Y1)`` with ``s = Y2 - Y1``; solving for
    ``s / Y1`` gives ``Y2 / Y1 = 1 + (rho - 1) / (R5min - rho R5max)``.

    Parameters
    ----------
    ratio : float, optional
        Target ``rho``; default the paper's (:func:`paper_ratio`).
    mu, r_obj : float, optional
        Default Section 5's inputs.
    """
    ratio = None if ratio is None else real_scalar("ratio", ratio)
    mu = None if mu is None else real_scalar("mu", mu)
    r_obj = None if r_obj is None else real_scalar("r_obj", r_obj, positive=True)
    inp = section5_inputs()
    b = section5_bounds(inp["mu"] if mu is None else mu, inp["r_obj"] if r_obj is None else r_obj)
    rho = paper_ratio()["value"] if ratio is None else ratio
    r1, r2 = b["K(R5min)"]["R"], b["K(R5max)"]["R"]
    return 1.0 + (rho - 1.0) / (r1 - rho * r2)


def ratio_test(offsets_deg: Iterable[float] = (-60.0, 60.0, -120.0, 120.0)) -> list[dict[str, Any]]:
    """``K(R5min) / K(R5max)`` at the 5-point pose per convention (d = 0).

    Parameters
    ----------
    offsets_deg : iterable of float
        phi3 offsets [deg] to tabulate.

    Depends only on J2 there and on R5min, R5max: per branch, phi3 offset, J2
    order and friction sign (the R-bound variant does not change R5min or
    R5max; gamma, gamma0, its unit and the sign of Tk cancel).
    """
    iterable = hasattr(offsets_deg, "__iter__") and not isinstance(offsets_deg, (str, bytes))
    offsets_deg = [float(v) for v in real_array("offsets_deg", list(offsets_deg) if iterable else offsets_deg).ravel()]
    target = paper_ratio()
    rows = []
    for br, j2, ms in itertools.product((1, -1), _J2_ORDERS, (1, -1)):
        rs = _five_point_ratio(list(offsets_deg), br, j2, ms)
        for off, r in zip(offsets_deg, rs):
            rows.append({"branch": br, "phi3_offset_deg": float(off), "j2_order": j2, "mu_sign": ms,
                         "ratio": float(r) if np.isfinite(r) else None,
                         "rel_error": float(r / target["value"] - 1) if np.isfinite(r) else None})
    return rows


def solve_ratio_offsets(step_deg: float = 0.01, j2_orders: Sequence[str] = _J2_ORDERS,
                        mu_signs: Sequence[int] = (1, -1)) -> list[dict[str, Any]]:
    """phi3 offsets in [-180, 180) (d = 0) at which the 5-point ratio equals the paper's.

    Parameters
    ----------
    step_deg : float
        Scan step [deg].
    j2_orders : sequence of str
        J2 orders to scan (see :class:`Reading`).
    mu_signs : sequence of int
        Friction signs to scan.

    A vectorised scan over offsets with step ``step_deg`` finds the sign
    changes of ``ratio - target``; each root is refined by bisection.  Sign
    changes across a pole (the ratio's denominator vanishing) are dropped.
    """
    step_deg = real_scalar("step_deg", step_deg, positive=True)
    from scipy.optimize import brentq

    target = paper_ratio()["value"]
    grid = np.arange(-180.0, 180.0 + step_deg / 2, step_deg)
    roots = []
    for br, j2, ms in itertools.product((1, -1), j2_orders, mu_signs):
        f = _five_point_ratio(grid, br, j2, ms) - target
        s = np.sign(f)
        idx = np.flatnonzero(np.isfinite(f[:-1]) & np.isfinite(f[1:]) & (s[:-1] * s[1:] < 0))
        for i in idx:
            if abs(f[i]) + abs(f[i + 1]) > 0.5:  # jump across a pole, not a root
                continue
            g = lambda x: float(_five_point_ratio([x], br, j2, ms)[0] - target)  # noqa: E731
            x = brentq(g, grid[i], grid[i + 1], xtol=1e-9)
            roots.append({"branch": br, "j2_order": j2, "mu_sign": ms, "phi3_offset_deg": float((x + 180) % 360 - 180),
                          "psi_deg_if_psi_sign_plus": float((x + 180) % 360),
                          "nearest_multiple_of_15_deg": float(15 * round(x / 15))})
    return roots


def input_scan(mus: Sequence[float] | None = None, r_objs: Sequence[float] | None = None,
               reading: Reading = DEFAULT_READING) -> dict[str, Any]:
    """Exploration outside the text: the four quantities over a grid of ``mu`` and ``r_obj``.

    Parameters
    ----------
    mus, r_objs : sequence of float, optional
        Grid; default 21 values of mu in [0, 1] and 25 of r_obj in [0.55, 1.75].
    reading : Reading
        Conventions (default: this model).

    Section 5 states ``mu = 0.5`` and ``r_obj = 1.5``; this scan only asks whether other inputs would
    give the paper's numbers under the default conventions (a check of a misreported input, not a
    reading).  Returns the grid, the 5-point ratio and the best points by worst |log error| and by ratio.
    """
    mus = None if mus is None else real_array("mus", mus, nonnegative=True)
    r_objs = None if r_objs is None else real_array("r_objs", r_objs, positive=True)
    mus = np.round(np.linspace(0.0, 1.0, 21), 10) if mus is None else np.asarray(mus, dtype=float)
    r_objs = np.round(np.linspace(0.55, 1.75, 25), 10) if r_objs is None else np.asarray(r_objs, dtype=float)
    tgt = paper_targets()
    pts = []
    for mu in mus:
        for r in r_objs:
            try:
                K = evaluate_readings([reading], mu=float(mu), r_obj=float(r))[0]
            except ValueError:
                continue
            with np.errstate(divide="ignore", invalid="ignore"):
                ratio = K[0] / K[1]
            pts.append({"mu": float(mu), "r_obj": float(r), "values": {q: float(v) for q, v in zip(QUANTITIES, K)},
                        "ratio": float(ratio), "worst_abs_log_error": float(_logerr(K, tgt).max())})
    finite = [p for p in pts if math.isfinite(p["ratio"])]
    target = paper_ratio()["value"]
    return {
        "kind": "exploration of inputs other than the stated mu = 0.5, r_obj = 1.5 (not a reading of the text)",
        "reading": reading.to_dict(), "n_points": len(pts),
        "n_all_four_positive": sum(1 for p in pts if all(v > 0 for v in p["values"].values())),
        "best_by_worst_log_error": sorted([p for p in pts if math.isfinite(p["worst_abs_log_error"])],
                                          key=lambda p: p["worst_abs_log_error"])[:5],
        "closest_ratio": sorted(finite, key=lambda p: abs(p["ratio"] - target))[:5],
        "points": pts,
    }
