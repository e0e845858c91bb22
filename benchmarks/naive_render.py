"""The explorers' render path before the in-place update (baseline of
benchmarks/test_bench_widgets.py): every control change builds a new figure from
the library's plotting functions and renders it as IPython's inline backend
does (``bbox_inches="tight"`` PNG).

``ranges`` and ``stability`` are the two explorers of the designer's guide as
they were; ``statics``, ``bounds`` and ``design`` are the same naive path for
the explorers that did not exist then (built from the figures their chapters
draw).
"""
from __future__ import annotations

import io

import matplotlib.pyplot as plt
import numpy as np

from springgrasp import TABLE1, plotting
from springgrasp.plotting import stability as ps


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.canvas.draw()
    fig.savefig(buf, format="png", bbox_inches="tight")
    plt.close(fig)
    return buf.getvalue()


def ranges(Ta=1.0, mu=0.5, r_obj=1.5, L1=1.5, L2=2.0, a=0.8, b=1.1, c=0.6):
    g = TABLE1.replace(L1=L1, L2=L2, a=a, b=b, c=c)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    plotting.draw_grasp(g, "5-point", mu=mu, r_obj=r_obj, Ta=Ta, bound="max", ax=axes[0])
    plotting.plot_k_ranges(g, mu=mu, r_obj=r_obj, Ta=Ta, ax=axes[1])
    fig.tight_layout()
    return _png(fig)


def stability(K=2.5, Ta=1.0, mu=0.5, r_obj=1.5, grasp_type="3-point"):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    ps.plot_stability_region(TABLE1, grasp_type, K, Ta, mu, r_obj, ax=axes[0], n_grid=150)
    ps.plot_area_vs_k(TABLE1, grasp_type, np.linspace(0.05, 8.0, 60), Ta, r_obj, mus=(mu,), ax=axes[1])
    axes[1].axvline(K, color="k", lw=0.8, ls=":")
    fig.tight_layout()
    return _png(fig)


def statics(grasp_type="5-point", bound="max", Ta=1.0, mu=0.5, r_obj=1.5):
    fig, ax = plt.subplots(figsize=(5.6, 5.6))
    plotting.draw_grasp(TABLE1, grasp_type, mu=mu, r_obj=r_obj, Ta=Ta, bound=bound, ax=ax)
    return _png(fig)


def bounds(mu=0.5, r_obj=1.5):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    plotting.plot_r_bounds(TABLE1, mu=mu, r_obj=np.linspace(0.05, 3.5, 300), ax=axes[0])
    axes[0].axvline(r_obj, color="k", lw=0.8)
    # against mu at this r_obj: one evaluation per mu, as the figure function takes one mu
    from springgrasp.rbounds import r_bounds

    mus = np.linspace(0.0, 1.0, 101)
    b = r_bounds(TABLE1, mus, r_obj)
    for gt, pair in b.items():
        axes[1].plot(mus, np.where(pair["min"].feasible, pair["min"].R, np.nan))
        axes[1].plot(mus, np.where(pair["max"].feasible, pair["max"].R, np.nan), ls="--")
    axes[1].axvline(mu, color="k", lw=0.8)
    fig.tight_layout()
    return _png(fig)


def design(Ta=1.0, mu=0.5, r_obj=1.5):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    K = np.linspace(0.05, 8.0, 160)
    for gt in ("4-point", "3-point"):
        ps.plot_area_vs_k(TABLE1, gt, K, Ta, r_obj, mus=(mu,), ax=axes[0])
    plotting.plot_k_ranges(TABLE1, mu=mu, r_obj=r_obj, Ta=Ta, ax=axes[1])
    fig.tight_layout()
    return _png(fig)


DEFAULTS = {
    "ranges_explorer": (ranges, dict(Ta=1.0, mu=0.5, r_obj=1.5, L1=1.5, L2=2.0, a=0.8, b=1.1, c=0.6)),
    "stability_explorer": (stability, dict(K=2.5, Ta=1.0, mu=0.5, r_obj=1.5, grasp_type="3-point")),
    "statics_explorer": (statics, dict(grasp_type="5-point", bound="max", Ta=1.0, mu=0.5, r_obj=1.5)),
    "bounds_explorer": (bounds, dict(mu=0.5, r_obj=1.5)),
    "design_explorer": (design, dict(Ta=1.0, mu=0.5, r_obj=1.5)),
}
