"""The drivetrain as a system of power ports (examples/drivetrain_system.py):
pythonfmu DC motor -> PlanetaryGearbox_TorquePorts -> pythonfmu fan, wired by
examples/drivetrain_system/SystemStructure.ssd. The SSP loads and runs in
libcosim (libcosimpy), the same chain runs in a plain fmpy master with the
same fixed-step transfer, and the two agree; the energy books close and the
run settles at the speed where the motor's torque k (V - k w)/R meets the
fan's c (w/i)^2 / i, solved by the test.

Run: ``.venv/bin/python -m pytest -q tests/python/test_drivetrain_system.py``
"""
import math
import pathlib
import sys

import numpy as np
import pytest

pytest.importorskip("pythonfmu")
pytest.importorskip("libcosimpy")
pytest.importorskip("fmpy")

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "examples"))
import drivetrain_system as ds  # noqa: E402

from test_fmu import report  # noqa: E402

STOP, STEP = 0.4, 1e-4


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    out = tmp_path_factory.mktemp("drivetrain_system")
    ds.prepare(out)
    times = STEP * np.arange(int(round(STOP / STEP)) + 1)
    cosim = ds.run_libcosim(out, STOP, STEP)
    direct, inertia = ds.run_fmpy(out, STOP, STEP)
    return times, cosim, direct, inertia


def test_the_ssp_runs_in_libcosim_and_agrees_with_fmpy(runs):
    times, cosim, direct, _ = runs
    assert cosim.shape == direct.shape == (len(times), len(ds.RECORDED))
    ports = [k for k, (c, n) in enumerate(ds.RECORDED) if n != "indicator.rms"]
    diff = {f"{ds.RECORDED[k][0]}.{ds.RECORDED[k][1]}": float(np.max(np.abs(cosim[:, k] - direct[:, k])) / np.max(np.abs(direct[:, k])))
            for k in ports}
    report("libcosim vs fmpy", **{k: f"{v:.1e} of the peak" for k, v in diff.items()})
    assert max(diff.values()) < 1e-3


def test_the_system_settles_at_the_motor_and_fan_balance_and_the_books_close(runs):
    times, _, direct, inertia = runs
    i = 1 + 71 / 28
    motor = dict(R=0.5, k=0.5, V=60.0)  # dc_motor.py's defaults
    c = 0.0442  # fan.py's
    # k (V - k w)/R = c (w/i)^2 / i at the sun: the positive root.
    a, b, cc = c / i**3, motor["k"] ** 2 / motor["R"], -motor["k"] * motor["V"] / motor["R"]
    steady = (-b + math.sqrt(b * b - 4 * a * cc)) / (2 * a)
    col = {r: k for k, r in enumerate(ds.RECORDED)}
    w_in, w_out = direct[:, col[("gearbox", "input_speed")]], direct[:, col[("gearbox", "output_speed")]]
    tail = times > STOP - 0.05
    books = ds.books(direct, times, inertia)
    report("drivetrain system", steady=f"{steady:.4f} rad/s", reached=f"{np.mean(w_in[tail]):.4f} rad/s",
           **{k: f"{v:.4f} J" for k, v in books.items()})
    assert np.mean(w_in[tail]) == pytest.approx(steady, rel=0.01)
    assert np.mean(w_out[tail]) == pytest.approx(steady / i, rel=0.01)
    assert abs(books["remainder"]) < 0.02 * books["motor work"]
