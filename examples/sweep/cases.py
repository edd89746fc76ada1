"""Sweep cases: their parameters, a stable key for each, and the case lists.

A case is a plain dict (it crosses process boundaries to the Dask workers and goes
into the CSV table as it is):

- `group`: what the case is for: `map` (crack map), `healthy` (healthy spread),
  `invalid` (a case meant to fail), or anything the caller chooses;
- `gear` ("none" | "sun" | "planet" | "ring"), `tooth`, `depth` [m], `angle` [rad]:
  the crack (`crack.gear`, `crack.tooth`, `crack.depth`, `crack.angle` of the FMU);
- `torque` [N.m], `speed` [rad/s]: the inputs' start values (the run starts from the
  static equilibrium there and holds them);
- `settle`, `duration`, `step` [s]: settling time (simulated, not recorded), recorded
  time and communication step (= sample interval of the record);
- `extra`: further FMU start values by variable name, e.g. `{"gear.module": 1.0}`.

- `bandwidth` [Hz]: the accelerometer's bandwidth: the sensor signal is low-passed
  there (and decimated) before its indicators are computed (0 = not filtered).

Default timing: 0.2 s settling, 1.0 s recorded (4 whole carrier revolutions at
1000 rpm ± 5 %), communication step 5e-6 s (200 kHz), sensor bandwidth 10 kHz.
`sensor.acceleration` is dominated (89 % of its power, measured when it was at 37.5 kHz) by the ring-mount
mode, and every mesh-stiffness jump makes the acceleration jump, so its spectrum falls
off only like 1/f: point samples alias whatever the rate. A real accelerometer and its
anti-alias filter see a band-limited signal; the sweep emulates that by sampling the
FMU's output finely (200 kHz) and low-passing it digitally (10 kHz, 8th-order
Butterworth, zero phase), which leaves the band-limited indicators within 1.5 % of
those from 400 kHz samples. At the FMU's default 1e-4 s step the same indicators are off
by a factor up to 5 (e.g. a 2 m/s² alias within 0.2 Hz of f_m − N(f_s − f_c)).

The key of a case is the SHA-1 of its parameters (everything but `group`) in a
canonical JSON form (sorted keys, floats by `repr`), so the same parameters give the
same key in every run and on every machine; a rerun with the same output file skips
the keys already in it.
"""
from __future__ import annotations

import hashlib
import json
import math
import re
import subprocess
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
GEARBOX_BIN = ROOT / "target" / "release" / "gearbox"

GEARS = {"none": 1, "sun": 2, "planet": 3, "ring": 4}
RPM = 2 * math.pi / 60

#: Parameters that make up a case (and its key), in table order.
PARAMS = ("gear", "tooth", "depth", "angle", "torque", "speed", "settle", "duration", "step",
          "bandwidth", "extra")

DEFAULTS = {
    "gear": "sun",
    "tooth": 0,
    "depth": 0.0,
    "angle": math.radians(60.0),
    "torque": 30.0,
    "speed": 1000 * RPM,
    "settle": 0.2,
    "duration": 1.0,
    "step": 5e-6,
    "bandwidth": 10_000.0,
    "extra": {},
}


def make_case(group: str = "map", nominal_torque=None, nominal_speed=None, **params) -> dict:
    """A case with the defaults for every parameter not given. `nominal_torque` and
    `nominal_speed` (default: the case's own) name the operating point a case belongs
    to, for grouping in the mapping; they are labels and do not enter the key."""
    unknown = set(params) - set(PARAMS)
    if unknown:
        raise ValueError(f"unknown case parameters {sorted(unknown)}")
    case = {"group": group}
    for name in PARAMS:
        value = params.get(name, DEFAULTS[name])
        case[name] = dict(value) if name == "extra" else value
    if case["gear"] not in GEARS:
        raise ValueError(f"gear must be one of {sorted(GEARS)}, not {case['gear']!r}")
    for name in ("depth", "angle", "torque", "speed", "settle", "duration", "step", "bandwidth"):
        case[name] = float(case[name])
    case["tooth"] = int(case["tooth"])
    case["nominal_torque"] = float(case["torque"] if nominal_torque is None else nominal_torque)
    case["nominal_speed"] = float(case["speed"] if nominal_speed is None else nominal_speed)
    case["key"] = case_key(case)
    return case


def _canonical(value):
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, dict):
        return {str(k): _canonical(v) for k, v in sorted(value.items())}
    if isinstance(value, (list, tuple)):
        return [_canonical(v) for v in value]
    return value


def case_key(case: dict) -> str:
    """Stable 16-hex-digit key: SHA-1 of the canonical JSON of the case's parameters."""
    params = {name: case[name] for name in PARAMS}
    for name in ("depth", "angle", "torque", "speed", "settle", "duration", "step", "bandwidth"):
        params[name] = float(params[name])
    params["tooth"] = int(params["tooth"])
    text = json.dumps(_canonical(params), sort_keys=True, separators=(",", ":"))
    return hashlib.sha1(text.encode()).hexdigest()[:16]


_LIMIT_RE = re.compile(r"largest depth at this angle is ([0-9.eE+-]+) m")


def depth_limit(angle: float, gear: str = "sun", gearbox=None) -> float:
    """The depth at which a crack at `angle` reaches the tooth centre line, from the
    model's own message: `gearbox mesh-stiffness --config F` with a crack that is too
    deep fails with "... the largest depth at this angle is X m", X the largest whole
    micrometre below the exclusive bound (so X itself is accepted). Returns inf for an
    angle of 0 (no centre-line limit)."""
    if math.sin(angle) <= 0:
        return math.inf
    exe = str(gearbox or GEARBOX_BIN)
    with tempfile.TemporaryDirectory() as tmp:
        cfg = Path(tmp) / "crack.toml"
        cfg.write_text(f'[crack]\ngear = "{gear}"\ntooth = 0\ndepth = 0.0499\n'
                       f"angle = {angle!r}\n")
        proc = subprocess.run([exe, "mesh-stiffness", "--config", str(cfg)],
                              capture_output=True, text=True, check=False)
    found = _LIMIT_RE.search(proc.stderr + proc.stdout)
    if not found:
        raise RuntimeError(f"no depth limit in the output of {exe}: {proc.stderr.strip()}")
    return float(found.group(1))


def largest_valid_depth(angle: float, gear: str = "sun", gearbox=None) -> float:
    """The deepest crack the sweep uses at `angle`: the model's printed limit."""
    return depth_limit(angle, gear, gearbox)


def depth_grid(limit: float, n: int) -> list[float]:
    """`n` depths from 0 to `limit`, equally spaced (0 included)."""
    if n < 2:
        return [0.0]
    return [limit * i / (n - 1) for i in range(n)]


def crack_map(depths: int = 20, angles_deg=(30.0, 45.0, 60.0), torques=(20.0, 30.0, 40.0),
              speeds_rpm=(1000.0,), gear: str = "sun", tooth: int = 0, limits=None,
              **timing) -> list[dict]:
    """The crack map: `depths` depths from 0 to the largest valid depth at each angle,
    times the angles, torques and speeds. `limits` maps angle [deg] to the largest
    valid depth; by default it is asked of the model ([`largest_valid_depth`])."""
    cases = []
    for a_deg in angles_deg:
        angle = math.radians(a_deg)
        limit = (limits or {}).get(a_deg) or largest_valid_depth(angle, gear)
        for q in depth_grid(limit, depths):
            for torque in torques:
                for rpm in speeds_rpm:
                    cases.append(make_case("map", gear=gear, tooth=tooth, depth=q,
                                           angle=angle, torque=torque, speed=rpm * RPM,
                                           **timing))
    return cases


def healthy_spread(torques=(20.0, 30.0, 40.0), speeds_rpm=(1000.0,),
                   torque_rel=(-0.10, 0.0, 0.10), speed_rel=(-0.05, 0.0, 0.05),
                   **timing) -> list[dict]:
    """Healthy cases (`crack.gear = none`) around every nominal operating point of the
    map: torque x (1 + torque_rel) and speed x (1 + speed_rel), labelled with the
    nominal point (`nominal_torque`, `nominal_speed`) for the mapping."""
    cases = []
    for torque in torques:
        for rpm in speeds_rpm:
            for dt in torque_rel:
                for ds in speed_rel:
                    cases.append(make_case(
                        "healthy", nominal_torque=torque, nominal_speed=rpm * RPM,
                        gear="none", depth=0.0, torque=torque * (1 + dt),
                        speed=rpm * RPM * (1 + ds), **timing))
    return cases


def invalid_cases(**timing) -> list[dict]:
    """Two cases that must fail, each with the FMU's message: a crack deeper than the
    limit at 60° (4 mm > 2.234 mm) and a module out of range (`gear.module` = 1 m)."""
    return [
        make_case("invalid", gear="sun", depth=4.0e-3, angle=math.radians(60.0), **timing),
        make_case("invalid", gear="none", extra={"gear.module": 1.0}, **timing),
    ]
