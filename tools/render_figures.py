"""Render every drawing of the gripper and every explorer's initial view to PNG, and compare two
such renderings pixel by pixel (a figure must look the same after a change of the drawing code).

    python tools/render_figures.py render OUTDIR        # with PYTHONPATH naming the src/ to render
    python tools/render_figures.py compare BEFORE AFTER  # share of pixels that differ, per figure

Only the public calls are used (figure functions given an ``ax``, the explorers' PNG), so a
rendering of another revision of the library compares with this one.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

DPI = 80
#: A pixel differs when one of its channels differs by more than this (0-255).
THRESHOLD = 32


#: Controls moved one after the other in an explorer, a view rendered after each move.
STEPS = {
    "statics_explorer": (("grasp_type", "4-point"), ("bound", "min"), ("r_obj", 1.2)),
    "ranges_explorer": (("L1", 1.8), ("mu", 0.3)),
    "finger_explorer": (("kind", "four-bar"), ("kind", "tendon"), ("grasp_type", "4-point"), ("mu", 0.3)),
}


def _figures():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from springgrasp import TABLE1, plotting
    from springgrasp.plotting import draw_any_finger
    from springgrasp.fingers import FourBarFinger, TendonFinger
    from springgrasp.plotting.simulation import draw_gripper

    def one(draw, figsize=(5, 5)):
        def make():
            fig, ax = plt.subplots(figsize=figsize, dpi=DPI)
            draw(ax)
            return fig
        return make

    figs = {
        "draw_finger": one(lambda ax: plotting.draw_finger(1.2, 0.9, TABLE1, ax=ax)),
        "draw_finger_no_linkage": one(lambda ax: plotting.draw_finger(1.2, 0.9, ax=ax, linkage=False, mirror=False,
                                                                      color="tab:blue")),
        "draw_grasp_5max": one(lambda ax: plotting.draw_grasp(TABLE1, "5-point", ax=ax)),
        "draw_grasp_3min": one(lambda ax: plotting.draw_grasp(TABLE1, "3-point", bound="min", mu=0.4, ax=ax)),
        "draw_grasp_2max_infeasible": one(lambda ax: plotting.draw_grasp(TABLE1, "2-point", ax=ax)),
        "draw_gripper": one(lambda ax: draw_gripper(ax, 1.1, 1.3, 2.2, r_obj=1.5)),
        "draw_any_finger_paper": one(lambda ax: draw_any_finger(1.2, 1.0, TABLE1, ax=ax)),
        "draw_any_finger_fourbar": one(lambda ax: draw_any_finger(1.2, 1.0, FourBarFinger(), ax=ax)),
        "draw_any_finger_tendon": one(lambda ax: draw_any_finger(1.2, 1.0, TendonFinger(0.3, 0.15), ax=ax,
                                                                  mirror=False)),
        "plot_mechanism": one(lambda ax: plotting.plot_mechanism(TABLE1, ax=ax), (7, 6.5)),
    }
    return figs


def _explorers():
    from springgrasp import widgets
    from springgrasp.widgets.fingers import finger_explorer

    makers = {name: getattr(widgets, name) for name in (
        "statics_explorer", "bounds_explorer", "stability_explorer", "design_explorer", "ranges_explorer",
        "simulation_explorer")}
    makers["finger_explorer"] = finger_explorer
    return makers


def render(out: Path) -> None:
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    for name, make in _figures().items():
        fig = make()
        fig.savefig(out / f"{name}.png", dpi=DPI)
        plt.close(fig)
    for name, make in _explorers().items():
        try:
            box = make()
        except ImportError as exc:  # an optional dependency (MuJoCo) missing
            print(f"{name}: skipped ({exc})", file=sys.stderr)
            continue
        (out / f"{name}.png").write_bytes(box.explorer.image.value)
        for i, (control, value) in enumerate(STEPS.get(name, ())):
            box.explorer.controls[control].value = value
            (out / f"{name}_step{i + 1}.png").write_bytes(box.explorer.image.value)
    from springgrasp.sim.compare import load_study
    from springgrasp.plotting.simulation import animate_closing

    for i, png in enumerate(_player_frames(animate_closing(load_study()["examples"][0], frames=6))):
        (out / f"animate_closing_frame{i}.png").write_bytes(png)


def _player_frames(html: str) -> list[bytes]:
    """The PNG frames of a ``to_jshtml`` player."""
    import base64
    import re

    return [base64.b64decode(m) for m in re.findall(r'data:image/png;base64,([A-Za-z0-9+/=\\\n]+)"',
                                                      html.replace("\\\n", ""))]


def compare(before: Path, after: Path) -> int:
    from PIL import Image

    print(f"| figure | size | pixels differing by > {THRESHOLD} | largest difference |")
    print("| --- | --- | --- | --- |")
    worst = 0.0
    for a in sorted(before.glob("*.png")):
        b = after / a.name
        if not b.exists():
            print(f"| {a.stem} | missing after | | |")
            worst = 1.0
            continue
        x = np.asarray(Image.open(a).convert("RGBA"), dtype=int)
        y = np.asarray(Image.open(b).convert("RGBA"), dtype=int)
        if x.shape != y.shape:
            print(f"| {a.stem} | {x.shape[1]}x{x.shape[0]} -> {y.shape[1]}x{y.shape[0]} | | |")
            worst = 1.0
            continue
        d = np.abs(x - y).max(axis=-1)
        share = float(np.mean(d > THRESHOLD))
        worst = max(worst, share)
        print(f"| {a.stem} | {x.shape[1]}x{x.shape[0]} | {100 * share:.3f} % | {int(d.max())} |")
    return 0 if worst < 0.01 else 1


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    sub.add_parser("render").add_argument("out", type=Path)
    c = sub.add_parser("compare")
    c.add_argument("before", type=Path)
    c.add_argument("after", type=Path)
    a = p.parse_args(argv)
    if a.cmd == "render":
        render(a.out)
        return 0
    return compare(a.before, a.after)


if __name__ == "__main__":
    sys.exit(main())
