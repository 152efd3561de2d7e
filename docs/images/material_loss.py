"""Draw docs/images/material_loss.png: one bent link, and the reach a bend costs.

Run: ``python docs/images/material_loss.py [OUT.png]``.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from pymoo_sgr.model.material_loss import bend_length, effective_lengths  # noqa: E402


def _bend_panel(ax, w: float = 10.0, r: float = 2.0, theta: float = 40.0) -> None:
    """The link as a w × r strip turned clockwise by θ about its inner corner."""
    rect = np.array([[0, 0], [w, 0], [w, -r], [0, -r], [0, 0]], dtype=float)
    t = math.radians(theta)
    rot = np.array([[math.cos(t), math.sin(t)], [-math.sin(t), math.cos(t)]])
    turned = rect @ rot.T
    ax.plot(*rect.T, color="0.6", ls="--", lw=1.2, label="link before the bend")
    ax.fill(*turned.T, color="tab:blue", alpha=0.25)
    ax.plot(*turned.T, color="tab:blue", lw=2, label=f"link bent by θ = {theta:g}°")
    start, end = rect[3], turned[2]
    b = bend_length(theta, w, r)
    ax.plot(*np.stack([start, end]).T, color="k", ls=":", lw=2,
            label=f"reach L' = {b:.2f} cm")
    ax.plot(*start, "ko")
    ax.plot(*end, "ko")
    ax.annotate(f"material w = {w:g} cm", turned[:2].mean(axis=0), xytext=(6, 8),
                textcoords="offset points", rotation=-theta, color="tab:blue")
    ax.annotate(f"body radius r = {r:g} cm", (w, -r / 2), xytext=(6, -4),
                textcoords="offset points", color="0.4")
    ax.plot(0, 0, marker="o", color="tab:red")
    ax.annotate("joint (bend's inner corner)", (0, 0), xytext=(-10, 10),
                textcoords="offset points", color="tab:red")
    ax.set_aspect("equal")
    ax.set_xlim(-3, w + 4.5)
    ax.set_ylim(-w * 0.85, 3)
    ax.set_xlabel("cm")
    ax.set_ylabel("cm")
    ax.set_title("one bend: the link reaches less far than its material")
    ax.legend(loc="lower left", fontsize=8)


def _loss_panel(ax, w: float = 25.0, r: float = 2.0) -> None:
    """w − L' against the bend angle, for one axis and for both axes bent alike, with the
    small-angle estimate r·(|θx| + |θy|)."""
    theta = np.linspace(0.0, 90.0, 181)
    for both, colour, label in ((False, "tab:blue", "one axis (θ, 0)"),
                                (True, "tab:orange", "both axes (θ, θ)")):
        angles = np.stack([theta, theta if both else np.zeros_like(theta)], axis=-1)
        ax.plot(theta, w - effective_lengths(angles, np.full(theta.shape, w), r),
                color=colour, lw=2, label=label)
        ax.plot(theta, r * np.radians(theta) * (2 if both else 1), color=colour, ls=":",
                label="small-angle estimate r·(|θx| + |θy|)" if both else None)
    ax.axvline(45.0, color="0.7", lw=1)
    ax.text(46.0, 0.2, "the paper's joint limit", color="0.5", fontsize=8)
    ax.set_ylim(0, 4.5)
    ax.set_xlabel("bend angle θ (deg)")
    ax.set_ylabel("reach lost w − L' (cm)")
    ax.set_title(f"what a bend costs a {w:g} cm link, body radius {r:g} cm")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")


def main(argv: list[str] | None = None) -> Path:
    argv = sys.argv[1:] if argv is None else argv
    out = Path(argv[0]) if argv else Path(__file__).with_suffix(".png")
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 5))
    _bend_panel(a)
    _loss_panel(b)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


if __name__ == "__main__":
    print(f"wrote {main()}")
