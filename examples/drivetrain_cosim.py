"""A drivetrain co-simulation: DC motor + PI speed control -> gearbox FMU -> load machine.

Three models are coupled by a fixed-step master loop (default: the inverse of the
FMU's `analysis.sample_rate`, 17.5 µs for the defaults, so that the sensor signal and
its spectrogram resolve every mode):

* DC motor (Python, Heun/RK2 at the master step): armature
  L di/dt = V - R i - k w_m, air-gap torque T_m = k i (k_t = k_e = k), rotor
  inertia J_m; a PI speed controller with back-EMF feed-forward sets the
  armature voltage V = k w_ref + K_p e + K_i int(e) (clamped to +-V_max, the
  integral frozen while clamped), e = w_ref - w_m.
* The PlanetaryGearbox FMU (FMI 2.0 co-simulation, fmpy FMU2Slave): the motor
  shaft speed goes to `input_speed`, the torque the motor shaft delivers,
  T_in = T_m - J_m dw_m/dt (air-gap torque minus the rotor's inertia torque),
  to `input_torque`. Between communication points the FMU ramps both inputs
  linearly. It returns `output_torque`, `output_speed` and the housing
  `sensor.acceleration`.
* Load machine (Python, Heun/RK2): J_l dw_l/dt = T_out - T_L(w_l),
  T_L = b w_l + c w_l^2 (viscous + quadratic, fan-like), driven by the FMU's
  `output_torque` (linearly interpolated across the step).

Closing the loop: the gearbox FMU is driven kinematically (its sun speed is
imposed) and hands no reaction torque back to the motor, so the motor's rotor
acceleration is computed from the rigid drivetrain with the load reflected
through the ideal ratio i = (z_s + z_r)/z_s:
(J_m + J_l/i^2) dw_m/dt = T_m - (T_L(w_l) + T_gb)/i, where
T_gb = i T_in - T_out is the torque the gearbox itself absorbs (its own
inertias, mesh dynamics), observed at the last communication point and
low-pass filtered (--gearbox-filter, 5 ms). With it the load's own speed w_l,
which the load model integrates from the FMU's `output_torque`, follows the
FMU's `output_speed`; the script reports how closely, and the gearbox's
equivalent inertia at the output that T_gb reveals. `--no-gearbox-torque`
drops T_gb to show the drift it causes.

The run: 200 rpm held for --hold s, a speed-reference ramp to 1000 rpm over
--ramp s (default 1 s), then held. Writes `drivetrain_cosim.png` into --out
(speeds, torques, sensor acceleration, its spectrogram with the mesh
frequency) and prints a summary.

Usage: python examples/drivetrain_cosim.py [--fmu target/fmu/PlanetaryGearbox.fmu] [--out out/]
"""
import argparse
import math
import pathlib
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import figure_layout  # noqa: E402
import numpy as np  # noqa: E402
from scipy import signal  # noqa: E402
from fmpy import extract, read_model_description  # noqa: E402
from fmpy.fmi2 import FMU2Slave  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
DEFAULT_FMU = ROOT / "target" / "fmu" / "PlanetaryGearbox.fmu"
RPM = 2.0 * math.pi / 60.0


@dataclass
class Motor:
    """Separately excited DC motor with a PI speed controller."""

    R: float = 0.5  # armature resistance [ohm]
    L: float = 5e-3  # armature inductance [H]
    k: float = 1.5  # torque = back-EMF constant [N.m/A] = [V.s/rad]
    J: float = 0.01  # rotor inertia [kg.m2]
    V_max: float = 400.0  # supply voltage limit [V]
    Kp: float = 1.0  # speed controller proportional gain [V.s/rad]
    Ki: float = 20.0  # speed controller integral gain [V/rad]

    def voltage(self, w_ref, w, z):
        v = self.k * w_ref + self.Kp * (w_ref - w) + self.Ki * z
        return min(max(v, -self.V_max), self.V_max), abs(v) > self.V_max

    def rhs(self, x, w_ref, load_torque_at_motor, J_total):
        """x = [i, w, z]: derivatives, and (T_m, dw/dt, V)."""
        i, w, z = x
        v, clamped = self.voltage(w_ref, w, z)
        t_m = self.k * i
        dw = (t_m - load_torque_at_motor) / J_total
        return np.array([(v - self.R * i - self.k * w) / self.L, dw, 0.0 if clamped else w_ref - w]), (t_m, dw, v)


@dataclass
class Load:
    """Load machine: inertia with viscous and quadratic load torque."""

    J: float = 1.0  # inertia [kg.m2]
    b: float = 0.5  # viscous coefficient [N.m.s/rad]
    c: float = 0.1  # quadratic coefficient [N.m.s2/rad2]

    def torque(self, w):
        return self.b * w + self.c * w * abs(w)

    def rhs(self, w, t_out):
        return (t_out - self.torque(w)) / self.J


def ensure_fmu(path):
    """Builds the default FMU with `cargo run --release -p fmu_build` if it is missing."""
    if not path.exists():
        if path != DEFAULT_FMU:
            sys.exit(f"no FMU at {path}")
        subprocess.run(["cargo", "run", "--release", "-p", "fmu_build"], cwd=ROOT, check=True)
    return path


def speed_reference(t, w0, w1, hold, ramp):
    return w0 + (w1 - w0) * min(max((t - hold) / ramp, 0.0), 1.0)


def cosimulate(fmu_path, args):
    md = read_model_description(str(fmu_path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    motor, load = Motor(), Load(J=args.load_inertia)
    w0, w1 = args.rpm_from * RPM, args.rpm_to * RPM
    with tempfile.TemporaryDirectory() as tmp:
        unzipdir = extract(str(fmu_path), unzipdir=tmp)
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier,
                        instanceName="drivetrain")
        fmu.instantiate()
        fmu.setupExperiment(tolerance=float(md.defaultExperiment.tolerance), startTime=0.0)
        start = {v.name: v.start for v in md.modelVariables}
        zs, zr = int(start["sun.teeth"]), int(start["ring.teeth"])  # fixed parameters left at their start values
        ratio = (zs + zr) / zs  # input speed / output speed (ring fixed, carrier output)
        J_total = motor.J + load.J / ratio**2

        # Steady state at the initial speed.
        wl = w0 / ratio
        t_in = load.torque(wl) / ratio
        x = np.array([t_in / motor.k, w0, motor.R * (t_in / motor.k) / motor.Ki])
        fmu.setReal([vr["input_speed"], vr["input_torque"]], [w0, t_in])
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        # The master step: by default the FMU's analysis.sample_rate inverse, at which
        # the outputs (the sensor's spectrogram below) resolve every mode.
        h = args.step or 1.0 / fmu.getReal([vr["analysis.sample_rate"]])[0]
        cutoff = fmu.getReal([vr["measurement.cutoff"]])[0]
        n = int(round((args.hold + args.ramp + args.tail) / h))
        out_vrs = [vr[s] for s in ("output_torque", "output_speed", "sensor.acceleration", "mesh.sun_planet[1].force")]
        t_out, w_out, acc, f_sp = fmu.getReal(out_vrs)
        t_gb = ratio * t_in - t_out if args.gearbox_torque else 0.0
        smooth = h / (args.gearbox_filter + h)

        names = ["t", "w_ref", "w_m", "w_l", "w_out", "T_m", "T_in", "T_out", "T_L", "i", "V", "acc", "T_gb", "F_sp"]
        rec = np.empty((n + 1, len(names)))
        _, (t_m, _, v) = motor.rhs(x, w0, (load.torque(wl) + t_gb) / ratio, J_total)
        rec[0] = [0.0, w0, w0, wl, w_out, t_m, t_in, t_out, load.torque(wl), x[0], v, acc, t_gb, f_sp]
        wall = time.perf_counter()
        for k in range(n):
            t0, t1 = k * h, (k + 1) * h
            # Motor + controller: Heun, the load and gearbox torques frozen at their values at t0.
            tl_motor = (load.torque(wl) + t_gb) / ratio
            r0 = speed_reference(t0, w0, w1, args.hold, args.ramp)
            r1 = speed_reference(t1, w0, w1, args.hold, args.ramp)
            d0, _ = motor.rhs(x, r0, tl_motor, J_total)
            d1, _ = motor.rhs(x + h * d0, r1, tl_motor, J_total)
            x = x + 0.5 * h * (d0 + d1)
            _, (t_m, dw, v) = motor.rhs(x, r1, tl_motor, J_total)
            t_in = t_m - motor.J * dw
            # Gearbox FMU over [t0, t1]: inputs ramp to the motor's values at t1.
            fmu.setReal([vr["input_speed"], vr["input_torque"]], [x[1], t_in])
            fmu.doStep(t0, t1 - t0)
            t_out_new, w_out, acc, f_sp = fmu.getReal(out_vrs)
            # Load machine: Heun with the output torque interpolated linearly over the step.
            a0 = load.rhs(wl, t_out)
            a1 = load.rhs(wl + h * a0, t_out_new)
            wl = wl + 0.5 * h * (a0 + a1)
            t_out = t_out_new
            if args.gearbox_torque:
                t_gb += smooth * (ratio * t_in - t_out - t_gb)
            rec[k + 1] = [t1, r1, x[1], wl, w_out, t_m, t_in, t_out, load.torque(wl), x[0], v, acc, t_gb, f_sp]
        wall = time.perf_counter() - wall
        names_f = ["frequency.mesh", "modal.frequency[2]"]
        f_mesh0, f_mode2 = fmu.getReal([vr[s] for s in names_f])
        fmu.terminate()
        fmu.freeInstance()
    data = {name: rec[:, j] for j, name in enumerate(names)}
    return data, {"ratio": ratio, "zs": zs, "zr": zr, "wall": wall, "steps": n, "step": h, "cutoff": cutoff,
                  "f_mesh0": f_mesh0, "J_total": J_total, "motor": motor, "load": load}


def spectrogram(ax, t, x, f_mesh, step, title, unit):
    """Spectrogram (dB, 50 dB range, with its colour bar) of x after the first sample,
    above 100 Hz, with the mesh harmonics. Each spectrum is drawn over the times
    nearest its window's centre, the first and the last out to the ends of the record:
    every cell lies inside the window it comes from, and the picture spans the time axis."""
    fs = 1.0 / step
    nper = int(2 ** round(math.log2(0.1 * fs)))  # ~0.1 s windows whatever the rate
    hop = nper // 8
    sos = signal.butter(4, 100.0, "highpass", fs=fs, output="sos")
    f, ts, sxx = signal.spectrogram(signal.sosfiltfilt(sos, x[1:]), fs=fs, window="hann",
                                    nperseg=nper, noverlap=nper - hop, scaling="spectrum")
    db = 10 * np.log10(np.maximum(sxx, 1e-30))
    top = np.percentile(db[f < 2500], 99.5)
    centres = ts + t[1]
    edges = np.concatenate([[t[1]], 0.5 * (centres[1:] + centres[:-1]), [t[-1]]])
    df = f[1] - f[0]
    fedges = np.concatenate([f - 0.5 * df, [f[-1] + 0.5 * df]])
    mesh = ax.pcolormesh(edges, fedges, db, shading="flat", cmap="viridis", vmin=top - 50, vmax=top)
    # The bar in the right margin (where the panels above have their second axis), so
    # that this panel keeps the shared width of the time axis.
    bar = ax.inset_axes([1.015, 0.0, 0.015, 1.0])
    fig = ax.get_figure()
    fig.colorbar(mesh, cax=bar, label=f"power [dB re 1 {unit}]")
    for m in (1, 2, 3):
        ax.plot(t, m * f_mesh, "w--", lw=0.7)
    ax.set_ylim(0, min(2500, fs / 2))
    ax.set_ylabel("frequency [Hz]")
    ax.set_title(f"{title}: Hann {1e3 * nper / fs:.0f} ms every {1e3 * hop / fs:.1f} ms, 50 dB range", fontsize=9)


def plot(data, info, args, png):
    t = data["t"]
    ratio, zs, zr = info["ratio"], info["zs"], info["zr"]
    fig, axes = plt.subplots(5, 1, figsize=(10, 17), sharex=True)

    ax = axes[0]
    ax.plot(t, data["w_ref"] / RPM, "k--", lw=1, label="speed reference")
    ax.plot(t, data["w_m"] / RPM, lw=1.2, label="motor = gearbox input_speed")
    ax.set_ylabel("input side [rpm]")
    ax2 = ax.twinx()
    ax2.plot(t, data["w_out"] / RPM, color="C2", lw=1.0, label="gearbox output_speed")
    ax2.plot(t, data["w_l"] / RPM, color="C3", lw=1.0, ls=":", label="load machine speed")
    ax2.set_ylabel("output side [rpm]")
    lo, hi = ax.get_ylim()
    ax2.set_ylim(lo / ratio, hi / ratio)  # both scales meet where w_out = w_in / i
    lines = ax.get_legend_handles_labels()[0] + ax2.get_legend_handles_labels()[0]
    ax.legend(lines, [ln.get_label() for ln in lines], loc="lower right", fontsize=8)
    ax.set_title(f"DC motor + PI speed control → planetary gearbox FMU (i = {zs + zr}/{zs} = {ratio:.4f}) "
                 f"→ load machine, master step {info['step']:.3g} s", fontsize=9)
    ax.grid(alpha=0.3)

    ax = axes[1]
    ax.plot(t, data["T_m"], lw=1.0, label="motor air-gap torque T_m")
    ax.plot(t, data["T_in"], lw=1.0, label="gearbox input_torque = T_m − J_m dω/dt")
    ax.set_ylabel("input side [N·m]")
    ax2 = ax.twinx()
    ax2.plot(t, data["T_out"], color="C2", lw=0.6, alpha=0.8, label="gearbox output_torque")
    ax2.plot(t, data["T_L"], color="C3", lw=1.0, ls=":", label="load torque T_L(ω_l)")
    ax2.set_ylabel("output side [N·m]")
    lo, hi = ax.get_ylim()
    ax2.set_ylim(lo * ratio, hi * ratio)
    lines = ax.get_legend_handles_labels()[0] + ax2.get_legend_handles_labels()[0]
    ax.legend(lines, [ln.get_label() for ln in lines], loc="upper left", fontsize=8)
    ax.grid(alpha=0.3)

    ax = axes[2]
    ax.plot(t, data["acc"], lw=0.4)
    ax.set_ylabel("sensor.acceleration [m/s²]")
    ax.set_title("housing sensor acceleration (planet-pass modulated)", fontsize=9)
    ax.grid(alpha=0.3)

    f_mesh = zs * zr / (zs + zr) * data["w_m"] / (2 * math.pi)
    spectrogram(axes[3], t, data["acc"], f_mesh, info["step"],
                f"spectrogram of sensor.acceleration (through the FMU's {info['cutoff']:.0f} Hz anti-alias chain)",
                "(m/s²)²")
    spectrogram(axes[4], t, data["F_sp"], f_mesh, info["step"],
                "spectrogram of mesh.sun_planet[1].force; dashed: 1, 2, 3 × f_m = z_s z_r/(z_s+z_r)·f_s", "N²")
    axes[4].set_xlabel("time [s]")
    axes[4].set_xlim(t[0], t[-1])  # shared: every panel spans the record, the spectrograms too
    fig.tight_layout()
    figure_layout.save(fig, png, 110)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--fmu", type=pathlib.Path, default=DEFAULT_FMU, help="the FMU (built if the default is missing)")
    ap.add_argument("--out", type=pathlib.Path, default=pathlib.Path("out"), help="output directory (default out/)")
    ap.add_argument("--step", type=float, default=None,
                    help="master (communication) step [s] (default: 1/analysis.sample_rate, which resolves every mode)")
    ap.add_argument("--rpm-from", type=float, default=200.0, help="initial motor speed [rpm] (default 200)")
    ap.add_argument("--rpm-to", type=float, default=1000.0, help="final motor speed [rpm] (default 1000)")
    ap.add_argument("--hold", type=float, default=0.1, help="time at the initial speed [s] (default 0.1)")
    ap.add_argument("--ramp", type=float, default=1.0, help="duration of the reference ramp [s] (default 1)")
    ap.add_argument("--tail", type=float, default=0.2, help="time at the final speed [s] (default 0.2)")
    ap.add_argument("--load-inertia", type=float, default=1.0, help="load machine inertia J_l [kg.m2] (default 1)")
    ap.add_argument("--gearbox-filter", type=float, default=5e-3,
                    help="time constant of the low-pass on the gearbox's own torque T_gb [s] (default 5e-3)")
    ap.add_argument("--no-gearbox-torque", dest="gearbox_torque", action="store_false",
                    help="leave the gearbox's own torque out of the motor's load (shows the drift)")
    args = ap.parse_args(argv)

    fmu_path = ensure_fmu(args.fmu)
    args.out.mkdir(parents=True, exist_ok=True)
    data, info = cosimulate(fmu_path, args)
    png = args.out / "drivetrain_cosim.png"
    plot(data, info, args, png)

    t, ratio = data["t"], info["ratio"]
    ramp = (t > args.hold + 0.05) & (t < args.hold + args.ramp)
    steady = t > args.hold + args.ramp + 0.1
    follow = np.abs(data["w_l"] - data["w_out"]) / np.maximum(data["w_out"], 1e-9)
    kin = np.abs(data["w_out"] * ratio / data["w_m"] - 1)
    print(f"{info['steps']} master steps of {info['step']:.3g} s ({t[-1]:.2f} s) in {info['wall']:.1f} s wall time")
    print(f"ratio i = {ratio:.5f}; drivetrain inertia at the motor J_m + J_l/i^2 = {info['J_total']:.4f} kg.m2")
    print(f"speed tracking during the ramp: max |w_ref - w_m| = {np.max(np.abs(data['w_ref'] - data['w_m'])[ramp]) / RPM:.2f} rpm")
    print(f"final speeds: motor {data['w_m'][-1] / RPM:.1f} rpm, gearbox output {data['w_out'][-1] / RPM:.2f} rpm, "
          f"load {data['w_l'][-1] / RPM:.2f} rpm")
    print(f"output_speed vs input_speed/i: max relative deviation {np.max(kin):.2e}")
    print(f"load speed vs output_speed: max relative difference {np.max(follow):.2e} "
          f"(at the end {follow[-1]:.2e})")
    print(f"torques: motor air-gap {data['T_m'][0]:.2f} -> max {np.max(data['T_m']):.2f} -> {data['T_m'][-1]:.2f} N.m; "
          f"gearbox input {data['T_in'][0]:.2f} -> max {np.max(data['T_in']):.2f} N.m; "
          f"output mean in the steady tail {np.mean(data['T_out'][steady]):.2f} N.m "
          f"(= {np.mean(data['T_out'][steady]) / np.mean(data['T_in'][steady]):.4f} x input)")
    # Mean torque over mean acceleration (the vibration in d(output_speed)/dt averages out).
    alpha_out = (data["w_out"][ramp][-1] - data["w_out"][ramp][0]) / (t[ramp][-1] - t[ramp][0])
    j_gb = np.mean(data["T_gb"][ramp]) / alpha_out
    print(f"gearbox's own torque T_gb = i T_in - T_out: mean {np.mean(data['T_gb'][ramp]):.3f} N.m during the ramp, "
          f"{np.mean(data['T_gb'][steady]):.3f} N.m in the steady tail; equivalent inertia at the output "
          f"{j_gb:.4f} kg.m2 (mean T_gb / mean d(output_speed)/dt over the ramp)")
    print(f"armature: max current {np.max(data['i']):.1f} A, max voltage {np.max(data['V']):.1f} V")
    print(f"sensor.acceleration: {data['acc'][0]:.1f} m/s2 at t = 0, peak after the first step "
          f"{np.max(np.abs(data['acc'][1:])):.1f} m/s2, rms at 200 rpm "
          f"{np.sqrt(np.mean(data['acc'][1:][t[1:] < args.hold] ** 2)):.2f}, in the steady tail "
          f"{np.sqrt(np.mean(data['acc'][steady] ** 2)):.2f} m/s2")
    print(f"mesh frequency {info['f_mesh0']:.1f} Hz at the start (frequency.mesh), "
          f"{info['zs'] * info['zr'] / (info['zs'] + info['zr']) * data['w_m'][-1] / (2 * math.pi):.1f} Hz at the end")
    print(f"wrote {png}")


if __name__ == "__main__":
    main()
