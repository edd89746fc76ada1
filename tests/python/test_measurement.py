"""The measurement chain (`measurement.cutoff`) through the packaged FMU under fmpy:
what a master reads at its communication step is band-limited, so the spectrum
below a quarter of its sampling rate is the signal's, not a fold of what lies above.

References, each independent of the FMU's filter states:
- sun.vy: a raw 400 kHz CLI record (point samples; the velocity's harmonics fall
  fast enough that nothing folds onto its band at that rate) filtered by SciPy's
  digital Butterworth of the same order and cut-off.
- ring.ay: the ring's acceleration in band is the second derivative of its
  displacement, whose raw 400 kHz samples are clean (its harmonics fall as 1/n^3
  beyond the mount mode; the acceleration's fall only as 1/n and its raw samples
  at 400 kHz carry 20 to 170 times more folded content than signal at the mesh
  lines): (2 pi f)^2 times the filtered displacement's spectrum.
- every output: the CLI's own chain sampled at 400 kHz, where nothing above
  200 kHz passes the filter: what the master reads at its step must agree with it.
"""
import pathlib
import subprocess

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy")
signal = pytest.importorskip("scipy.signal")
from fmpy import simulate_fmu  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU = ROOT / "target" / "fmu" / "PlanetaryGearbox.fmu"
CUTOFF = 2000.0  # Hz: the FMU's default chain, a band that 1e-4 s steps carry (Nyquist 5 kHz)
ORDER = 8
FINE = 400_000.0  # Hz
SPAN = 0.3  # s
START = 0.05  # s: the start's transient left out of the spectra
SIGNALS = ["sensor.acceleration", "sun.vy", "ring.ay"]

needs_fmu = pytest.mark.skipif(not FMU.exists(), reason="FMU not built")


def cli_record(gearbox_bin, tmp_path, cutoff):
    config = tmp_path / f"chain{cutoff}.toml"
    config.write_text(f"[measurement]\ncutoff = {cutoff!r}\n")
    csv = tmp_path / f"fine{cutoff}.csv"
    subprocess.run([gearbox_bin, "simulate", "--duration", str(SPAN), "--settle", "0",
                    "--sample-rate", str(FINE), "--csv", str(csv), "--config", str(config)],
                   check=True, capture_output=True)
    names = csv.read_text().split("\n", 1)[0].split(",")
    cols = ["time", "ring.y", *SIGNALS]
    data = np.loadtxt(csv, delimiter=",", skiprows=1, usecols=[names.index(c) for c in cols])
    return {c: data[:, k] for k, c in enumerate(cols)}


@pytest.fixture(scope="module")
def fine(gearbox_bin, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("measurement")
    return {"raw": cli_record(gearbox_bin, tmp, 0.0), "chain": cli_record(gearbox_bin, tmp, CUTOFF)}


def spectrum(x, dt):
    """Hann-windowed amplitude spectrum of samples `dt` apart."""
    w = np.hanning(len(x))
    return np.fft.rfftfreq(len(x), dt), np.abs(np.fft.rfft(x * w)) * 2 / np.sum(w)


def error_below(f, a, ref, limit):
    """Relative amplitude-spectrum error below `limit` [Hz]."""
    m = f < limit
    return np.sqrt(np.sum((a[m] - ref[m]) ** 2) / np.sum(ref[m] ** 2))


def same_span(t_fine, t):
    """The fine samples over the span of the samples at `t`: (t[0] - h, t[-1]],
    the same length of time, so that both spectra have the same bins."""
    h = t[1] - t[0]
    return (t_fine > t[0] - h + 1e-9) & (t_fine <= t[-1] + 1e-9)


def butterworth(x):
    sos = signal.butter(ORDER, CUTOFF, fs=FINE, output="sos")
    y, _ = signal.sosfilt(sos, x, zi=signal.sosfilt_zi(sos) * x[0])
    return y


@needs_fmu
@pytest.mark.parametrize("h", [1e-4, 5e-5])
def test_what_a_master_reads_is_band_limited(fine, h):
    """With the FMU's default parameters (its chain at CUTOFF)."""
    md = fmpy.read_model_description(str(FMU))
    default = next(v for v in md.modelVariables if v.name == "measurement.cutoff")
    assert float(default.start) == CUTOFF
    res = simulate_fmu(str(FMU), stop_time=SPAN, step_size=h, output_interval=h, output=SIGNALS)
    t = res["time"][1:]
    keep = t >= START - 1e-12
    t = t[keep]
    span = same_span(fine["raw"]["time"], t)
    limit = 0.25 / h
    # The references' spectra at 400 kHz, where nothing folds into this band.
    references = {name: fine["chain"][name][span] for name in SIGNALS}
    independent = {
        ("sun.vy", "SciPy"): butterworth(fine["raw"]["sun.vy"])[span],
        ("ring.ay", "(2 pi f)^2 ring.y"): butterworth(fine["raw"]["ring.y"])[span],
    }
    errors = {}
    for name in SIGNALS:
        f, fmu = spectrum(res[name][1:][keep], h)
        fr, ref = spectrum(references[name], 1 / FINE)
        assert np.allclose(f[f < limit], fr[: np.sum(f < limit)])
        errors[name, "chain at 400 kHz"] = error_below(f, fmu, ref[: len(f)], limit)
    for (name, what), x in independent.items():
        f, fmu = spectrum(res[name][1:][keep], h)
        fr, ref = spectrum(x, 1 / FINE)
        ref = ref[: len(f)] * ((2 * np.pi * f) ** 2 if name == "ring.ay" else 1.0)
        errors[name, what] = error_below(f, fmu, ref, limit)
    worst = {k: round(100 * v, 3) for k, v in errors.items()}
    assert max(errors.values()) <= 0.05, worst
