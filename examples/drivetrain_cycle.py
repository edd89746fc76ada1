"""A drive cycle through the ports FMUs at the communication steps system tools use.

A motor under a PI speed controller (rotor 0.006 kg.m2) drives a fan (0.5 kg.m2 at the
output shaft, torque c w|w|, c up 50 % at 0.5 s) through the gearbox. The 1 s cycle:
run-up to 1500 rpm in 0.3 s, hold, braking to 500 rpm from 0.7 to 0.8 s (the sun's
meshes carry about nothing there: the motor's torque turns negative while the fan
still drives the set), hold.

* ``torque`` (PlanetaryGearbox_TorquePorts): the controller gives the air-gap torque to
  `input_torque` from the FMU's `input_speed`; the rotor's and the fan's inertias are
  the FMU's `input_shaft.inertia` and `output_shaft.inertia`; the fan's torque from
  `output_speed` goes to `load_torque`.
* ``speed`` (PlanetaryGearbox_SpeedPorts): the master integrates the rotor and the fan
  (explicit Euler on the torques it has) and sets their speeds as the shafts' far-end
  speeds; the FMU returns the shafts' torques.

Masters: ``jacobi`` (every model reads the others' outputs of the last communication
point) and ``gauss-seidel`` (the gearbox steps first; controller, rotor and fan then
read its new outputs), both in fmpy; and ``libcosim``: the SSP systems
examples/drivetrain_system/DriveCycle.ssd (torque ports; the motor and the fan as
pythonfmu FMUs cycle_motor.py, cycle_fan.py) and DriveCycleSpeedPorts.ssd (speed ports;
the motor with its rotor and the fan with its inertia, cycle_motor_rotor.py,
cycle_fan_rotor.py), in libcosim's own fixed-step coupling, where the torque ports'
controller reaches the gearbox one step later than in the fmpy master (an FMU's outputs
are exchanged at the end of its step).

The recipe for long steps (docs/fmu.md, "Coupling at long steps"): at a step h set
`measurement.cutoff` to at most 0.39/h (390 Hz at 1e-3 s) and `ports.cutoff` to 0.15/h
with torque ports (150 Hz), 0.25/h with speed ports (250 Hz); with the speed ports the
shafts must in addition be soft enough for the master's explicit coupling to the
inertias it integrates: an elastic coupling whose mode with the inertia it drives,
sqrt(k/J)/2pi, lies below 0.05/h (k <= J (0.3/h)^2).
`RECIPES` holds these settings; `run` takes any others.

Usage: python examples/drivetrain_cycle.py [--out DIR] (writes drivetrain_cycle.png into
DIR, default out/, and prints each case's figures; the SSP system is put together in a
temporary folder).
"""
import argparse
import json
import math
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
FMU_DIR = ROOT / "target" / "fmu"
SYSTEM = ROOT / "examples" / "drivetrain_system"
RPM = 2.0 * math.pi / 60.0
J_MOTOR, J_FAN = 0.006, 0.5  # kg.m2
# The fan's coefficient: the default set's steady load, 106.07 N.m at 29.62 rad/s.
C_FAN = 106.07 / 29.62**2  # N.m.s2/rad2
HOLDS = ((0.4, 0.5), (0.6, 0.7), (0.9, 1.0))  # s: the holds before and after the fan's step, after the braking
TARGET = 500.0 * RPM  # rad/s, after the braking


def coupling_for(step, ports):
    """Anti-alias settings for a long communication step: the vibration's band the
    widest a sampling at 1/step protects, 0.39/step. The ports' band: with torque ports
    a controller reads the speeds, and 0.15/step puts the filter 80 dB down at the
    step's Nyquist frequency, so that it feeds back neither the drivetrain's modes nor
    the mesh lines folded from about that frequency; with speed ports the master's
    inertias ride on the torques through a soft coupling whose damping a filter's delay
    takes away, and 0.25/step (48 dB down at the Nyquist frequency) keeps that delay
    small at the coupling's mode."""
    per_step = {"torque": 0.15, "speed": 0.25}[ports]
    return {"measurement.cutoff": math.floor(1.0 / (2.5621 * step)), "ports.cutoff": per_step / step}


# The settings of the recipe at 1e-3 s, per variant.
RECIPES = {
    "torque": coupling_for(1e-3, "torque"),
    "speed": {
        **coupling_for(1e-3, "speed"),
        # An elastic coupling on each side: the rotor's mode on it at 46 Hz,
        # the fan's at 45 Hz, both damped at 30 %.
        "input_shaft.stiffness": 500.0,
        "input_shaft.damping": 2 * 0.3 * math.sqrt(500.0 * J_MOTOR),
        "output_shaft.stiffness": 40_000.0,
        "output_shaft.damping": 2 * 0.3 * math.sqrt(40_000.0 * J_FAN),
    },
}


def reference(t):
    """The speed command at the sun [rad/s]."""
    if t < 0.3:
        return 1500.0 * RPM * t / 0.3
    if t < 0.7:
        return 1500.0 * RPM
    if t < 0.8:
        return (1500.0 - 1000.0 * (t - 0.7) / 0.1) * RPM
    return TARGET


def fan(t, w):
    """The fan's torque at output speed w [N.m], its coefficient up 50 % at 0.5 s."""
    return C_FAN * (1.5 if t >= 0.5 else 1.0) * w * abs(w)


class Controller:
    """PI speed control of the air-gap torque, tuned on the rigid drivetrain
    (J at the sun, 40 rad/s, critically damped), the torque limited to 300 N.m."""

    def __init__(self, ratio, limit=300.0, bandwidth=40.0):
        j = J_MOTOR + J_FAN / ratio**2
        self.kp, self.ki, self.limit, self.integral = 2.0 * j * bandwidth, j * bandwidth**2, limit, 0.0

    def torque(self, command, speed, h):
        error = command - speed
        out = min(max(self.kp * error + self.ki * self.integral, -self.limit), self.limit)
        self.integral += error * h
        return out


class Gearbox:
    """One instance of a ports FMU stepped through fmpy, every call's status kept."""

    def __init__(self, path, parameters):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave

        md = read_model_description(path)
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(path),
                               modelIdentifier=md.coSimulation.modelIdentifier, instanceName="gearbox")
        self.slave.instantiate(loggingOn=False)
        self.statuses = []
        self.slave.setupExperiment(startTime=0.0)
        self.set(parameters)

    def set(self, values):
        self.slave.setReal([self.vr[n] for n in values], list(values.values()))

    def get(self, *names):
        return self.slave.getReal([self.vr[n] for n in names])

    def step(self, t, h):
        status = self.slave.fmi2DoStep(self.slave.component, t, h, 1)  # noSetFMUStatePriorToCurrentPoint
        self.statuses.append(status)
        return status


def run(ports, step, master="jacobi", parameters=None, fmu_dir=FMU_DIR, stop=1.0):
    """The cycle through the `ports` ("torque" or "speed") FMU at `step` [s] with
    `master` ("jacobi" or "gauss-seidel") and extra FMU `parameters`: the speeds at
    sun and carrier side (FMU outputs with torque ports, the master's rotor and fan with
    speed ports), the torques, each step's wall time, the statuses."""
    name = {"torque": "PlanetaryGearbox_TorquePorts", "speed": "PlanetaryGearbox_SpeedPorts"}[ports]
    start = {"operating.input_speed": 0.0} if ports == "torque" else {"operating.input_torque": 0.0}
    shafts = {"input_shaft.inertia": J_MOTOR, "output_shaft.inertia": J_FAN} if ports == "torque" else {}
    g = Gearbox(fmu_dir / f"{name}.fmu", {**start, **shafts, **(parameters or {})})
    g.slave.enterInitializationMode()
    g.set({"input_torque": 0.0, "load_torque": 0.0} if ports == "torque" else {"input_speed": 0.0, "output_speed": 0.0})
    g.slave.exitInitializationMode()
    ratio = g.get("ratio")[0]
    control = Controller(ratio)
    n = int(round(stop / step))
    rows = np.zeros((n + 1, 6))  # time, input-side speed, output-side speed, motor torque, fan torque, wall
    w_in = w_out = 0.0  # the speeds the controller and fan see
    t_in = t_out = 0.0  # the speed ports' shaft torques the master has
    for k in range(n):
        t = k * step
        motor = control.torque(reference(t), w_in, step)
        load = fan(t, w_out)
        if ports == "torque":
            g.set({"input_torque": motor, "load_torque": load})
        else:
            g.set({"input_speed": w_in, "output_speed": w_out})
        wall = time.perf_counter()
        if g.step(t, step) > 1:
            rows = rows[: k + 1]
            break
        wall = time.perf_counter() - wall
        if ports == "torque":
            w_in, w_out = g.get("input_speed", "output_speed")
        else:
            # Rotor and fan over the step on the torques of its start (Jacobi)
            # or of its end, which the gearbox has just returned (Gauss-Seidel).
            if master == "gauss-seidel":
                t_in, t_out = g.get("input_torque", "output_torque")
            w_in, w_out = w_in + step * (motor - t_in) / J_MOTOR, w_out + step * (t_out - load) / J_FAN
            if master == "jacobi":
                t_in, t_out = g.get("input_torque", "output_torque")
        rows[k + 1] = (t + step, w_in, w_out, motor, load, wall)
    g.slave.terminate()
    g.slave.freeInstance()
    return {"ports": ports, "step": step, "master": master, "ratio": ratio, "rows": rows, "statuses": g.statuses}


LIBCOSIM_RUN = """
import json, sys
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
log_output_level(CosimLogLevel.ERROR)
folder, stop, step = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
parameters, recorded = json.loads(sys.argv[4]), json.loads(sys.argv[5])
ex = CosimExecution.from_ssp_file(folder, step_size=int(round(step * 1e9)))
observer = CosimObserver.create_last_value()
ex.add_observer(observer)
index = {s.name.decode(): s.index for s in ex.slave_infos()}
refs = {(c, v.name.decode()): v.reference for c in index for v in ex.slave_variables(index[c])}
for name, value in parameters.items():
    ex.real_initial_value(index["gearbox"], refs[("gearbox", name)], value)
rows = []
for k in range(int(round(stop / step)) + 1):
    if k:
        assert ex.step(), f"libcosim step {k} failed"
    rows.append([k * step] + [observer.last_real_values(index[c], [refs[(c, n)]])[0] for c, n in recorded])
print(json.dumps(rows))
"""


# Per ports variant: the SSD, the motor's and the fan's pythonfmu sources, and what
# libcosim records (the input-side and output-side speeds, the motor-side and fan-side
# torques, the gearbox's ratio).
SYSTEMS = {
    "torque": ("DriveCycle.ssd", "cycle_motor.py", "cycle_fan.py",
               [("gearbox", "input_speed"), ("gearbox", "output_speed"), ("motor", "torque"), ("fan", "torque"),
                ("gearbox", "ratio")]),
    "speed": ("DriveCycleSpeedPorts.ssd", "cycle_motor_rotor.py", "cycle_fan_rotor.py",
              [("motor", "speed"), ("fan", "speed"), ("gearbox", "input_torque"), ("gearbox", "output_torque"),
               ("gearbox", "ratio")]),
}


def prepare_system(out, ports, fmu_dir=FMU_DIR):
    """The drive cycle's SSD for `ports` (examples/drivetrain_system/DriveCycle.ssd or
    DriveCycleSpeedPorts.ssd) with its three FMUs in `out`: the motor and the fan built
    with pythonfmu from their sources there (this file packed with them), the gearbox
    from `fmu_dir`."""
    out.mkdir(parents=True, exist_ok=True)
    ssd, *sources, _ = SYSTEMS[ports]
    for source in sources:
        model = SYSTEM / source
        fmu = out / ("".join(w.capitalize() for w in model.stem.split("_")) + ".fmu")
        if not fmu.exists() or max(model.stat().st_mtime, pathlib.Path(__file__).stat().st_mtime) > fmu.stat().st_mtime:
            # pythonfmu imports the model to build it: this file must be importable.
            here = pathlib.Path(__file__).parent
            env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(here), os.environ.get("PYTHONPATH", "")])}
            subprocess.run([str(pathlib.Path(sys.executable).parent / "pythonfmu"), "build", "-f", str(model),
                            str(pathlib.Path(__file__)), "-d", str(out)], check=True, stdout=subprocess.DEVNULL,
                           env=env)
    gearbox = {"torque": "PlanetaryGearbox_TorquePorts.fmu", "speed": "PlanetaryGearbox_SpeedPorts.fmu"}[ports]
    shutil.copy(fmu_dir / gearbox, out / gearbox)
    shutil.copy(SYSTEM / ssd, out / "SystemStructure.ssd")


def run_libcosim(out, ports, step, parameters=None, stop=1.0):
    """The cycle as the SSP system prepared in `out` for `ports`, in libcosim with its
    own fixed-step coupling (in a child process: pythonfmu's FMUs abort at the exit of a
    process that loaded them twice), the gearbox's `parameters` set as initial values:
    the rows of `run` (no wall times)."""
    recorded = SYSTEMS[ports][3]
    proc = subprocess.run([sys.executable, "-c", LIBCOSIM_RUN, str(out), str(stop), str(step),
                           json.dumps(parameters or {}), json.dumps(recorded)],
                          capture_output=True, text=True, check=True)
    rows = np.array(json.loads(proc.stdout.strip().splitlines()[-1]))
    ratio = rows[-1, 5]
    rows[:, 5] = np.nan
    # libcosim does not pass the FMU's statuses on: every step it took succeeded.
    return {"ports": ports, "step": step, "master": "libcosim", "ratio": ratio, "rows": rows, "statuses": None}


def figures(result):
    """What the cycle shows: per hold the speed ratio's error and the oscillation of
    input against ratio times output speed (half its peak-to-peak, of the mean input
    speed), the speed reached after the braking, the cost of stepping."""
    r, i = result["rows"], result["ratio"]
    t = r[:, 0]
    statuses = result["statuses"]
    out = {"statuses": None if statuses is None else sorted(set(statuses)), "reached": t[-1], "ratio": i}
    for lo, hi in HOLDS:
        m = (t > lo) & (t <= hi)
        w_in, w_out = r[m, 1], r[m, 2]
        swing = (w_in - i * w_out) / w_in.mean()
        out[f"ratio error {lo}-{hi} s"] = w_in.mean() / (i * w_out.mean()) - 1.0
        out[f"oscillation {lo}-{hi} s"] = 0.5 * (swing.max() - swing.min())
    end = t > 0.95
    out["speed after braking"] = r[end, 1].mean() / TARGET - 1.0
    hold, braking = (t > 0.6) & (t <= 0.7), (t > 0.7) & (t <= 0.85)
    out["braking cost / hold cost"] = r[braking, 5].mean() / r[hold, 5].mean()
    out["wall per simulated second"] = r[1:, 5].sum() / t[-1]
    return out


CASES = [("torque", 1e-3, "jacobi", RECIPES["torque"]), ("torque", 1e-3, "gauss-seidel", RECIPES["torque"]),
         ("torque", 1e-4, "jacobi", {}), ("speed", 1e-4, "jacobi", {}), ("speed", 1e-3, "jacobi", RECIPES["speed"]),
         ("torque", 1e-3, "libcosim", RECIPES["torque"]), ("speed", 1e-3, "libcosim", RECIPES["speed"])]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", type=pathlib.Path, default=ROOT / "out")
    ap.add_argument("--fmu-dir", type=pathlib.Path, default=FMU_DIR)
    args = ap.parse_args()
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import figure_layout

    fig, axes = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    systems = pathlib.Path(tempfile.mkdtemp(prefix="drive_cycle_"))
    for ports, step, master, parameters in CASES:
        if master == "libcosim":
            prepare_system(systems / ports, ports, args.fmu_dir)
            result = run_libcosim(systems / ports, ports, step, parameters)
        else:
            result = run(ports, step, master, parameters, fmu_dir=args.fmu_dir)
        f = figures(result)
        label = f"{ports} ports, {step:g} s, {master}" + (", recipe" if parameters else "")
        print(label + ": " + ", ".join(f"{k} {v:.3g}" if isinstance(v, float) else f"{k} {v}" for k, v in f.items()),
              flush=True)
        r = result["rows"]
        axes[0].plot(r[:, 0], r[:, 1] / RPM, label=label, lw=1)
        axes[1].plot(r[:, 0], (r[:, 1] - result["ratio"] * r[:, 2]) / np.maximum(np.abs(r[:, 1]), 1.0) * 100, lw=0.8)
    axes[0].plot(np.linspace(0, 1, 1001), [reference(t) / RPM for t in np.linspace(0, 1, 1001)], "k--", lw=0.8,
                 label="speed command")
    axes[0].set_ylabel("input speed [rpm]")
    axes[0].legend(fontsize=7, loc="lower center")
    axes[1].set_ylabel("input - i x output speed\n[% of the input speed]")
    axes[1].set_ylim(-2, 2)
    for lo, hi in HOLDS:
        axes[1].axvspan(lo, hi, color="0.9", zorder=0)
    axes[1].set_title("the holds the test reads shaded; with the speed ports' elastic couplings, motor and fan "
                      "differ by the couplings' twist rate while the torque changes", fontsize=8)
    axes[1].set_xlabel("time [s]")
    axes[0].set_title("Drive cycle through the ports FMUs: PI-controlled motor, fan with a +50 % step at 0.5 s",
                      fontsize=9)
    args.out.mkdir(parents=True, exist_ok=True)
    figure_layout.save(fig, args.out / "drivetrain_cycle.png", 110)
    shutil.rmtree(systems, ignore_errors=True)


if __name__ == "__main__":
    main()
