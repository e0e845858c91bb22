"""Kernel-free players for the static HTML book: precomputed frames as a
matplotlib ``to_jshtml`` player with no reference to the network."""
from __future__ import annotations

import numpy as np

from .._validation import choice_arg, real_array, real_scalar
from ..plotting.artists import offline_jshtml
from ..equilibrium import EQUILIBRIUM_GRASP_TYPES
from ..geometry import TABLE1, FingerGeometry, load_geometry
from .explorers import _RegionArtists
from .framework import DPI

__all__ = ["stability_animation", "k_ranges_animation"]

def stability_animation(
    geometry: FingerGeometry | None = None,
    grasp_type: str = "3-point",
    K_values=tuple(np.round(np.arange(0.5, 6.01, 0.25), 2)),
    Ta: float = 1.0,
    mu: float = 0.5,
    r_obj: float = 1.5,
) -> str:
    """Precomputed frames of the stability region and its area as K moves
    (Figs. 10-11, 13-14) as an HTML/JavaScript player that needs no kernel.

    Parameters
    ----------
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.
    grasp_type : {"3-point", "4-point", "5-point"}, default "3-point"
        Grasp type whose region is drawn.
    K_values : sequence of float
        Spring stiffnesses [N m/rad], > 0; one frame each.
    Ta : float, default 1.0
        Motor torque [N m], > 0.
    mu : float, default 0.5
        Static friction coefficient [1].
    r_obj : float, default 1.5
        Object radius [L], > 0.

    Returns
    -------
    str
        HTML to display with ``IPython.display.HTML`` (no network reference).
    """
    from matplotlib import animation
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from ..stability import GraspPlane

    g = load_geometry(geometry)
    grasp_type = choice_arg("grasp_type", grasp_type, EQUILIBRIUM_GRASP_TYPES)
    Ks = real_array("K_values", K_values, positive=True).ravel()
    Ta = real_scalar("Ta", Ta, positive=True)
    mu = real_scalar("mu", mu)
    r_obj = real_scalar("r_obj", r_obj, positive=True)
    plane = GraspPlane(g, grasp_type, mu, r_obj)
    setup = _RegionArtists.setup(plane, 120, 8)
    fig = Figure(figsize=(10.0, 3.8), dpi=DPI)
    FigureCanvasAgg(fig)
    ax0, ax1 = fig.subplots(1, 2)
    region = _RegionArtists(ax0)
    region.set_plane(plane, setup)
    K_line = np.linspace(max(0.05, Ks.min() * 0.5), Ks.max() * 1.2, 80)
    S = plane.area_boundary(K_line / Ta)
    ax1.plot(K_line, S, color="tab:blue", lw=1.5)
    mark = ax1.axvline(Ks[0], color="k", lw=0.8, ls=":")
    point, = ax1.plot([], [], "o", color="tab:blue", ms=5)
    ax1.set_xlabel("K [N m/rad]")
    ax1.set_ylabel("S [rad]")
    ax1.set_title(f"Area of the stability region (Eq. 63), {grasp_type}", fontsize=9)
    fig.subplots_adjust(left=0.07, right=0.98, top=0.9, bottom=0.14, wspace=0.2)
    states = [_RegionArtists.state(plane, setup, float(K), Ta) for K in Ks]

    def frame(i):
        st = states[i]
        region.set_state(setup, st, f"{grasp_type}, K = {Ks[i]:g} N m/rad, mu = {mu:g}: S = {st['area']:.3f} rad")
        mark.set_xdata([Ks[i], Ks[i]])
        point.set_data([Ks[i]], [st["area"]])
        return []

    anim = animation.FuncAnimation(fig, frame, frames=len(Ks), interval=400, blit=False)
    html = anim.to_jshtml(default_mode="once")
    return offline_jshtml(html)


def k_ranges_animation(
    geometry: FingerGeometry | None = None,
    *,
    Ta_values=(0.5, 0.75, 1.0, 1.25, 1.5),
    mu: float = 0.5,
    r_obj: float = 1.5,
) -> str:
    """Precomputed frames of the K ranges for several Ta (Figs. 17, 20, 22) as
    an HTML/JavaScript player that needs no kernel (``Animation.to_jshtml``).

    Parameters
    ----------
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.
    Ta_values : sequence of float, default (0.5, 0.75, 1.0, 1.25, 1.5)
        Motor torques [N m], > 0; one frame each.
    mu : float, default 0.5
        Static friction coefficient [dimensionless], >= 0.
    r_obj : float, default 1.5
        Object radius [L], > 0.

    Returns
    -------
    str
        HTML to display with ``IPython.display.HTML``.
    """
    Ta_values = np.atleast_1d(real_array("Ta_values", Ta_values, positive=True))
    mu = real_scalar("mu", mu, nonnegative=True)
    r_obj = real_scalar("r_obj", r_obj, positive=True)
    import matplotlib.pyplot as plt
    from matplotlib import animation

    from .. import plotting

    g = TABLE1 if geometry is None else geometry
    fig, ax = plt.subplots(figsize=(7, 3))
    Ta_values = list(Ta_values)

    def frame(i):
        ax.clear()
        plotting.plot_k_ranges(g, mu=mu, r_obj=r_obj, Ta=Ta_values[i], ax=ax)
        return ax.patches

    anim = animation.FuncAnimation(fig, frame, frames=len(Ta_values), interval=700, blit=False)
    html = anim.to_jshtml(default_mode="once")
    plt.close(fig)
    return offline_jshtml(html)
