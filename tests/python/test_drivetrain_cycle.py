"""The drive cycle of a system study through the ports FMUs (examples/drivetrain_cycle.py):
a PI-controlled motor (rotor 0.006 kg.m2) and a fan (0.5 kg.m2, +50 % at 0.5 s), run-up
to 1500 rpm, hold, braking to 500 rpm through zero mesh load, at the communication
steps system tools use: the torque ports at 1e-3 s (the long-step recipe, Jacobi and
Gauss-Seidel) and at 1e-4 s (defaults), the speed ports at 1e-4 s (defaults, both
masters) and at 1e-3 s (the recipe: anti-alias cut-offs for the step and elastic
couplings); and both as SSP systems (examples/drivetrain_system/DriveCycle.ssd,
DriveCycleSpeedPorts.ssd) in libcosim with its own fixed-step coupling, at 1e-3 s (recipe)
and 1e-4 s. Every
fmpy call returns fmi2OK (libcosim: every step succeeds); in the holds the speed ratio is the tooth ratio
within 0.2 % and input against ratio times output speed swings by at most 0.5 % of the
speed; 500 rpm is reached after the braking (within 0.5 %, the controller's own
settling).

Run: ``.venv/bin/python -m pytest -q tests/python/test_drivetrain_cycle.py``
"""
import concurrent.futures
import functools
import pathlib
import sys

import pytest

pytest.importorskip("fmpy")
ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples"))
import drivetrain_cycle as cycle  # noqa: E402

from test_fmu import report  # noqa: E402
from test_ports import build  # noqa: E402

CASES = [
    ("torque", 1e-3, "jacobi", "recipe"),
    ("torque", 1e-3, "gauss-seidel", "recipe"),
    ("torque", 1e-4, "jacobi", "defaults"),
    ("speed", 1e-4, "jacobi", "defaults"),
    ("speed", 1e-4, "gauss-seidel", "defaults"),
    ("speed", 1e-3, "jacobi", "recipe"),
    ("torque", 1e-3, "libcosim", "recipe"),
    ("torque", 1e-4, "libcosim", "defaults"),
    ("speed", 1e-3, "libcosim", "recipe"),
    ("speed", 1e-4, "libcosim", "defaults"),
]


def figures_of(systems, case):
    ports, step, master, settings = case
    parameters = cycle.RECIPES[ports] if settings == "recipe" else {}
    if master == "libcosim":
        return cycle.figures(cycle.run_libcosim(systems / ports, ports, step, parameters))
    return cycle.figures(cycle.run(ports, step, master, parameters))


@pytest.fixture(scope="module")
def cycles(tmp_path_factory):
    """Every case's figures, two at a time in their own processes."""
    pytest.importorskip("pythonfmu")
    pytest.importorskip("libcosimpy")
    for ports in ("torque", "speed"):
        assert build(ports).parent == cycle.FMU_DIR
    systems = tmp_path_factory.mktemp("drive_cycle")
    for ports in ("torque", "speed"):
        cycle.prepare_system(systems / ports, ports)
    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as pool:
        return dict(zip(CASES, pool.map(functools.partial(figures_of, systems), CASES)))


def tooth_ratio():
    """1 + z_r/z_s from the tooth counts the FMU starts with (not its calculated `ratio`)."""
    from fmpy import read_model_description

    start = {v.name: v.start for v in read_model_description(str(build("torque"))).modelVariables}
    return 1.0 + float(start["ring.teeth"]) / float(start["sun.teeth"])


@pytest.mark.parametrize("case", CASES, ids=lambda c: f"{c[0]}-{c[1]:g}-{c[2]}-{c[3]}")
def test_the_drive_cycle_couples_at_the_steps_system_tools_use(cycles, case):
    f = cycles[case]
    # The ratio the errors below are taken against is the tooth ratio.
    assert f["ratio"] == pytest.approx(tooth_ratio(), rel=1e-12)
    report("drive cycle " + " ".join(map(str, case)), **{k: f"{v:.3g}" if isinstance(v, float) else v
                                                         for k, v in f.items()})
    if case[2] != "libcosim":
        assert f["statuses"] == [0], f"a call did not return fmi2OK: {f['statuses']}"
    assert f["reached"] == pytest.approx(1.0)
    for lo, hi in cycle.HOLDS:
        assert abs(f[f"ratio error {lo}-{hi} s"]) < 2e-3
        assert f[f"oscillation {lo}-{hi} s"] < 5e-3
    assert abs(f["speed after braking"]) < 5e-3
