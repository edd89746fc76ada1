"""Crack-severity sweep through the PlanetaryGearbox FMU, on Dask.

    python -m examples.sweep run   [--out out/sweep/results.csv] [--workers 2 | --scheduler ADDR] ...
    python -m examples.sweep map   [--table out/sweep/results.csv] [--out out/sweep]
    python -m examples.sweep bench [--cases 24] [--workers-list 1,2]
    python -m examples.sweep limits [--angles 30,45,60]

Run from the repository root after `cargo run --release -p fmu_build` (the FMU) and
`cargo build --release` (the `gearbox` CLI gives the depth limits).
"""
from __future__ import annotations

import argparse
import json
import math
import os
import signal
import sys
import tempfile
import time
from pathlib import Path

from . import cases as cases_mod
from . import mapping as mapping_mod
from . import run as run_mod


def _floats(text):
    return [float(x) for x in str(text).split(",") if x.strip()]


def _timing(args):
    return {"settle": args.settle, "duration": args.duration, "step": args.step,
            "bandwidth": args.bandwidth}


def build_cases(args) -> list[dict]:
    """The case list of `run`: crack map, healthy spread, invalid cases."""
    timing = _timing(args)
    limits = None
    if args.max_depth is not None:
        limits = {a: args.max_depth * 1e-3 for a in _floats(args.angles)}
    case_list = cases_mod.crack_map(depths=args.depths, angles_deg=_floats(args.angles),
                                    torques=_floats(args.torques),
                                    speeds_rpm=_floats(args.speeds), gear=args.gear,
                                    tooth=args.tooth, limits=limits, **timing)
    if not args.no_healthy:
        case_list += cases_mod.healthy_spread(torques=_floats(args.torques),
                                              speeds_rpm=_floats(args.speeds), **timing)
    if not args.no_invalid:
        case_list += cases_mod.invalid_cases(**timing)
    return case_list


def _killer(after: int, state: dict):
    """on_result hook: SIGKILLs the process of a worker that is running a case once
    `after` rows are in (local workers only), and remembers what it killed."""

    def hook(row, done, client):
        if state.get("killed") or done < after:
            return
        processing = client.processing()
        busy = [(addr, keys) for addr, keys in processing.items() if keys]
        if not busy:
            return
        addr, keys = busy[0]
        pid = client.run(os.getpid, workers=[addr])[addr]
        os.kill(pid, signal.SIGKILL)
        state.update(killed=addr, pid=pid, in_flight=[str(k) for k in keys], after=done,
                     at=time.strftime("%H:%M:%S"))
        print(f"\nkilled worker {addr} (pid {pid}) while it held {list(map(str, keys))}",
              file=sys.stderr)

    return hook


def cmd_run(args):
    case_list = build_cases(args)
    state = {}
    hook = _killer(args.kill_worker_after, state) if args.kill_worker_after else None
    summary = run_mod.run_sweep(case_list, args.out, workers=args.workers,
                                scheduler=args.scheduler, fmu_path=args.fmu,
                                retries=args.retries, progress=not args.no_progress,
                                on_result=hook)
    if state:
        rows = {r["key"]: r for r in run_mod.read_table(args.out)}
        keys = [k.removeprefix("case-") for k in state["in_flight"]]
        state["in_flight_rows"] = [{"key": k, "status": rows.get(k, {}).get("status"),
                                    "worker": rows.get(k, {}).get("worker")} for k in keys]
        summary["kill"] = state
    summary["table"] = str(args.out)
    print(json.dumps(summary, indent=1))


def cmd_map(args):
    mapping = mapping_mod.write_mapping(args.table, args.out, plots=not args.no_plots)
    print("\n".join(mapping_mod.summary_lines(mapping)))
    print(f"wrote {Path(args.out) / 'mapping.json'}")


def cmd_bench(args):
    """The same case list on a LocalCluster of each worker count, one after the other,
    each into a fresh table; cases per minute from the first submit to the last row
    (cluster start-up excluded, reported apart)."""
    timing = _timing(args)
    per_angle = max(1, -(-args.cases // 3))  # enough depths per angle for --cases, then cut
    case_list = cases_mod.crack_map(depths=per_angle, torques=(30.0,), **timing)[: args.cases]
    results = []
    for n in [int(x) for x in args.workers_list.split(",")]:
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            cluster = run_mod.local_cluster(n)
            from distributed import Client

            client = Client(cluster)
            client.wait_for_workers(n)
            startup = time.perf_counter() - t0
            try:
                s = run_mod.run_sweep(case_list, Path(tmp) / "t.csv", client=client,
                                      fmu_path=args.fmu, progress=not args.no_progress)
            finally:
                client.close()
                cluster.close()
            results.append({"workers": n, "cases": s["run"], "ok": s["ok"],
                            "wall_s": round(s["wall_s"], 2),
                            "cases_per_min": round(s["cases_per_min"], 1),
                            "cluster_startup_s": round(startup, 2)})
            print(json.dumps(results[-1]), file=sys.stderr)
    if len(results) > 1:
        base = results[0]["cases_per_min"]
        for r in results:
            r["speedup"] = round(r["cases_per_min"] / base, 2)
    out = {"timing": timing, "cpu_count": os.cpu_count(), "results": results}
    print(json.dumps(out, indent=1))
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=1) + "\n")


def cmd_limits(args):
    for a in _floats(args.angles):
        lim = cases_mod.depth_limit(math.radians(a), args.gear)
        print(f"{args.gear} {a:g}°: message limit {lim * 1e3:.3f} mm, "
              f"sweep maximum {(lim - 1e-6) * 1e3:.3f} mm")


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m examples.sweep", description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)

    def timing_opts(p, duration=1.0):
        p.add_argument("--settle", type=float, default=cases_mod.DEFAULTS["settle"],
                       help="settling time, not recorded [s] (default %(default)s)")
        p.add_argument("--duration", type=float, default=duration,
                       help="recorded time [s] (default %(default)s)")
        p.add_argument("--step", type=float, default=cases_mod.DEFAULTS["step"],
                       help="communication step = sample interval [s] (default %(default)s)")
        p.add_argument("--bandwidth", type=float, default=cases_mod.DEFAULTS["bandwidth"],
                       help="sensor bandwidth [Hz]: low-pass before the sensor indicators, "
                       "0 = none (default %(default)s)")
        p.add_argument("--fmu", default=str(run_mod.DEFAULT_FMU))
        p.add_argument("--no-progress", action="store_true")

    p = sub.add_parser("run", help="run the sweep into a CSV table (skips cases already in it)")
    p.add_argument("--out", default="out/sweep/results.csv")
    p.add_argument("--depths", type=int, default=20, help="depths from 0 to the limit (default 20)")
    p.add_argument("--angles", default="30,45,60", help="crack angles [deg] (default 30,45,60)")
    p.add_argument("--torques", default="20,30,40", help="input torques [N.m] (default 20,30,40)")
    p.add_argument("--speeds", default="1000", help="input speeds [rpm] (default 1000)")
    p.add_argument("--gear", default="sun", choices=["sun", "planet", "ring"])
    p.add_argument("--tooth", type=int, default=0)
    p.add_argument("--max-depth", type=float, default=None,
                   help="largest depth [mm] at every angle instead of the model's limit")
    p.add_argument("--no-healthy", action="store_true", help="without the healthy spread")
    p.add_argument("--no-invalid", action="store_true", help="without the two failing cases")
    p.add_argument("--workers", type=int, default=2, help="LocalCluster workers (default 2)")
    p.add_argument("--scheduler", default=None, help="address of an existing Dask scheduler")
    p.add_argument("--retries", type=int, default=2)
    p.add_argument("--kill-worker-after", type=int, default=0, metavar="N",
                   help="demo: SIGKILL a busy local worker once N rows are in")
    timing_opts(p)
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("map", help="mapping.json and plots from a results table")
    p.add_argument("--table", default="out/sweep/results.csv")
    p.add_argument("--out", default="out/sweep")
    p.add_argument("--no-plots", action="store_true")
    p.set_defaults(func=cmd_map)

    p = sub.add_parser("bench", help="cases per minute for each worker count, same cases")
    p.add_argument("--cases", type=int, default=24)
    p.add_argument("--workers-list", default="1,2")
    p.add_argument("--json", default=None, help="also write the figures to this file")
    timing_opts(p)
    p.set_defaults(func=cmd_bench)

    p = sub.add_parser("limits", help="largest valid crack depth per angle (from the model)")
    p.add_argument("--angles", default="30,45,60")
    p.add_argument("--gear", default="sun", choices=["sun", "planet", "ring"])
    p.set_defaults(func=cmd_limits)

    args = ap.parse_args(argv)
    args.func(args)


if __name__ == "__main__":
    main()
