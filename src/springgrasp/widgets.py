"""Interactive explorers for the notebooks (ipywidgets), and kernel-free
animations for the static HTML book (matplotlib ``to_jshtml``).

The widgets only wire sliders to library functions: an impossible combination
(an invalid geometry, a linkage that cannot close, an object too large) shows a
one-line message in the output area, never a traceback.

Units: the sliders set ``Ta`` [N m], ``K`` [N m/rad], ``mu`` [1] and ``r_obj`` [L].
"""
from __future__ import annotations

from typing import Any, Callable

import numpy as np

from ._validation import real_array, real_scalar
from .errors import InvalidParameterError
from .geometry import TABLE1, FingerGeometry

__all__ = ["safe_render", "ranges_explorer", "stability_explorer", "k_ranges_animation", "offline_jshtml"]


def safe_render(render: Callable[..., Any], **kwargs: Any) -> str | None:
    """Call ``render(**kwargs)``; on invalid input return the message instead of raising.

    Parameters
    ----------
    render : callable
        Drawing function, called as ``render(**kwargs)``.
    **kwargs
        Keyword arguments passed to ``render``.

    Returns
    -------
    str or None
        ``None`` when ``render`` succeeded, else a short message naming the
        offending parameter.
    """
    try:
        render(**kwargs)
    except InvalidParameterError as exc:
        return f"Cannot draw this combination: {exc}"
    return None


def _wire(controls: dict, render: Callable[..., Any], out: Any, msg: Any) -> None:
    """Redraw ``render(**values)`` into ``out`` whenever a control changes (and
    once now); an invalid combination puts its message into ``msg`` instead."""

    def update(*_: Any) -> None:
        out.clear_output(wait=True)
        with out:
            problem = safe_render(render, **{k: c.value for k, c in controls.items()})
        msg.value = "" if problem is None else f"<b>{problem}</b>"

    for c in controls.values():
        c.observe(update, names="value")
    update()


def _geometry_from(base: FingerGeometry, **changes: Any) -> FingerGeometry:
    return base.replace(**changes)


def ranges_explorer(geometry: FingerGeometry | None = None):
    """Sliders for Ta, mu, r_obj and the link lengths: redraw the gripper at the
    5-point pose and the K range of every grasp type (Figs. 5, 17).

    Parameters
    ----------
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`; the sliders start at its link lengths.

    Returns
    -------
    ipywidgets.Widget
    """
    import ipywidgets as w
    import matplotlib.pyplot as plt

    from . import plotting

    base = TABLE1 if geometry is None else geometry
    sliders = dict(
        Ta=w.FloatSlider(value=1.0, min=0.1, max=2.0, step=0.1, description="Ta [N m]"),
        mu=w.FloatSlider(value=0.5, min=0.0, max=1.0, step=0.05, description="mu"),
        r_obj=w.FloatSlider(value=1.5, min=0.5, max=2.5, step=0.05, description="r_obj"),
        L1=w.FloatSlider(value=base.L1, min=0.8, max=2.5, step=0.05, description="L1"),
        L2=w.FloatSlider(value=base.L2, min=0.8, max=3.0, step=0.05, description="L2"),
        a=w.FloatSlider(value=base.a, min=0.3, max=1.5, step=0.05, description="a"),
        b=w.FloatSlider(value=base.b, min=0.3, max=2.0, step=0.05, description="b"),
        c=w.FloatSlider(value=base.c, min=0.2, max=1.5, step=0.05, description="c"),
    )
    out = w.Output()
    msg = w.HTML()

    def render(Ta, mu, r_obj, L1, L2, a, b, c):
        g = _geometry_from(base, L1=L1, L2=L2, a=a, b=b, c=c)
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
        try:
            plotting.draw_grasp(g, "5-point", mu=mu, r_obj=r_obj, Ta=Ta, bound="max", ax=axes[0])
            plotting.plot_k_ranges(g, mu=mu, r_obj=r_obj, Ta=Ta, ax=axes[1])
            fig.tight_layout()
            plt.show()
        finally:
            plt.close(fig)

    _wire(sliders, render, out, msg)
    return w.VBox([w.HBox([w.VBox(list(sliders.values())[:4]), w.VBox(list(sliders.values())[4:])]), msg, out])


def stability_explorer(geometry: FingerGeometry | None = None):
    """Sliders for K, Ta, mu, r_obj and the grasp type: redraw the equilibrium
    curve, the stability region in the grasp-state plane (Figs. 9-10, 12-13)
    and the curve S(K) with the current K marked (Figs. 11, 14).

    Parameters
    ----------
    geometry : FingerGeometry, optional
        Finger geometry; default :data:`springgrasp.TABLE1`.

    Returns
    -------
    ipywidgets.Widget
    """
    import ipywidgets as w
    import matplotlib.pyplot as plt

    from . import plotting_stability as ps

    base = TABLE1 if geometry is None else geometry
    sliders = dict(
        K=w.FloatSlider(value=2.5, min=0.1, max=8.0, step=0.1, description="K [N m/rad]"),
        Ta=w.FloatSlider(value=1.0, min=0.1, max=2.0, step=0.1, description="Ta [N m]"),
        mu=w.FloatSlider(value=0.5, min=0.0, max=1.0, step=0.05, description="mu"),
        r_obj=w.FloatSlider(value=1.5, min=0.8, max=2.0, step=0.05, description="r_obj"),
    )
    grasp_type = w.ToggleButtons(options=["3-point", "4-point", "5-point"], value="3-point", description="grasp",
                           style={"button_width": "80px"}, layout=w.Layout(margin="0 0 0 40px"))
    out = w.Output()
    msg = w.HTML()

    def render(K, Ta, mu, r_obj, grasp_type):
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
        try:
            ps.plot_stability_region(base, grasp_type, K, Ta, mu, r_obj, ax=axes[0], n_grid=150)
            ps.plot_area_vs_k(base, grasp_type, np.linspace(0.05, 8.0, 60), Ta, r_obj, mus=(mu,), ax=axes[1])
            axes[1].axvline(K, color="k", lw=0.8, ls=":")
            fig.tight_layout()
            plt.show()
        finally:
            plt.close(fig)

    _wire({**sliders, "grasp_type": grasp_type}, render, out, msg)
    return w.VBox([w.HBox([w.VBox(list(sliders.values())), w.VBox([grasp_type])]), msg, out])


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

    from . import plotting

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


#: Text labels for matplotlib's jshtml player buttons, which otherwise need Font Awesome from a CDN.
_JSHTML_ICONS = {
    "fa fa-play fa-flip-horizontal": "&#9664;", "fa fa-fast-backward": "&#9198;", "fa fa-step-backward": "&#9194;",
    "fa fa-fast-forward": "&#9197;", "fa fa-step-forward": "&#9193;", "fa fa-pause": "&#10074;&#10074;",
    "fa fa-minus": "&minus;", "fa fa-plus": "+", "fa fa-play": "&#9654;",
}


def offline_jshtml(html: str) -> str:
    """Make a matplotlib ``to_jshtml`` player self-contained: drop the Font
    Awesome stylesheet it links from a CDN and draw its buttons with text.

    Parameters
    ----------
    html : str
        Output of :meth:`matplotlib.animation.Animation.to_jshtml`.

    Returns
    -------
    str
        The same player with no reference to the network.
    """
    import re

    html = re.sub(r"<link[^>]*font-awesome[^>]*>", "", html)
    for cls, label in _JSHTML_ICONS.items():
        html = html.replace(f'<i class="{cls}"></i>', label)
    return html
