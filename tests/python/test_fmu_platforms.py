"""The FMU's platforms: linux64, win64 and darwin64 (universal x86-64 + arm64).

- The archive carries the three libraries, and a variant with another planet
  count carries the same bytes.
- The Windows DLL (PE, read with pefile) imports system DLLs only and exports
  exactly the 34 fmi2 functions; the macOS dylib (Mach-O, read with macholib)
  holds an x86-64 and an arm64 slice, each exporting exactly the fmi2
  functions, linking libSystem only, with its minimum macOS version, a
  relocatable install name and (arm64) an ad-hoc code signature.
- The DLL runs under wine (Debian's wine64) with a small C master
  (``tests/c_master/master.c``, built with mingw-w64), which drives the linux64
  library the same way when built with gcc: on the paper's operating point
  (30 N.m, 1000 rpm) over 3000 steps of 1e-4 s both give the same outputs
  within the solver's own error, and in practice to rounding.
- A panic is caught in a DLL built and linked as the FMU's one (the test-only
  crate ``tests/unwind_probe``): the FMU's ``catch_unwind`` at the FMI boundary
  works on Windows too.

Under wine, a test-only stand-in for ``bcryptprimitives.dll``
(``tests/c_master/bcryptprimitives.c``; wine 8 lacks the DLL, every Windows 10
and 11 has it) sits beside the master's exe. The wine prefix is
``target/wine`` (made on first use), with ``WINEDEBUG=-all``.

The tools come from ``scripts/cross.sh`` (run by scripts/test.sh); outside CI a
test whose tool is missing is skipped, under CI (``CI`` set) it fails.
"""
import os
import pathlib
import shutil
import subprocess
import time
import zipfile

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy")
from fmpy import extract, read_model_description  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU_PATH = ROOT / "target" / "fmu" / "PlanetaryGearbox.fmu"
SO_PATH = ROOT / "target" / "release" / "libplanetary_gearbox.so"
MODEL_IDENTIFIER = "PlanetaryGearbox"
C_MASTER = ROOT / "tests" / "c_master"
WINE_PREFIX = ROOT / "target" / "wine"
MINGW_CC = os.environ.get("FMU_MINGW_CC", "x86_64-w64-mingw32-gcc")

BINARIES = {
    "linux64": f"binaries/linux64/{MODEL_IDENTIFIER}.so",
    "win64": f"binaries/win64/{MODEL_IDENTIFIER}.dll",
    "darwin64": f"binaries/darwin64/{MODEL_IDENTIFIER}.dylib",
}

FMI2_FUNCTIONS = {
    "fmi2" + n
    for n in (
        "GetTypesPlatform GetVersion SetDebugLogging Instantiate FreeInstance SetupExperiment "
        "EnterInitializationMode ExitInitializationMode Terminate Reset GetReal GetInteger GetBoolean "
        "GetString SetReal SetInteger SetBoolean SetString GetFMUstate SetFMUstate FreeFMUstate "
        "SerializedFMUstateSize SerializeFMUstate DeSerializeFMUstate GetDirectionalDerivative "
        "SetRealInputDerivatives GetRealOutputDerivatives DoStep CancelStep GetStatus GetRealStatus "
        "GetIntegerStatus GetBooleanStatus GetStringStatus"
    ).split()
}

# The paper's operating point, the master's steps, the solver tolerance.
TORQUE = 30.0
SPEED = 1000.0 * 2.0 * np.pi / 60.0
STEPS = 3000
STEP = 1e-4
TOL = 1e-6
CYCLES = 20
# Rounding between the two platforms' maths libraries, relative to a signal's peak.
ROUNDING = 1e-12


def report(name, **figures):
    """Prints a test's measured figures (shown with pytest -s or -rA)."""
    print(f"\n[{name}] " + ", ".join(f"{k} = {v}" for k, v in figures.items()))


def need(tool, what):
    """The path of `tool`, or a skip (a failure under CI) naming what needs it."""
    path = shutil.which(tool) if tool and not os.path.isabs(tool) else tool
    if path and os.path.exists(path):
        return path
    message = f"{tool} not found, needed for {what} (scripts/cross.sh installs it)"
    if os.environ.get("CI"):
        pytest.fail(message)
    pytest.skip(message)


def wine_executable():
    wine = os.environ.get("WINE") or shutil.which("wine64") or "/usr/lib/wine/wine64"
    return need(wine, "running the win64 library")


@pytest.fixture(scope="module")
def fmu_file():
    """The packaged FMU, rebuilt when missing or older than the shared library."""
    stale = not FMU_PATH.exists() or (SO_PATH.exists() and SO_PATH.stat().st_mtime > FMU_PATH.stat().st_mtime)
    if stale:
        subprocess.run(["cargo", "run", "--release", "-p", "fmu_build"], cwd=ROOT, check=True)
    return FMU_PATH


@pytest.fixture(scope="module")
def unzipped(fmu_file, tmp_path_factory):
    return pathlib.Path(extract(str(fmu_file), unzipdir=str(tmp_path_factory.mktemp("fmu"))))


def binary(unzipped, platform):
    path = unzipped / BINARIES[platform]
    assert path.exists(), f"the FMU carries no {BINARIES[platform]}"
    return path


# ---------------------------------------------------------------------------
# Packaging


def test_fmu_carries_every_platform(fmu_file):
    with zipfile.ZipFile(fmu_file) as z:
        names = set(z.namelist())
        sizes = {p: z.getinfo(n).file_size for p, n in BINARIES.items() if n in names}
    report("platforms", **{p: f"{s} bytes" for p, s in sizes.items()})
    assert set(sizes) == set(BINARIES), f"missing: {set(BINARIES) - set(sizes)}"
    assert not [n for n in names if n.startswith("binaries/") and n not in BINARIES.values() and not n.endswith("/")]


@pytest.mark.parametrize("variant", [["--planets", "4"], ["--ports", "torque"], ["--ports", "speed"]],
                         ids=["N4", "TorquePorts", "SpeedPorts"])
def test_planet_count_and_ports_variants_carry_the_same_binaries(fmu_file, tmp_path, variant):
    out = tmp_path / "variant.fmu"
    subprocess.run(["cargo", "run", "--release", "-q", "-p", "fmu_build", "--", *variant, "--out", str(out)], cwd=ROOT, check=True)
    with zipfile.ZipFile(fmu_file) as a, zipfile.ZipFile(out) as b:
        for name in BINARIES.values():
            assert a.read(name) == b.read(name), name
    assert validate_fmu(str(out)) == []


# ---------------------------------------------------------------------------
# Binary formats

# What every Windows 10 and 11 has: the DLLs Rust's standard library and
# msvcrt need, and the api-ms-win API sets.
WINDOWS_SYSTEM_DLLS = {"kernel32.dll", "ntdll.dll", "msvcrt.dll", "userenv.dll", "ws2_32.dll", "bcryptprimitives.dll", "advapi32.dll"}


def test_win64_dll_imports_system_dlls_only_and_exports_the_fmi2_functions(unzipped):
    import pefile

    pe = pefile.PE(str(binary(unzipped, "win64")))
    assert pe.FILE_HEADER.Machine == pefile.MACHINE_TYPE["IMAGE_FILE_MACHINE_AMD64"]
    assert pe.is_dll()
    imports = sorted(e.dll.decode().lower() for e in pe.DIRECTORY_ENTRY_IMPORT)
    exports = {e.name.decode() for e in pe.DIRECTORY_ENTRY_EXPORT.symbols if e.name}
    report("win64", imports=imports, exported=len(exports))
    foreign = [d for d in imports if d not in WINDOWS_SYSTEM_DLLS and not d.startswith("api-ms-win-core-")]
    assert not foreign, f"runtime DLLs that Windows does not have: {foreign}"
    assert exports == FMI2_FUNCTIONS, (exports ^ FMI2_FUNCTIONS)


def _uleb128(data, i):
    value = shift = 0
    while True:
        byte = data[i]
        i += 1
        value |= (byte & 0x7F) << shift
        shift += 7
        if byte < 0x80:
            return value, i


def export_trie(path, header, commands):
    """The names dyld finds in a Mach-O slice: its export trie (LC_DYLD_INFO's
    or LC_DYLD_EXPORTS_TRIE), walked node by node."""
    if "LC_DYLD_EXPORTS_TRIE" in commands:
        cmd = commands["LC_DYLD_EXPORTS_TRIE"][0][0]
        offset, size = cmd.dataoff, cmd.datasize
    else:
        cmd = (commands.get("LC_DYLD_INFO_ONLY") or commands["LC_DYLD_INFO"])[0][0]
        offset, size = cmd.export_off, cmd.export_size
    with open(path, "rb") as f:
        f.seek(header.offset + offset)
        trie = f.read(size)
    names, stack = [], [(0, b"")]
    while stack:
        node, prefix = stack.pop()
        terminal, i = _uleb128(trie, node)
        if terminal:
            names.append(prefix.decode())
        i += terminal
        children = trie[i]
        i += 1
        for _ in range(children):
            end = trie.index(b"\0", i)
            edge, i = trie[i:end], end + 1
            child, i = _uleb128(trie, i)
            stack.append((child, prefix + edge))
    return names


def test_darwin64_dylib_is_universal_and_exports_the_fmi2_functions(unzipped):
    from macholib import mach_o
    from macholib.MachO import MachO

    path = binary(unzipped, "darwin64")
    with open(path, "rb") as f:
        assert f.read(4) == b"\xca\xfe\xba\xbe", "not a universal Mach-O"
    macho = MachO(str(path))
    arches = {}
    for header in macho.headers:
        arch = mach_o.CPU_TYPE_NAMES.get(header.header.cputype, header.header.cputype)
        assert header.header.filetype == mach_o.MH_DYLIB, arch
        commands = {}
        for load, cmd, data in header.commands:
            commands.setdefault(mach_o.LC_NAMES.get(load.cmd, load.cmd), []).append((cmd, data))
        install_name = commands["LC_ID_DYLIB"][0][1].rstrip(b"\0").decode()
        dylibs = sorted(d.rstrip(b"\0").decode() for _, d in commands.get("LC_LOAD_DYLIB", []))
        if "LC_BUILD_VERSION" in commands:
            v = commands["LC_BUILD_VERSION"][0][0].minos
        else:
            v = commands["LC_VERSION_MIN_MACOSX"][0][0].version
        minimum = (v >> 16, (v >> 8) & 0xFF)
        exported = {name.removeprefix("_") for name in export_trie(path, header, commands)}
        arches[arch] = dict(install_name=install_name, dylibs=dylibs, minimum=minimum, signed="LC_CODE_SIGNATURE" in commands)
        assert exported == FMI2_FUNCTIONS, (arch, exported ^ FMI2_FUNCTIONS)
        assert install_name == f"@rpath/{MODEL_IDENTIFIER}.dylib", install_name
        assert dylibs == ["/usr/lib/libSystem.B.dylib"], dylibs
    report("darwin64", **{a: v for a, v in arches.items()})
    assert set(arches) == {"x86_64", "ARM64"}, arches
    assert arches["x86_64"]["minimum"] <= (10, 12)
    assert arches["ARM64"]["minimum"] <= (11, 0)
    # macOS on Apple silicon loads no arm64 code without a signature.
    assert arches["ARM64"]["signed"]


# ---------------------------------------------------------------------------
# The win64 library under wine against the linux64 library, one C master


def wine_env():
    env = dict(os.environ, WINEPREFIX=str(WINE_PREFIX), WINEDEBUG="-all", WINEDLLOVERRIDES="mscoree,mshtml=")
    env.pop("DISPLAY", None)
    return env


def z_path(path):
    """The wine (Windows) name of a Linux path: the Z: drive maps `/`."""
    return "Z:" + str(path).replace("/", "\\")


@pytest.fixture(scope="module")
def wine(tmp_path_factory):
    """wine64 with the prefix made (the first use takes some seconds)."""
    exe = wine_executable()
    WINE_PREFIX.parent.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    subprocess.run([exe, "wineboot", "--init"], env=wine_env(), check=True, capture_output=True, timeout=300)
    report("wine", prefix_ready_in=f"{time.perf_counter() - start:.1f} s")
    return exe


@pytest.fixture(scope="module")
def masters(tmp_path_factory):
    """The C master built for Linux (gcc) and for Windows (mingw-w64), the
    latter with the stand-in bcryptprimitives.dll beside it."""
    cc = need(shutil.which("cc") or "cc", "the Linux test master")
    mingw = need(MINGW_CC, "the Windows test master")
    d = tmp_path_factory.mktemp("masters")
    flags = ["-O2", "-Wall", "-Wextra", "-Werror"]
    subprocess.run([cc, *flags, "-o", str(d / "master"), str(C_MASTER / "master.c"), "-ldl"], check=True)
    subprocess.run([mingw, *flags, "-o", str(d / "master.exe"), str(C_MASTER / "master.c")], check=True)
    subprocess.run([mingw, *flags, "-shared", "-o", str(d / "bcryptprimitives.dll"), str(C_MASTER / "bcryptprimitives.c"), "-ladvapi32"], check=True)
    return d


def master_args(md, tolerance, out_file, library, resources):
    vr = {v.name: v.valueReference for v in md.modelVariables}
    outputs = [v.name for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    args = [str(library), md.guid, resources, repr(tolerance), str(STEPS), repr(STEP), str(out_file), str(CYCLES)]
    args += [str(vr["input_torque"]), repr(TORQUE), str(vr["input_speed"]), repr(SPEED)]
    return outputs, args + [str(vr[n]) for n in outputs]


def run_linux(masters, unzipped, md, tolerance, out_file):
    outputs, args = master_args(md, tolerance, out_file, binary(unzipped, "linux64"), (unzipped / "resources").as_uri())
    p = subprocess.run([str(masters / "master"), *args], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    return outputs, np.loadtxt(out_file), p


def test_win64_under_wine_matches_linux64(wine, masters, unzipped, tmp_path):
    md = read_model_description(str(unzipped))
    # The DLL goes beside the master (Windows looks there first).
    shutil.copy(binary(unzipped, "win64"), masters / f"{MODEL_IDENTIFIER}.dll")
    resources = "file:///" + z_path(unzipped / "resources").replace("\\", "/")
    outputs, args = master_args(md, TOL, z_path(tmp_path / "win.txt"), z_path(masters / f"{MODEL_IDENTIFIER}.dll"), resources)
    start = time.perf_counter()
    p = subprocess.run([wine, str(masters / "master.exe"), *args], env=wine_env(), capture_output=True, text=True, timeout=600)
    wine_seconds = time.perf_counter() - start
    assert p.returncode == 0, p.stdout + p.stderr
    assert f"master: {STEPS} steps, {CYCLES} cycles, 0 failures" in p.stdout, p.stdout + p.stderr
    win = np.loadtxt(tmp_path / "win.txt")

    _, linux, lp = run_linux(masters, unzipped, md, TOL, tmp_path / "linux.txt")
    assert f"master: {STEPS} steps, {CYCLES} cycles, 0 failures" in lp.stdout
    # The solver's own global error at TOL: the difference to a run at TOL/100.
    _, fine, _ = run_linux(masters, unzipped, md, TOL / 100, tmp_path / "fine.txt")
    assert win.shape == linux.shape == (STEPS, 1 + len(outputs))
    assert np.array_equal(win[:, 0], linux[:, 0])

    diff = np.max(np.abs(win - linux), axis=0)[1:]
    e_tol = np.max(np.abs(linux - fine), axis=0)[1:]
    peak = np.max(np.abs(linux), axis=0)[1:]
    scale = np.where(peak > 0, peak, 1.0)
    worst = int(np.argmax(diff / scale))
    identical = int(np.sum(diff == 0))
    report(
        "win64 vs linux64",
        outputs=len(outputs),
        bit_identical=identical,
        max_difference=f"{diff[worst] / scale[worst]:.2e} of the peak ({outputs[worst]})",
        solver_error_there=f"{e_tol[worst] / scale[worst]:.2e} of the peak",
        max_beyond_solver_error=f"{np.max(np.maximum(diff - e_tol, 0) / scale):.2e} of the peak",
        wine_run=f"{wine_seconds:.1f} s",
    )
    assert np.all(np.isfinite(win))
    # Within the solver's own error; signals that the tolerance does not move
    # (the tabulated mesh and bearing stiffnesses) within rounding.
    bound = e_tol + ROUNDING * scale
    beyond = [(outputs[k], diff[k], bound[k]) for k in range(len(outputs)) if diff[k] > bound[k]]
    assert not beyond, f"win64 differs from linux64 beyond the solver's own error: {beyond}"


def test_a_panic_is_caught_in_a_dll_linked_as_the_fmu_library(wine, masters, tmp_path):
    """The probe DLL, built for x86_64-pc-windows-gnu in the release profile and
    linked by mingw-w64 like the FMU's DLL, panics 8 frames down and catches
    the panic: every frame's guard is dropped and nothing is printed."""
    mingw = need(MINGW_CC, "the unwind probe")
    target_dir = ROOT / "target" / "unwind_probe"
    env = dict(os.environ, CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER=mingw)
    manifest = ROOT / "tests" / "unwind_probe" / "Cargo.toml"
    subprocess.run(
        ["cargo", "build", "--release", "-q", "--manifest-path", str(manifest), "--target", "x86_64-pc-windows-gnu", "--target-dir", str(target_dir)],
        env=env,
        check=True,
    )
    dll = target_dir / "x86_64-pc-windows-gnu" / "release" / "unwind_probe.dll"
    shutil.copy(dll, masters / "unwind_probe.dll")
    subprocess.run([mingw, "-O2", "-Wall", "-Werror", "-o", str(masters / "unwind.exe"), str(C_MASTER / "unwind.c")], check=True)
    p = subprocess.run([wine, str(masters / "unwind.exe"), z_path(masters / "unwind_probe.dll"), "8"], env=wine_env(), capture_output=True, text=True, timeout=300)
    report("unwind", stdout=p.stdout.strip(), stderr=p.stderr.strip() or "(empty)")
    assert p.returncode == 0, p.stdout + p.stderr
    assert p.stdout.strip() == "unwind: caught, 8 guards dropped"
    assert p.stderr == ""
