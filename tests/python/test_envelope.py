"""The packaged FMU at every operating point a drivetrain visits, under fmpy:
held light loads, a torque step, a torque reversal, reverse rotation,
standstill ramped to speed and load, and high speed with fine communication
steps. Each run must return fmi2OK on every call (fmpy raises otherwise) and
finite outputs from the state after fmi2ExitInitializationMode to the end;
steady running must transmit ratio x input torque and input speed / ratio.

Run: ``GEARBOX_BIN=target/release/gearbox .venv/bin/python -m pytest -q tests/python/test_envelope.py``
"""
import math

import numpy as np
import pytest

from test_fmu import RPM, STEP, Gearbox, fmu_file, grid, model  # noqa: F401 (fixtures)

RATIO = 1 + 71 / 28  # sun / carrier speed with the ring fixed (z_s = 28, z_r = 71)
WATCHED = [
    "output_torque",
    "output_speed",
    "sensor.acceleration",
    "planet[1].x",
    "mesh.sun_planet[1].force",
    "mesh.sun_planet[1].contact",
    "bearing.planet[1].loaded_balls",
]


def manoeuvre(model, speed0, torque0, duration, inputs, h=STEP):
    """Initialises at (speed0, torque0), steps `duration` in steps `h` with
    inputs(t) -> (speed, torque), returns the outputs after initialisation
    and after every step (rows), every output of the FMU included."""
    g = Gearbox(model)
    g.init(values={"input_speed": speed0, "input_torque": torque0})
    first = g.get(model.outputs)
    x = g.run(grid(0.0, duration, h), model.outputs,
              lambda t: dict(zip(("input_speed", "input_torque"), inputs(t))))
    assert not g.errors()
    g.free()
    out = np.vstack([first, x])
    bad = [n for n, col in zip(model.outputs, out.T) if not np.all(np.isfinite(col))]
    assert not bad, f"non-finite outputs: {bad}"
    return {n: out[:, i] for i, n in enumerate(model.outputs)}


@pytest.mark.parametrize("rpm", [200, 1000])
@pytest.mark.parametrize("torque", [0.0, 0.5, 1.0, 2.0, 3.0, 5.0])
def test_held_light_loads(model, rpm, torque):
    out = manoeuvre(model, rpm * RPM, torque, 0.02, lambda t: (rpm * RPM, torque))
    assert np.max(np.abs(out["planet[1].x"])) < 1e-3
    assert np.mean(out["output_speed"]) == pytest.approx(rpm * RPM / RATIO, rel=1e-3)


def test_torque_step(model):
    out = manoeuvre(model, 1000 * RPM, 0.0, 0.1, lambda t: (1000 * RPM, 0.0 if t <= 0.02 else 30.0))
    tail = out["output_torque"][-300:]
    assert np.mean(tail) == pytest.approx(RATIO * 30.0, rel=0.01)


def test_torque_reversal(model):
    torque = lambda t: 30.0 - 60.0 * min(max(t - 0.05, 0.0) / 0.2, 1.0)  # noqa: E731
    out = manoeuvre(model, 1000 * RPM, 30.0, 0.3, lambda t: (1000 * RPM, torque(t)))
    assert np.mean(out["output_torque"][-300:]) == pytest.approx(-RATIO * 30.0, rel=0.01)
    # The drive flank carries the start, the coast flank the end.
    assert out["mesh.sun_planet[1].contact"][1] == 1.0
    assert np.all(out["mesh.sun_planet[1].contact"][-300:] == -1.0)


@pytest.mark.parametrize("torque", [30.0, -30.0])
def test_reverse_rotation(model, torque):
    out = manoeuvre(model, -1000 * RPM, torque, 0.05, lambda t: (-1000 * RPM, torque))
    assert np.mean(out["output_speed"]) == pytest.approx(-1000 * RPM / RATIO, rel=1e-3)
    assert np.mean(out["output_torque"][-200:]) == pytest.approx(RATIO * torque, rel=0.01)


def test_standstill_without_load_ramped_to_speed_and_load(model):
    ramp = lambda t: min(t / 0.25, 1.0)  # noqa: E731
    out = manoeuvre(model, 0.0, 0.0, 0.3, lambda t: (1000 * RPM * ramp(t), 30.0 * ramp(t)))
    assert out["output_speed"][0] == pytest.approx(0.0, abs=1e-6)
    assert out["output_speed"][-1] == pytest.approx(1000 * RPM / RATIO, rel=0.01)


def test_ten_thousand_rpm(model):
    # A mesh event on a communication point once underflowed the step here.
    out = manoeuvre(model, 10_000 * RPM, 30.0, 0.06, lambda t: (10_000 * RPM, 30.0))
    assert np.mean(out["output_speed"]) == pytest.approx(10_000 * RPM / RATIO, rel=1e-3)
    assert math.isfinite(np.max(np.abs(out["sensor.acceleration"])))
