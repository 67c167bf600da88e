import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"


@pytest.fixture
def scenarios_dir():
    return SCENARIOS


@pytest.fixture
def drawn(monkeypatch):
    """What each saved figure drew: {file name: [(x, y) of every line of every axes]}.

    Figure tests check the data a plot carries rather than its file size (a blank figure with
    a legend and a grid is larger than 5 kB): matplotlib's Figure.savefig is wrapped, so the
    check holds whatever the style of the plotting module."""
    import matplotlib.figure
    import numpy as np

    seen = {}
    save = matplotlib.figure.Figure.savefig

    def savefig(fig, fname, *args, **kwargs):
        name = pathlib.Path(fname).name.removesuffix(".partial")  # (written as NAME.partial, then renamed)
        seen[name] = [(np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float))
                      for ax in fig.axes for line in ax.get_lines()]
        return save(fig, fname, *args, **kwargs)

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", savefig)
    return seen
