"""Wall time per simulated second when fmpy steps the FMU at a 10 kHz communication rate.

Usage: python benches/fmu_fmpy.py [--fmu target/fmu/PlanetaryGearbox.fmu] [--duration 1.2]
Not a test: prints the figure for docs/benchmarks.md (run `cargo run --release -p fmu_build` first).
"""
import argparse
import shutil
import time

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fmu", default="target/fmu/PlanetaryGearbox.fmu")
    ap.add_argument("--duration", type=float, default=1.2)
    args = ap.parse_args()
    md = read_model_description(args.fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    outputs = [vr[n] for n in ("sun.rotating.vy", "sensor.acceleration", "output_torque")]
    unzipdir = extract(args.fmu)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName="bench")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    h = 1e-4
    steps = int(round(args.duration / h))
    start = time.perf_counter()
    for k in range(steps):
        fmu.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
        fmu.getReal(outputs)
    wall = time.perf_counter() - start
    fmu.terminate()
    fmu.freeInstance()
    shutil.rmtree(unzipdir, ignore_errors=True)
    print(f"fmpy: {wall / args.duration:.3f} s wall per simulated s at 10 kHz "
          f"({wall / steps * 1e6:.1f} µs per step incl. getReal of 3 outputs)")


if __name__ == "__main__":
    main()
