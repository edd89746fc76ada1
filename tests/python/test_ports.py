"""The two-way drivetrain ports through the packaged FMUs, driven by fmpy:
``PlanetaryGearbox_TorquePorts.fmu`` (input and load torque in, input and
output speed out) and ``PlanetaryGearbox_SpeedPorts.fmu`` (input and output
shaft speeds in, input and output torque out).

Each test is its own master: a constant motor torque against a fan load
T = c w^2 from standstill, integrated by the test (for the speed ports the
motor's and the load's inertias are the test's own, integrated from the
torques the FMU returns). Checked against figures the test computes itself:
the analytic steady speed of a frictionless set, sqrt(i T_m / c) at the load
with i = 1 + z_r/z_s from the tooth counts; the ratio of the two speeds; the
energy books (motor work = load work + kinetic energy + what the gearbox
stored and dissipated, the last not negative) from the test's own integrals.
Then the envelope's manoeuvres through the torque ports: standstill, a
reversal of torque and rotation, light loads.

Run: ``.venv/bin/python -m pytest -q tests/python/test_ports.py``
"""
import math
import pathlib
import subprocess

import numpy as np
import pytest

from test_fmu import ROOT, SO_PATH, STEP, Gearbox, Model, grid, report  # noqa: F401

fmpy = pytest.importorskip("fmpy")
from fmpy import extract  # noqa: E402
from fmpy.fmi1 import FMICallException  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

FMUS = {
    "torque": ROOT / "target" / "fmu" / "PlanetaryGearbox_TorquePorts.fmu",
    "speed": ROOT / "target" / "fmu" / "PlanetaryGearbox_SpeedPorts.fmu",
}
DEFAULT_FMU = ROOT / "target" / "fmu" / "PlanetaryGearbox.fmu"
RPM = 2.0 * math.pi / 60.0

# The run-up: a motor torque T_M against a fan c w_out^2 whose steady speed is
# near 1000 rpm at the sun, with the run-up's time constant J w*/(2 T_M)
# about 0.07 s for J = 0.0142 kg.m2 at the sun (the set's 3.2e-3 and the
# motor's and the load's inertias, or the shafts' standing in for them).
T_M = 10.0
C_FAN = 0.0442  # N.m.s2/rad2
J_MOTOR = 0.006  # kg.m2
J_LOAD = 0.06  # kg.m2, at the output shaft
RUN_UP = 0.5  # s


def fan(w):
    return C_FAN * w * abs(w)


def build(ports):
    path = FMUS[ports]
    stale = not path.exists() or (SO_PATH.exists() and SO_PATH.stat().st_mtime > path.stat().st_mtime)
    if stale:
        subprocess.run(["cargo", "run", "--release", "-p", "fmu_build", "--", "--ports", ports], cwd=ROOT, check=True)
    return path


@pytest.fixture(scope="module", params=["torque", "speed"])
def ports_model(request, tmp_path_factory):
    path = build(request.param)
    model = Model(path, extract(str(path), unzipdir=str(tmp_path_factory.mktemp(request.param))))
    model.ports = request.param
    return model


@pytest.fixture(scope="module")
def torque_model(tmp_path_factory):
    path = build("torque")
    return Model(path, extract(str(path), unzipdir=str(tmp_path_factory.mktemp("torque"))))


def ratio_of(g):
    """i = 1 + z_r/z_s from the FMU's own tooth counts."""
    zs, zr = g.fmu.getInteger([g.model.vr["sun.teeth"], g.model.vr["ring.teeth"]])
    return 1.0 + zr / zs


def set_inertia(model):
    """The set's own inertia at the sun (the FMU's calculated parameter, the
    shafts' inertias at their default 0)."""
    g = Gearbox(model).init()
    j = g.get(["inertia.input_equivalent"])[0]
    g.free()
    return j


def trapezoid(y, t):
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(t)))


# ---------------------------------------------------------------------------
# The model descriptions


def test_ports_fmus_validate_and_declare_their_ports(ports_model):
    assert validate_fmu(str(ports_model.path)) == []
    md = ports_model.md
    causality = {v.name: v.causality for v in md.modelVariables}
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    ports = {"torque": (["input_torque", "load_torque"], ["input_speed", "output_speed"]),
             "speed": (["input_speed", "output_speed"], ["input_torque", "output_torque"])}
    want_in, want_out = ports[ports_model.ports]
    assert inputs == want_in
    assert all(causality[n] == "output" for n in want_out)
    assert causality["ratio"] == causality["inertia.input_equivalent"] == "calculatedParameter"
    units = {v.name: v.unit for v in md.modelVariables if v.type == "Real"}
    assert units["inertia.input_equivalent"] == "kg.m2"
    assert all(units[n] == ("N.m" if "torque" in n else "rad/s") for n in want_in + want_out)
    # The same vibration outputs and parameters as the original FMU (less
    # what the ports replace), and the shafts' own.
    original = read_original()
    vibration = lambda m: {v.name for v in m.modelVariables if v.causality == "output"} - {  # noqa: E731
        "input_torque", "input_speed", "output_torque", "output_speed"}
    assert vibration(md) == vibration(original)
    params = lambda m: {v.name for v in m.modelVariables if v.causality == "parameter"}  # noqa: E731
    replaced = {"sun.torsional_stiffness", "carrier.torsional_stiffness"}
    added = {"input_shaft.inertia", "output_shaft.inertia"} | (
        {"operating.input_speed"} if ports_model.ports == "torque" else
        {"operating.input_torque", "input_shaft.stiffness", "input_shaft.damping",
         "output_shaft.stiffness", "output_shaft.damping"})
    assert params(md) == (params(original) - replaced) | added


def read_original():
    from fmpy import read_model_description

    if not DEFAULT_FMU.exists():
        subprocess.run(["cargo", "run", "--release", "-p", "fmu_build"], cwd=ROOT, check=True)
    return read_model_description(str(DEFAULT_FMU))


def test_calculated_ratio_is_the_tooth_ratio(ports_model):
    g = Gearbox(ports_model).init()
    assert g.get(["ratio"])[0] == pytest.approx(ratio_of(g), rel=1e-12)
    g.free()


# ---------------------------------------------------------------------------
# Run-up from standstill against a fan


def run_up_torque_ports(model, h):
    """The torque ports: the motor's and the load's inertias are the shafts'
    (the FMU integrates them), the test sets the motor torque and the fan's
    torque at the output speed of the last communication point."""
    g = Gearbox(model)
    g.fmu.setupExperiment(tolerance=1e-6, startTime=0.0)
    g.set({"operating.input_speed": 0.0, "input_shaft.inertia": J_MOTOR, "output_shaft.inertia": J_LOAD,
           "input_torque": T_M, "load_torque": 0.0})
    g.fmu.enterInitializationMode()
    g.fmu.exitInitializationMode()
    i, j = ratio_of(g), g.get(["inertia.input_equivalent"])[0]
    times = grid(0.0, RUN_UP, h)
    w = np.empty((len(times), 2))
    w[0] = g.get(["input_speed", "output_speed"])
    load = np.empty(len(times))
    load[0] = 0.0
    for k in range(len(times) - 1):
        load[k + 1] = fan(w[k, 1])
        g.set({"load_torque": load[k + 1]})
        g.fmu.doStep(times[k], times[k + 1] - times[k])
        w[k + 1] = g.get(["input_speed", "output_speed"])
    assert not g.errors()
    g.free()
    # Work over the run: the inputs ramp linearly between communication
    # points, the speeds come from the FMU at them (trapezoids, both).
    w_in, w_out = w[:, 0], w[:, 1]
    books = {
        "motor work": T_M * trapezoid(w_in, times),
        "load work": trapezoid(load * w_out, times),
        "kinetic energy": 0.5 * j * w_in[-1] ** 2,
    }
    return times, w_in, w_out, i, books


def slowest_decay_rate(k_in, c_in, k_out, c_out, j_set, i):
    """The decay rate [1/s] of the slowest-dying mode of the run-up's
    drivetrain at the sun: motor -(input shaft)- gear set -(output shaft,
    referred through i)- load, from the eigenvalues of its state matrix."""
    m = np.diag([J_MOTOR, j_set, J_LOAD / i**2])
    chain = lambda a, b: np.array([[a, -a, 0.0], [-a, a + b, -b], [0.0, -b, b]])  # noqa: E731
    k, c = chain(k_in, k_out / i**2), chain(c_in, c_out / i**2)
    minv = np.linalg.inv(m)
    a = np.block([[np.zeros((3, 3)), np.eye(3)], [-minv @ k, -minv @ c]])
    rates = [-ev.real for ev in np.linalg.eigvals(a) if abs(ev.imag) > 1e-6]
    return min(rates)


def run_up_speed_ports(model, h):
    """The speed ports: the test integrates the motor's and the load's
    inertias from the torques the FMU returned at the last communication
    point (explicit Euler, the torques held over the step), and sets the
    speeds at the step's end, which the FMU ramps to."""
    g = Gearbox(model)
    g.fmu.setupExperiment(tolerance=1e-6, startTime=0.0)
    # The shafts of this drivetrain damped at 5 % against the inertias they drive,
    # 2 zeta sqrt(k J) with the motor's and the load's J (the defaults are 5 % on the
    # gear set's own inertia at each end, which this much heavier motor and load
    # would leave at about 1 %: the motor-load mode through the shafts then rings
    # for 0.2 s and throws the light set across its backlash).
    g.set({"input_shaft.damping": 0.1 * math.sqrt(model.start("input_shaft.stiffness") * J_MOTOR),
           "output_shaft.damping": 0.1 * math.sqrt(model.start("output_shaft.stiffness") * J_LOAD)})
    g.set({"operating.input_torque": 0.0, "input_speed": 0.0, "output_speed": 0.0})
    g.fmu.enterInitializationMode()
    g.fmu.exitInitializationMode()
    i, j = ratio_of(g), g.get(["inertia.input_equivalent"])[0]
    k_in, k_out, c_in, c_out = g.get(["input_shaft.stiffness", "output_shaft.stiffness",
                                      "input_shaft.damping", "output_shaft.damping"])
    # The start is over when its transient, rung at the drivetrain's slowest
    # mode, has died to a hundredth.
    start = math.log(100.0) / slowest_decay_rate(k_in, c_in, k_out, c_out, j, i)
    times = grid(0.0, RUN_UP, h)
    w = np.zeros((len(times), 2))  # motor, load
    torques = np.empty((len(times), 2))
    torques[0] = g.get(["input_torque", "output_torque"])
    motor_work = load_work = 0.0
    for k in range(len(times) - 1):
        dt = times[k + 1] - times[k]
        t_in, t_out = torques[k]
        w[k + 1, 0] = w[k, 0] + dt * (T_M - t_in) / J_MOTOR
        w[k + 1, 1] = w[k, 1] + dt * (t_out - fan(w[k, 1])) / J_LOAD
        # The master's own books for its explicit Euler: the power of each
        # torque on the mean speed of the step, so that its kinetic energy
        # closes exactly (½J(w1² − w0²) = J (w1 − w0)(w1 + w0)/2).
        motor_work += T_M * dt * 0.5 * (w[k, 0] + w[k + 1, 0])
        load_work += fan(w[k, 1]) * dt * 0.5 * (w[k, 1] + w[k + 1, 1])
        g.set({"input_speed": w[k + 1, 0], "output_speed": w[k + 1, 1]})
        g.fmu.doStep(times[k], dt)
        torques[k + 1] = g.get(["input_torque", "output_torque"])
    assert not g.errors()
    g.free()
    # What the gearbox holds at the end: the set's rotation at the motor's
    # speed (the shafts' twist rates have died out by then) and the shafts'
    # twist.
    t_in, t_out = torques[-1]
    books = {
        "motor work": motor_work,
        "load work": load_work,
        "kinetic energy": 0.5 * J_MOTOR * w[-1, 0] ** 2 + 0.5 * J_LOAD * w[-1, 1] ** 2 + 0.5 * j * w[-1, 0] ** 2,
        "shaft energy": 0.5 * t_in**2 / k_in + 0.5 * t_out**2 / k_out,
    }
    return times, w[:, 0], w[:, 1], i, books, torques, start


# Communication steps. The speed ports' explicit coupling of the test's
# inertias to the stiff steel shafts stays stable at 1e-4 s too, but the
# torque ripple grows (+18 % at 1e-4 s against 4e-5 s); 5e-5 s keeps it within 1 %.
STEPS = {"torque": 1e-4, "speed": 5e-5}


def test_run_up_from_standstill_against_a_fan_settles_at_the_analytic_speed(ports_model):
    h = STEPS[ports_model.ports]
    if ports_model.ports == "torque":
        times, w_in, w_out, i, books = run_up_torque_ports(ports_model, h)
        torques, start = None, 0.02
    else:
        times, w_in, w_out, i, books, torques, start = run_up_speed_ports(ports_model, h)
    steady = math.sqrt(i * T_M / C_FAN)  # at the load: i T_M = c w^2
    tail = times > RUN_UP - 0.05
    w_end = float(np.mean(w_out[tail]))
    speed_error = w_end / steady - 1.0
    # The whole run-up of a rigid set, J w' = T_M (1 - w^2/w*^2) at the sun:
    # w = w* tanh(T_M t/(J w*)), J the set's and the motor's and the load's.
    j_total = J_MOTOR + J_LOAD / i**2 + set_inertia(ports_model)
    rigid = steady * np.tanh(T_M * times / (j_total * i * steady))
    departure = np.abs(w_out - rigid) / steady
    # The speeds keep the ratio through the run-up, to 1 % of the steady
    # speed once the start is over: with the torque ports after 20 ms (the
    # meshes' own modes have died by then); with the speed ports the meshes
    # start in their backlash (no torque at standstill) and the shafts must
    # twist to take up the motor torque, a transient that rings at the
    # drivetrain's slowest mode (motor against load through the shafts) until
    # it has died to a hundredth.
    after_start = times > start
    mismatch = np.abs(w_in - i * w_out) / (i * steady)
    ratio_error = float(np.max(mismatch[after_start]))
    curve_error = float(np.max(departure[after_start]))
    stored = sum(v for k, v in books.items() if k not in ("motor work", "load work"))
    dissipated = books["motor work"] - books["load work"] - stored
    residual = dissipated / books["motor work"]
    report(f"run-up, {ports_model.ports} ports", steady_speed=f"{steady:.4f} rad/s at the load",
           reached=f"{w_end:.4f} rad/s ({speed_error:+.2e})",
           start=f"{start * 1e3:.1f} ms",
           departure_from_the_rigid_run_up=f"{curve_error:.2e} of the steady speed after the start ({np.max(departure):.2e} in it)",
           speed_ratio_error=f"{ratio_error:.2e} of the steady speed after the start ({np.max(mismatch):.2e} in it)",
           **{k: f"{v:.4f} J" for k, v in books.items()},
           dissipated=f"{dissipated:.4f} J ({residual:+.2e} of the motor work)",
           steps=len(times) - 1)
    assert abs(speed_error) < 0.01
    assert -2e-3 < residual < 0.02, "the energy books do not close"
    assert curve_error < 0.01
    assert ratio_error < 0.01
    if torques is not None:
        # At steady speed the gearbox passes i times the torque (frictionless).
        t_in, t_out = torques[tail].mean(axis=0)
        assert t_out == pytest.approx(i * t_in, rel=0.01)


# ---------------------------------------------------------------------------
# The operating envelope through the torque ports

WATCHED = ["input_speed", "output_speed", "planet[1].x", "mesh.sun_planet[1].contact", "sensor.acceleration",
           "bearing.planet[1].loaded_balls"]


def manoeuvre(model, values, inputs, duration, h=STEP):
    """Starts the torque-ports FMU with `values` (parameters and inputs),
    steps `duration` with inputs(t, outputs at the last point) -> {name:
    value}, returns the watched outputs after initialisation and after every
    step, every output finite."""
    g = Gearbox(model).init(values=values)
    j = g.get(["inertia.input_equivalent"])[0]
    times = grid(0.0, duration, h)
    rows = [g.get(WATCHED)]
    for k in range(len(times) - 1):
        g.set(inputs(times[k + 1], dict(zip(WATCHED, rows[-1]))))
        g.fmu.doStep(times[k], times[k + 1] - times[k])
        rows.append(g.get(WATCHED))
        assert np.all(np.isfinite(g.get(model.outputs))), f"non-finite outputs at t = {times[k + 1]}"
    assert not g.errors()
    g.free()
    out = np.array(rows)
    return times, {n: out[:, k] for k, n in enumerate(WATCHED)}, j


def test_standstill_without_torque_stays_at_rest(torque_model):
    times, out, _ = manoeuvre(torque_model, {"operating.input_speed": 0.0, "input_torque": 0.0, "load_torque": 0.0},
                              lambda t, o: {}, 0.02)
    report("standstill", largest_speed=f"{np.max(np.abs(out['input_speed'])):.2e} rad/s",
           largest_planet_x=f"{np.max(np.abs(out['planet[1].x'])):.2e} m")
    assert np.max(np.abs(out["input_speed"])) < 1e-3
    assert np.max(np.abs(out["planet[1].x"])) < 1e-3


def test_standstill_ramped_to_speed_against_a_fan(torque_model):
    """From rest, the input torque ramps to 30 N.m over 0.1 s against a fan,
    through the motor's rotor on the input shaft (J_MOTOR, as in a drivetrain):
    the speed follows the test's own integration of the rigid set,
    J w' = T(t) - c w_out^2 / i (RK4 at a tenth of the step). (The bare
    module-2 set departs from it by 1.4 % of the final speed.)"""
    ramp = lambda t: 30.0 * min(t / 0.1, 1.0)  # noqa: E731
    times, out, j = manoeuvre(
        torque_model, {"operating.input_speed": 0.0, "input_torque": 0.0, "load_torque": 0.0,
                       "input_shaft.inertia": J_MOTOR},
        lambda t, o: {"input_torque": ramp(t), "load_torque": fan(o["output_speed"])}, 0.15)
    i = 1 + 71 / 28
    w, ref = 0.0, [0.0]
    f = lambda t, w: (ramp(t) - fan(w / i) / i) / j  # noqa: E731
    for k in range(len(times) - 1):
        t, dt = times[k], (times[k + 1] - times[k]) / 10
        for _ in range(10):
            k1 = f(t, w)
            k2 = f(t + dt / 2, w + dt / 2 * k1)
            k3 = f(t + dt / 2, w + dt / 2 * k2)
            k4 = f(t + dt, w + dt * k3)
            w, t = w + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4), t + dt
        ref.append(w)
    ref = np.array(ref)
    error = float(np.max(np.abs(out["input_speed"] - ref)) / ref[-1])
    report("standstill ramped to speed", final=f"{out['input_speed'][-1]:.3f} rad/s (rigid set {ref[-1]:.3f})",
           largest_error=f"{error:.2e} of the final speed")
    assert error < 0.01


def test_torque_reversal_reverses_the_rotation(torque_model):
    """At 1000 rpm, balanced (the load i times the input torque); then the
    input torque reverses to -30 N.m in one step while the load stays: the
    set and the load's inertia on the output shaft (J_LOAD, as in a drivetrain)
    decelerate at (T_in - T_load/i)/J through standstill into reverse, the sun
    meshes on their coast flanks. (The bare module-2 set, 6.4e-4 kg.m2 at the
    sun, rattles harder: 6.1 rad/s of carrier speed x i off the rigid line.)"""
    i = 1 + 71 / 28
    t_rev = 0.005
    inputs = lambda t, o: {"input_torque": 30.0 if t <= t_rev else -30.0, "load_torque": 30.0 * i}  # noqa: E731
    times, out, j = manoeuvre(torque_model, {"operating.input_speed": 1000 * RPM, "input_torque": 30.0,
                                             "load_torque": 30.0 * i, "output_shaft.inertia": J_LOAD},
                              inputs, 0.03)
    # The torque ramps over the step that ends just after t_rev.
    k_rev = int(round(t_rev / STEP))
    t_ramp = times[k_rev] + 0.5 * STEP
    line = np.where(times <= times[k_rev], 1000 * RPM, 1000 * RPM + (-60.0 / j) * (times - t_ramp))
    # The carrier's speed (times i) follows the rigid set. The reversal
    # throws the meshes across their backlash: they rattle (separated and
    # coast flank in turn) for some 10 ms and settle on the coast flanks.
    rigid = out["output_speed"] * i
    error = np.abs(rigid - line)
    settled = times > 0.015
    sun = float(np.max(np.abs(out["input_speed"] - line)))
    report("torque reversal", final_speed=f"{out['input_speed'][-1]:.2f} rad/s",
           error_against_the_rigid_set=f"{np.max(error[settled]):.3f} rad/s from 15 ms (carrier x i), "
           f"{np.max(error):.3f} rad/s in the rattle ({sun:.3f} rad/s the sun's)",
           standstill_at=f"{t_ramp + 1000 * RPM * j / 60.0:.4f} s")
    assert out["input_speed"][-1] < -0.5 * 1000 * RPM, "the rotation did not reverse"
    assert np.max(error[settled]) < 0.005 * 1000 * RPM
    assert np.max(error) < 0.05 * 1000 * RPM
    assert out["mesh.sun_planet[1].contact"][1] == 1.0
    assert np.all(out["mesh.sun_planet[1].contact"][-20:] == -1.0)


@pytest.mark.parametrize("rpm", [-1000, 200, 1000])
@pytest.mark.parametrize("torque", [0.0, 0.5, 2.0])
def test_balanced_light_loads_hold_the_speed(torque_model, rpm, torque):
    i = 1 + 71 / 28
    times, out, _ = manoeuvre(torque_model, {"operating.input_speed": rpm * RPM, "input_torque": torque,
                                             "load_torque": i * torque}, lambda t, o: {}, 0.02)
    drift = float(np.max(np.abs(out["input_speed"] - rpm * RPM)))
    assert drift < 1e-3 * abs(rpm * RPM), f"{drift} rad/s"
    assert np.mean(out["output_speed"]) == pytest.approx(rpm * RPM / i, rel=1e-4)
    assert np.max(np.abs(out["planet[1].x"])) < 1e-3


def test_a_runaway_ends_in_discard_naming_the_speed_range(torque_model):
    g = Gearbox(torque_model).init(values={"operating.input_speed": 1900.0, "input_torque": 1000.0,
                                           "load_torque": 0.0})
    with pytest.raises(FMICallException) as e:
        g.run(grid(0.0, 0.01, STEP), ["input_speed"])
    assert e.value.status == 2  # fmi2Discard
    message = [m for s, _, m in g.log if s == 2][-1]
    report("runaway", message=repr(message))
    assert "input_speed = " in message and "is out of range: allowed -2000 to 2000 rad/s" in message
    g.fmu.reset()
    g.init()
    g.run(grid(0.0, 0.001, STEP), ["input_speed"])
    g.free()
