"""The explorer framework: controls, one figure updated in place and sent to
the browser as a PNG, a message line instead of a traceback, and the cache of
the computation stages (see :mod:`springgrasp.widgets`)."""
from __future__ import annotations

import html as _html
import io
from collections import OrderedDict
from typing import Any, Callable

import numpy as np

from ..errors import InvalidParameterError
from ..geometry import FingerGeometry, load_geometry

__all__ = ["safe_render"]

#: Resolution of the PNG sent to the browser [dots per inch].
DPI = 72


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
        ``None`` when ``render`` succeeded (or returned None), the string
        ``render`` returned when it reports an impossible combination, else a
        short message naming the offending parameter.
    """
    try:
        problem = render(**kwargs)
    except InvalidParameterError as exc:
        return f"Cannot draw this combination: {exc}"
    return problem if isinstance(problem, str) else None


class _Cache:
    """A small least-recently-used cache of one computation stage."""

    def __init__(self, size: int = 8):
        self.size = size
        self.data: OrderedDict = OrderedDict()

    def get(self, key, compute: Callable[[], Any]):
        if key in self.data:
            self.data.move_to_end(key)
            return self.data[key]
        value = compute()
        self.data[key] = value
        if len(self.data) > self.size:
            self.data.popitem(last=False)
        return value

    def clear(self) -> None:
        self.data.clear()


class _Explorer:
    """Controls, one figure updated in place, a PNG image and a message line.

    Subclasses build their artists in ``_build`` and update them in
    ``_update(changed, **values)``, which returns ``None`` or the one-line
    message of an impossible combination.
    """

    figsize = (10.0, 4.0)
    ncols = 2

    def __init__(self, geometry: FingerGeometry | None):
        import ipywidgets as w
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        self.base = load_geometry(geometry)
        self.fig = Figure(figsize=self.figsize, dpi=DPI)
        FigureCanvasAgg(self.fig)
        axes = self.fig.subplots(1, self.ncols)
        self.axes = list(np.atleast_1d(axes))
        self.controls = self._controls(w)
        self.caches: dict[str, _Cache] = {}
        self.dynamic: list = []  # artists redrawn on every update (blitted over a cached background)
        self.epoch = 0  # bumped when a static artist changes, so the background is redrawn
        self._bg_key = None
        self._bg = None
        self._build()
        for a in self.dynamic:
            a.set_animated(True)
        self.image = w.Image(format="png", layout=w.Layout(width=f"{self.figsize[0] * DPI:.0f}px"))
        self.msg = w.HTML()
        for name, c in self.controls.items():
            c.observe(lambda change, name=name: self.refresh(name), names="value")
        self.refresh(None)

    # -- stages -----------------------------------------------------------
    def cache(self, name: str, size: int = 8) -> _Cache:
        return self.caches.setdefault(name, _Cache(size))

    def clear_cache(self) -> None:
        """Forget every cached stage (the next update computes everything)."""
        for c in self.caches.values():
            c.clear()

    def values(self) -> dict[str, Any]:
        return {k: c.value for k, c in self.controls.items()}

    def png(self) -> bytes:
        """Render the figure to PNG bytes (what the browser receives).

        The static part (axes, ticks, labels, legends) is drawn only when the
        axis limits or a static artist changed, and cached; the artists in
        ``dynamic`` are drawn over it on every call (blitting)."""
        from matplotlib.image import AxesImage
        from PIL import Image

        canvas = self.fig.canvas
        key = (self.epoch,) + tuple((ax.get_xlim(), ax.get_ylim()) for ax in self.axes)
        if key != self._bg_key:
            # The dynamic artists are animated, which canvas.draw() skips, except that
            # matplotlib < 3.11 still draws an animated AxesImage (Axes.draw keeps
            # images): hidden here, they stay out of the background on every version.
            # (Only images: a hidden title would be placed off the axes.)
            shown = [a for a in self.dynamic if isinstance(a, AxesImage) and a.get_visible()]
            for a in shown:
                a.set_visible(False)
            try:
                canvas.draw()
            finally:
                for a in shown:
                    a.set_visible(True)
            self._bg = canvas.copy_from_bbox(self.fig.bbox)
            self._bg_key = key
        else:
            canvas.restore_region(self._bg)
        for a in self.dynamic:
            self.fig.draw_artist(a)
        w, h = canvas.get_width_height()
        buf = io.BytesIO()
        Image.frombuffer("RGBA", (w, h), canvas.buffer_rgba(), "raw", "RGBA", 0, 1).save(
            buf, format="PNG", compress_level=1)
        return buf.getvalue()

    def refresh(self, changed: str | None = None) -> str | None:
        """Update the figure for the current control values after ``changed``
        moved (None: everything); returns the message shown, or None."""
        try:
            problem = self._update(changed, **self.values())
        except InvalidParameterError as exc:
            problem = f"Cannot draw this combination: {exc}"
        if problem is not None:
            self.msg.value = f"<b>{_html.escape(problem)}</b>"
            self.image.layout.display = "none"
            return problem
        self.msg.value = ""
        self.image.value = self.png()
        self.image.layout.display = None
        return None

    def widget(self, rows: list):
        import ipywidgets as w

        box = w.VBox([w.HBox(rows), self.msg, self.image])
        box.explorer = self
        return box

    # -- to implement ---------------------------------------------------------
    def _controls(self, w) -> dict:
        raise NotImplementedError

    def _build(self) -> None:
        raise NotImplementedError

    def _update(self, changed: str | None, **values) -> str | None:
        raise NotImplementedError


def _nice_limits(lo: float, hi: float) -> tuple[float, float]:
    """Round axis limits outwards to a coarse step, so that small changes of the
    data keep the limits (and the cached background) unchanged."""
    span = max(hi - lo, 1e-9)
    q = 10.0 ** np.floor(np.log10(span)) / 2.0
    return float(np.floor(lo / q) * q), float(np.ceil(hi / q) * q)


#: The slider of each quantity that several explorers set: description (with the unit), value,
#: min, max, step.
SLIDERS = {
    "Ta": ("Ta [N m]", 1.0, 0.1, 2.0, 0.1),
    "mu": ("mu", 0.5, 0.0, 1.0, 0.05),
    "r_obj": ("r_obj [L]", 1.5, 0.5, 2.5, 0.05),
    "K": ("K [N m/rad]", 2.5, 0.1, 8.0, 0.1),
}


def _sliders(w, names: tuple[str, ...], **changes: dict) -> dict:
    """The sliders of :data:`SLIDERS` ``names``, in this order; ``name=dict(value=, lo=, hi=, step=)``
    changes some of a slider's numbers."""
    out = {}
    for name in names:
        description, value, lo, hi, step = SLIDERS[name]
        c = changes.get(name, {})
        out[name] = _slider(w, c.get("value", value), c.get("lo", lo), c.get("hi", hi), c.get("step", step),
                            description)
    return out


def _slider(w, value, lo, hi, step, description):
    return w.FloatSlider(value=value, min=lo, max=hi, step=step, description=description,
                         continuous_update=False, readout_format=".2f")


def _toggle(w, options, value, description):
    return w.ToggleButtons(options=list(options), value=value, description=description,
                           style={"button_width": "70px"})
