"""Nothing is drawn outside a panel: every figure of the README (docs/img) and the
examples' figures as they are drawn now.

Each PNG comes with its layout: `<stem>.layout.json` from examples/figure_layout.py
(the matplotlib examples) or, for the CLI's paper figures, `figures.json` from
`gearbox paper --out`. A coloured pixel outside every plot area is data drawn outside
its panel (`conftest.stray_ink`)."""
import json
import pathlib
import subprocess
import sys

import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from conftest import stray_ink  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs" / "img"
sys.path.insert(0, str(ROOT / "examples"))
import figure_layout  # noqa: E402


def layout_of(png):
    """The layout written beside a PNG: its own `.layout.json` or its entry in `figures.json`."""
    own = png.with_name(png.stem + ".layout.json")
    if own.exists():
        return json.loads(own.read_text())
    shared = png.with_name("figures.json")
    assert shared.exists(), f"{png}: no layout beside it"
    return json.loads(shared.read_text())[png.name]


def assert_inside(png):
    layout = layout_of(png)
    assert layout["plot_areas"], f"{png}: no panel"
    stray = stray_ink(png, layout)
    assert len(stray) == 0, f"{png}: {len(stray)} coloured pixels outside the panels, e.g. (row, column) {stray[:5].tolist()}"


@pytest.mark.parametrize("png", sorted(DOCS.glob("*.png")), ids=lambda p: p.name)
def test_no_readme_figure_draws_outside_its_panels(png):
    assert_inside(png)


def test_the_check_finds_a_line_drawn_outside_its_panel(tmp_path):
    """The check itself: a clipped line passes, the same line unclipped past the
    axes' range fails (the mutation the check exists for)."""
    for clip, expect_stray in ((True, False), (False, True)):
        fig, ax = plt.subplots(figsize=(4, 3))
        ax.plot([0, 1], [0, 1], color="C0")
        ax.set_xlim(0, 0.5)
        ax.lines[0].set_clip_on(clip)
        png = tmp_path / f"clip_{clip}.png"
        figure_layout.save(fig, png, 100)
        plt.close(fig)
        assert (len(stray_ink(png, layout_of(png))) > 0) == expect_stray


def test_freshly_drawn_example_figures_stay_inside_their_panels(gearbox_bin, tmp_path):
    """The stiffness example, drawn now from the current CLI (seconds to run), with
    the layout its save wrote."""
    subprocess.run([sys.executable, str(ROOT / "examples" / "plot_stiffness.py"), "--gearbox", gearbox_bin,
                    "--out", str(tmp_path)], check=True, capture_output=True, text=True)
    pngs = sorted(tmp_path.glob("*.png"))
    assert len(pngs) == 2
    for png in pngs:
        assert_inside(png)
