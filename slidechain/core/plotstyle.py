"""The shared figure style: every plot script calls ``use()`` before drawing."""
from __future__ import annotations

from pathlib import Path

from slidechain.core.tools import ROOT  # noqa: E402


def use():
    """Select the non-interactive backend and the project's matplotlibrc; return pyplot."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.style.use(str(ROOT / "matplotlibrc"))
    return plt


def message_figure(out: Path, text: str) -> None:
    """A figure that holds one line of text (a declared figure of a stage that had nothing to
    draw, e.g. the runout of a scene that did not fail: it says why, it draws no result)."""
    plt = use()
    fig, ax = plt.subplots(figsize=(6, 1.5))
    ax.axis("off")
    ax.text(0.5, 0.5, text, ha="center", va="center")
    fig.savefig(out)
    plt.close(fig)
