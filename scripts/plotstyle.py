"""The shared figure style: every plot script calls ``use()`` before drawing."""
from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def use():
    """Select the non-interactive backend and the project's matplotlibrc; return pyplot."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.style.use(str(ROOT / "matplotlibrc"))
    return plt
