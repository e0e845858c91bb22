"""The 3-point grasps on the palm against the spring (:mod:`springgrasp.palm`), beside the
simulated areas."""
from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np

from ..palm import palm_window_map, palm_window_measure
from .artists import GRASP_COLORS, axes as _axes

__all__ = ["plot_palm_window"]


def plot_palm_window(geometry=None, K: Sequence[float] = (), *, Ta: float = 1.0, mu: float = 0.5, r_obj: float = 1.5,
                     sims: Sequence[tuple[str, Sequence[float], Sequence[float], Sequence[float]]] = (),
                     picks: Mapping[str, float] | None = None, ax=None, title: str = ""):
    """The palm window in the ``(K, theta2)`` plane, its measure, and simulated areas against ``K``.

    Parameters
    ----------
    geometry : Finger, optional
        Any finger; default :data:`springgrasp.TABLE1`.
    K : sequence of float
        Stiffnesses of the map [N m/rad] (increasing).
    Ta, mu, r_obj : float
        Motor torque [N m], friction coefficient [1], object radius [L].
    sims : sequence of (label, K, S, se)
        Simulated areas to draw against ``K`` on the right axis [rad], with their standard errors.
    picks : mapping of str to float, optional
        Design picks drawn as vertical lines, by label [N m/rad].
    ax : matplotlib.axes.Axes, optional
    title : str

    Returns
    -------
    dict
        ``{"ax", "ax_right", "window", "measure", "sims", "picks"}``: the axes and the artists.
    """
    ax = _axes(ax, figsize=(6.4, 3.6))
    K = np.asarray(K, dtype=float)
    t2, ok = palm_window_map(geometry, K, Ta, mu, r_obj, n=361)
    deg = np.degrees(t2)
    mesh = ax.pcolormesh(K, deg, ok.T.astype(float), shading="nearest", cmap="Greens", vmin=0.0, vmax=1.6,
                         rasterized=True)
    rows = np.flatnonzero(ok.any(axis=0))
    if rows.size:
        pad = 3.0
        ax.set_ylim(max(deg[rows[0]] - pad, 0.0), min(deg[rows[-1]] + pad, 180.0))
    ax.set_xlabel("K [N m/rad]")
    ax.set_ylabel(r"$\theta_2$ on the palm curve [deg]")
    right = ax.twinx()
    meas = palm_window_measure(geometry, K, Ta, mu, r_obj)
    (mline,) = right.plot(K, meas, color="k", lw=1.6, label="palm window (measure)")
    sim_artists = []
    for (label, Ks, S, se), style in zip(sims, ("o", "s", "^", "D")):
        art = right.errorbar(Ks, S, yerr=se, fmt=style, ms=4, capsize=2, label=label,
                             color=GRASP_COLORS["3-point"] if style == "o" else "tab:purple")
        sim_artists.append(art)
    right.set_ylabel("[rad]")
    right.set_ylim(bottom=0.0)
    pick_artists = []
    for (label, k), ls in zip((picks or {}).items(), ("--", ":", "-.")):
        pick_artists.append(ax.axvline(k, color="tab:red", ls=ls, lw=1.2, label=label))
    handles = [mline] + sim_artists + pick_artists
    right.legend(handles=handles, labels=[h.get_label() for h in handles], loc="upper right", fontsize="small")
    if title:
        ax.set_title(title)
    return {"ax": ax, "ax_right": right, "window": mesh, "measure": mline, "sims": sim_artists, "picks": pick_artists}
