"""`gearbox paper`: the JSON contract against independent computations from
the files it writes, and its PNG figures (Figures 6-10 of the paper): drawn,
and nothing drawn outside their panels."""
import csv
import json
import pathlib

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
from matplotlib import image  # noqa: E402

from conftest import coloured, stray_ink  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
ZS, ZR = 28, 71
SPEED_RPM = 1000.0


@pytest.fixture(scope="module")
def paper(gearbox_bin, tmp_path_factory):
    import subprocess

    out = tmp_path_factory.mktemp("paper")
    proc = subprocess.run([gearbox_bin, "paper", "--json", "--out", str(out)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout), out


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return {h: np.array([float(r[i]) for r in rows[1:]]) for i, h in enumerate(rows[0])}


def test_json_contract_against_the_written_series(paper):
    report, out = paper
    fs = SPEED_RPM / 60.0
    assert report["mesh_frequency_hz"] == pytest.approx(ZS * ZR / (ZS + ZR) * fs, rel=1e-12)
    assert set(report["sideband_energy_ratio"]) == {"healthy", "cracked"}
    names = report["compared_velocities"]
    for case in ("healthy", "cracked"):
        series = read_csv(out / f"paper_{case}_time.csv")
        peaks = report["peak_velocity_mm_s"][case]
        for body, name in zip(("sun", "planet", "ring"), names):
            assert peaks[body] == pytest.approx(1e3 * np.max(np.abs(series[name])), rel=1e-12)
        # The sun's spectrum peaks at the mesh frequency (one bin of 0.5 Hz).
        spectrum = read_csv(out / f"paper_{case}_spectrum.csv")
        f, a = spectrum["frequency_hz"], spectrum["sun_rotating_vy_amplitude"]
        band = (f > 0.5 * report["mesh_frequency_hz"]) & (f < 1.5 * report["mesh_frequency_hz"])
        assert abs(f[band][np.argmax(a[band])] - report["mesh_frequency_hz"]) <= f[1] - f[0]


HEALTHY, CRACKED, DIFFERENCE = (31, 119, 180), (214, 39, 40), (148, 103, 189)


@pytest.mark.parametrize(
    "name, size, colours",
    [
        ("paper_velocity.png", (1000, 1500), [HEALTHY, CRACKED, DIFFERENCE]),
        ("paper_spectrum.png", (920, 1500), [HEALTHY, CRACKED]),
        ("paper_sensor.png", (920, 1500), [HEALTHY, CRACKED]),
    ],
)
def test_figures_are_drawn(paper, name, size, colours):
    _, out = paper
    pixels = image.imread(out / name)
    assert pixels.shape[:2] == size
    rgb = np.round(pixels[..., :3] * 255).astype(int).reshape(-1, 3)
    assert np.mean(np.all(rgb == 255, axis=1)) > 0.5  # a white page ...
    for colour in colours:  # ... with the curves on it
        assert np.sum(np.all(rgb == colour, axis=1)) > 2000, (name, colour)


def test_nothing_is_drawn_outside_the_panels(paper):
    """The figures draw data, markers and their labels in colour, and text,
    axes and grid in black and greys (anti-aliased black on white stays
    grey). So a coloured pixel outside every panel's plot area (figures.json:
    [x0, y0, x1, y1) in pixels, right and bottom edges excluded, written by
    the code that draws them) is data drawn outside its panel: a line beyond
    its axis range, a thick line's spikes, a label over the edge. Checked on
    the figures just drawn and on the README's copies in docs/img, which
    must be these figures (same size and layout)."""
    _, out = paper
    layout = json.loads((out / "figures.json").read_text())
    assert sorted(layout) == sorted(p.name for p in out.glob("*.png")), "a figure without its layout"
    for name, figure in layout.items():
        for path in (out / name, ROOT / "docs" / "img" / name):
            ink = coloured(path)
            for x0, y0, x1, y1 in figure["plot_areas"]:
                assert ink[y0:y1, x0:x1].sum() > 5000, f"{path}: panel {x0, y0, x1, y1} has no data"
            stray = stray_ink(path, figure)
            assert len(stray) == 0, f"{path}: {len(stray)} coloured pixels outside the panels, e.g. (row, column) {stray[:5].tolist()}"
