"""`gearbox simulate`: a sample rate that cannot resolve the gear set's modes is
recorded with a warning that says so; the resolving rate (the default) is not."""
import json
import math

import pytest


def modal_top(run_json):
    return max(run_json("modal")["frequencies_hz"])


def test_raw_samples_below_the_resolving_rate_are_warned_about(run_cli, run_json):
    top = modal_top(run_json)
    proc = run_cli("simulate", "--duration", "0.01", "--settle", "0", "--sample-rate", "1000", "--raw", "--json")
    report = json.loads(proc.stdout)
    assert report["sample_rate_hz"] == 1000.0 and report["measurement_cutoff_hz"] == 0.0
    warning = [line for line in proc.stderr.splitlines() if "--sample-rate 1000 Hz" in line]
    assert len(warning) == 1, proc.stderr
    # The rate it names is the one that resolves the top mode: 2.5 times it, a whole kHz.
    named = float(warning[0].split("is below ")[1].split(" Hz")[0])
    assert named >= 2.5 * top and named - 2.5 * top < 1000.0
    assert "above 500 Hz folds" in warning[0]


def butterworth_gain(f, fc, order=8):
    return 1.0 / math.sqrt(1.0 + (f / fc) ** (2 * order))


def test_a_low_rate_records_through_the_widest_chain_it_carries(run_cli):
    """At --sample-rate 1000 the default 2 kHz chain is lowered, with a warning, to
    the cut-off at which what folds onto the passband edge (0.99 gain) comes from
    where the gain is 1 %: the Butterworth magnitude, computed here."""
    proc = run_cli("simulate", "--duration", "0.01", "--settle", "0", "--sample-rate", "1000", "--json")
    fc = json.loads(proc.stdout)["measurement_cutoff_hz"]
    edge = fc * (1 / 0.99**2 - 1) ** (1 / 16)
    assert butterworth_gain(edge, fc) == pytest.approx(0.99, abs=1e-12)
    assert butterworth_gain(1000.0 - edge, fc) == pytest.approx(0.01, rel=1e-6)
    warning = [line for line in proc.stderr.splitlines() if "measurement.cutoff 2000 Hz lowered" in line]
    assert len(warning) == 1, proc.stderr
    # Asked for outright, the band is kept and the rate gets a warning naming what it needs.
    proc = run_cli("simulate", "--duration", "0.01", "--settle", "0", "--sample-rate", "1000",
                   "--cutoff", "2000", "--json")
    assert json.loads(proc.stdout)["measurement_cutoff_hz"] == 2000.0
    assert "cannot carry the 2000 Hz band" in proc.stderr


def test_the_default_rate_resolves_every_mode_without_a_warning(run_cli, run_json):
    top = modal_top(run_json)
    proc = run_cli("simulate", "--duration", "0.002", "--settle", "0", "--json")
    report = json.loads(proc.stdout)
    assert report["sample_rate_hz"] >= 2.5 * top
    assert "--sample-rate" not in proc.stderr
