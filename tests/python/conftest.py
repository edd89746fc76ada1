"""Shared fixtures (the gearbox CLI built by scripts/test.sh) and the figure check."""
import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def gearbox_bin():
    path = os.environ.get("GEARBOX_BIN", str(ROOT / "target" / "release" / "gearbox"))
    if not pathlib.Path(path).exists():
        subprocess.run(["cargo", "build", "--release", "--bin", "gearbox"], cwd=ROOT, check=True)
    return path


@pytest.fixture
def run_cli(gearbox_bin, tmp_path):
    """Runs `gearbox ARGS` with an optional TOML config; returns the process."""

    def run(*args, config=None, check=True):
        cmd = [gearbox_bin, *args]
        if config is not None:
            cfg = tmp_path / "config.toml"
            cfg.write_text(config)
            cmd += ["--config", str(cfg)]
        proc = subprocess.run(cmd, capture_output=True, text=True)
        if check and proc.returncode != 0:
            raise AssertionError(f"{cmd} failed: {proc.stderr}")
        return proc

    return run


@pytest.fixture
def run_json(run_cli):
    def run(*args, config=None):
        return json.loads(run_cli(*args, "--json", config=config).stdout)

    return run


def coloured(path):
    """Where a PNG is not grey: R, G and B not all equal."""
    import numpy as np
    from matplotlib import image

    rgb = np.round(image.imread(path)[..., :3] * 255).astype(int)
    return rgb.max(axis=-1) != rgb.min(axis=-1)


def stray_ink(path, layout):
    """The coloured pixels of the PNG `path` outside every plot area of `layout`
    ({"width", "height", "plot_areas": [[x0, y0, x1, y1), ...]} in pixels, as
    `gearbox paper --out` and examples/figure_layout.py write it), as (row,
    column) pairs. Figures draw data in colour and text, axes and grids in
    greys, so these are data drawn outside their panels."""
    import numpy as np

    ink = coloured(path)
    assert ink.shape == (layout["height"], layout["width"]), (path, ink.shape)
    outside = np.ones_like(ink)
    for x0, y0, x1, y1 in layout["plot_areas"]:
        outside[y0:y1, x0:x1] = False
    return np.argwhere(ink & outside)
