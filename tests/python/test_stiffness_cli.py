"""The stiffness CLI contract, checked against independent NumPy computations."""
import math

import numpy as np
import pytest

ZS, ZP, ZR = 28, 21, 71
M = 2e-3
A0 = math.radians(20.0)
X = {"sun": 0.1, "planet": 0.8859375532, "ring": 1.2859375532}


def inv(a):
    return math.tan(a) - a


def contact_ratios():
    """Closed-form transverse contact ratios of the default set (ISO 21771 radii)."""
    pb = math.pi * M * math.cos(A0)
    ras = M * ZS / 2 + (1 + X["sun"]) * M
    rap = M * ZP / 2 + (1 + X["planet"]) * M
    rar = M * ZR / 2 - (1 - X["ring"]) * M
    rb = {z: M * z / 2 * math.cos(A0) for z in (ZS, ZP, ZR)}
    # Working pressure angle of the sun–planet pair from the involute relation.
    target = inv(A0) + 2 * math.tan(A0) * (X["sun"] + X["planet"]) / (ZS + ZP)
    lo, hi = 0.1, 1.0
    for _ in range(200):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if inv(mid) < target else (lo, mid)
    aws = lo
    a = M * (ZS + ZP) / 2 * math.cos(A0) / math.cos(aws)
    awr = math.acos(M * (ZR - ZP) / 2 * math.cos(A0) / a)
    eps_sp = (math.sqrt(ras**2 - rb[ZS] ** 2) + math.sqrt(rap**2 - rb[ZP] ** 2) - a * math.sin(aws)) / pb
    eps_rp = (math.sqrt(rap**2 - rb[ZP] ** 2) - math.sqrt(rar**2 - rb[ZR] ** 2) + a * math.sin(awr)) / pb
    return eps_sp, eps_rp


def test_json_contract_and_contact_ratios(run_json):
    out = run_json("mesh-stiffness")
    eps_sp, eps_rp = contact_ratios()
    for key, teeth, eps in (("sun_planet", ZS, eps_sp), ("ring_planet", ZR, eps_rp)):
        mesh = out[key]
        assert set(mesh) >= {"teeth", "contact_ratio", "position_mesh_cycles", "healthy", "cracked"}
        assert mesh["teeth"] == teeth
        assert mesh["contact_ratio"] == pytest.approx(eps, rel=1e-9)
        x = np.array(mesh["position_mesh_cycles"])
        # One revolution of the sun relative to the carrier: z_s mesh cycles.
        assert x[0] == 0 and x[-1] == pytest.approx(ZS)
        assert np.all(np.array(mesh["healthy"]) > 1e7)
        # No crack configured: cracked equals healthy everywhere.
        assert mesh["cracked"] == mesh["healthy"]


def test_sun_crack_changes_only_the_contacts_of_the_cracked_tooth(run_json):
    out = run_json("mesh-stiffness", config='crack.gear = "sun"\ncrack.tooth = 5\n')
    eps_sp, _ = contact_ratios()
    sp = out["sun_planet"]
    x = np.array(sp["position_mesh_cycles"])
    h, c = np.array(sp["healthy"]), np.array(sp["cracked"])
    # Sun tooth 5 enters planet 1's mesh at cycle 5 and leaves ε cycles later.
    in_contact = (x >= 5) & (x <= 5 + eps_sp)
    assert np.array_equal(h[~in_contact], c[~in_contact])
    assert np.all(c[in_contact] <= h[in_contact])
    assert np.any(c[in_contact] < 0.99 * h[in_contact])
    # The ring–planet mesh does not see a sun crack.
    rp = out["ring_planet"]
    assert rp["cracked"] == rp["healthy"]


def test_unknown_key_is_an_error_that_names_it(run_cli):
    proc = run_cli("mesh-stiffness", config="sun.tooth = 3\n", check=False)
    assert proc.returncode == 2
    assert "unknown parameter `sun.tooth`" in proc.stderr


def test_out_of_range_value_names_range(run_cli):
    proc = run_cli("mesh-stiffness", config="gear.face_width = 5.0\n", check=False)
    assert proc.returncode == 2
    assert "gear.face_width" in proc.stderr and "allowed 0.001 to 1 m" in proc.stderr


def test_planet_crack_changes_both_meshes_of_that_tooth_only(run_json):
    out = run_json("mesh-stiffness", config='crack.gear = "planet"\ncrack.tooth = 3\n')
    eps_sp, eps_rp = contact_ratios()
    delta = out["sun_ring_phase_mesh_cycles"]
    for key, eps, shift in (("sun_planet", eps_sp, 0.0), ("ring_planet", eps_rp, delta)):
        m = out[key]
        x = np.array(m["position_mesh_cycles"]) + shift
        h, c = np.array(m["healthy"]), np.array(m["cracked"])
        # Planet tooth 3 is in each mesh from its cycle 3 (mod z_p = 21) for ε cycles.
        progress = np.mod(x - 3, ZP)
        in_contact = progress <= eps
        assert np.array_equal(h[~in_contact], c[~in_contact]), key
        assert np.any(c[in_contact] < 0.99 * h[in_contact]), key
