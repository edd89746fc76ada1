"""The drivetrain chain of issue 16: a DC motor FMU and a load FMU made with
pythonfmu, and the PlanetaryGearbox FMU, stepped together by fmpy in one
Python process, then freed and the process left, as a master does.

It exists to reproduce (or rule out) the abort at process exit that was seen in
such a chain ("corrupted double-linked list", SIGABRT, after all results were
written); `chain_repeat.sh` runs it many times and counts abnormal exits,
`chain_memcheck.sh` runs it under valgrind.

Coupling (fixed step --step, Jacobi): motor.speed -> gearbox input_speed,
motor.torque -> gearbox input_torque, gearbox output_torque -> load.torque,
load.load_torque / ratio -> motor.load_torque (the load reflected through the
gearbox's ideal ratio).

The exit path is selectable, since that is where the abort was seen:
  --free fmpy       terminate, fmpy's freeInstance (fmi2FreeInstance, then
                    the library is unloaded) for each FMU (default: what fmpy's
                    own simulate_fmu does)
  --free instance   terminate and fmi2FreeInstance, libraries left loaded
  --free none       nothing freed: the process exits with live instances
  --order gearbox-first|gearbox-last   which FMU is freed first
  --only gearbox|python|all            which FMUs take part
  --exit normal|os  leave through the interpreter's exit (default), or through
                    os._exit(0) after flushing, which skips the exit handlers
                    (the workaround for pythonfmu's use-after-free at exit, see
                    scripts/reliability/README.md)

Prints "chain: N steps, ... results written" and, last, "chain: exit" just
before the interpreter exits; the results go to --out (CSV).

Usage: python scripts/reliability/chain.py --gearbox FMU --motor FMU --load FMU
       [--steps 200] [--step 1e-4] [--free fmpy] [--order gearbox-last]
       [--only all] [--out chain.csv] [--tmp DIR]
"""
import argparse
import ctypes
import math
import os
import sys
import tempfile

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2CallbackAllocateMemoryTYPE, \
    fmi2CallbackFreeMemoryTYPE, calloc, free
from fmpy.logging import addLoggerProxy

MESSAGES = []


def _logger(env, name, status, category, message):
    MESSAGES.append((status, message.decode("utf-8", "replace") if message else ""))


# Kept at module level for the whole process, as fmpy's defaultCallbacks are:
# the struct and the ctypes thunks must outlive every instance.
LOGGER = fmi2CallbackLoggerTYPE(_logger)
CALLBACKS = fmi2CallbackFunctions()
CALLBACKS.logger = LOGGER
CALLBACKS.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
CALLBACKS.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
# fmpy's native proxy formats the variadic message before it reaches Python.
addLoggerProxy(ctypes.byref(CALLBACKS))


class Slave:
    def __init__(self, path, name, tmp):
        self.md = read_model_description(path)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.start = {v.name: v.start for v in self.md.modelVariables}
        self.unzipdir = extract(path, unzipdir=tempfile.mkdtemp(dir=tmp))
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.unzipdir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate(callbacks=CALLBACKS)
        self.name = name

    def set(self, **values):
        self.fmu.setReal([self.vr[k] for k in values], list(values.values()))

    def get(self, *names):
        return self.fmu.getReal([self.vr[k] for k in names])

    def free(self, how):
        self.fmu.terminate()
        if how == "fmpy":
            self.fmu.freeInstance()
        elif how == "instance":
            self.fmu.fmi2FreeInstance(self.fmu.component)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--gearbox", required=True)
    ap.add_argument("--motor", required=True)
    ap.add_argument("--load", required=True)
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--step", type=float, default=1e-4)
    ap.add_argument("--free", choices=["fmpy", "instance", "none"], default="fmpy")
    ap.add_argument("--order", choices=["gearbox-first", "gearbox-last"], default="gearbox-last")
    ap.add_argument("--only", choices=["all", "gearbox", "python"], default="all")
    ap.add_argument("--exit", choices=["normal", "os"], default="normal")
    ap.add_argument("--out", default=None)
    ap.add_argument("--tmp", default=None, help="where the FMUs are extracted (default: the system's temp dir)")
    a = ap.parse_args()

    tmp = tempfile.mkdtemp(prefix="chain-", dir=a.tmp)
    use_gb, use_py = a.only in ("all", "gearbox"), a.only in ("all", "python")
    gb = Slave(a.gearbox, "gearbox", tmp) if use_gb else None
    motor = Slave(a.motor, "motor", tmp) if use_py else None
    load = Slave(a.load, "load", tmp) if use_py else None

    w0, t0 = 1000.0 * math.pi / 30.0, 30.0  # the gearbox FMU's start operating point
    ratio = 1.0
    if gb:
        zs, zr = int(gb.start["sun.teeth"]), int(gb.start["ring.teeth"])
        ratio = (zs + zr) / zs
        gb.fmu.setupExperiment(tolerance=float(gb.md.defaultExperiment.tolerance), startTime=0.0)
        gb.set(input_speed=w0, input_torque=t0)
        gb.fmu.enterInitializationMode()
        gb.fmu.exitInitializationMode()
    for s in (motor, load):
        if s:
            s.fmu.setupExperiment(startTime=0.0)
            s.fmu.enterInitializationMode()
    if motor:
        motor.set(w_ref=w0)
    if load:
        load.set(speed0=w0 / ratio)
    for s in (motor, load):
        if s:
            s.fmu.exitInitializationMode()

    rows = []
    speed, torque = w0, t0
    t_out, w_out = (gb.get("output_torque", "output_speed") if gb else (t0 * ratio, w0 / ratio))
    load_torque = 0.0
    for k in range(a.steps):
        t = k * a.step
        if motor:
            motor.set(load_torque=load_torque / ratio)
            motor.fmu.doStep(t, a.step)
            speed, torque = motor.get("speed", "torque")
        if gb:
            gb.set(input_speed=speed, input_torque=torque)
            try:
                gb.fmu.doStep(t, a.step)
            except Exception as e:  # fmpy raises for a status above fmi2Warning
                sys.exit(f"chain: gearbox doStep at t = {t}: {e}: {MESSAGES[-1:]}")
            t_out, w_out = gb.get("output_torque", "output_speed")
        if load:
            load.set(torque=t_out)
            load.fmu.doStep(t, a.step)
            (load_torque,) = load.get("load_torque")
        rows.append((t + a.step, speed, torque, t_out, w_out, load_torque))
    if a.out:
        with open(a.out, "w") as f:
            f.write("t,motor_speed,motor_torque,gearbox_output_torque,gearbox_output_speed,load_torque\n")
            for r in rows:
                f.write(",".join(f"{x:.9g}" for x in r) + "\n")
    for r in rows:
        if not all(math.isfinite(x) for x in r):
            sys.exit(f"chain: non-finite result {r}")
    print(f"chain: {a.steps} steps of {a.step} s, {a.only}, last output speed {rows[-1][4]:.4f} rad/s, "
          f"{len(MESSAGES)} log messages; results written", flush=True)

    slaves = [s for s in (motor, load) if s]
    if gb:
        slaves = [gb] + slaves if a.order == "gearbox-first" else slaves + [gb]
    for s in slaves:
        s.free(a.free)
    print("chain: exit", flush=True)
    if a.exit == "os":
        sys.stderr.flush()
        os._exit(0)


if __name__ == "__main__":
    main()
