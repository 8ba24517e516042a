#!/usr/bin/env python3
"""Runs `medialhex run` on every HexMe model in models/hexme and writes docs/coverage.md.

    python3 scripts/hexme.py [BUILD] [--timeout S] [--jobs N] [--only PATTERN] [--no-invariance]

BUILD is the CMake build tree (default: build) holding src/app/medialhex and bench/invariance.
Each model runs with a time limit (default 300 s), N models at a time (default 1: each run uses
both cores). A model counts as meshed when `run` exits 0 and its mesh has no inverted hex and no
non-conformal face, a volume error of at most 0.5 %, boundary nodes within 1e-3 of the diagonal
of the CAD boundary, every CAD edge followed by mesh edges, and a worst scaled Jacobian of at
least 0.3. For every meshed model, bench/invariance runs its copies (scaled by 1e-3, 1e3 and
1024, moved far, turned, stored as B-splines): *invariant* when every copy gives the same route,
blocks and hexes. The file is generated (commit and date in it): never edit it by hand. Standard
library only.
"""
from __future__ import annotations

import argparse
import concurrent.futures
import datetime
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MODELS = ROOT / "models" / "hexme"
DOC = ROOT / "docs" / "coverage.md"
SERIES = {"s": "simple", "n": "nasty", "i": "industrial"}

# The bar a run's mesh must clear to count as meshed (see the module docstring).
MAX_VOLUME_ERROR = 0.005
MAX_BOUNDARY_DISTANCE = 1e-3
MIN_SCALED_JACOBIAN = 0.3


def verdict(report: dict) -> str:
    """Why a run's mesh does not count as meshed, or 'meshed'."""
    h = report.get("hex")
    if h is None:
        return "no mesh"
    why = []
    if h["inverted"]:
        why.append(f"{h['inverted']} inverted")
    if h["nonconformal_faces"]:
        why.append(f"{h['nonconformal_faces']} non-conformal faces")
    if h["volume_error"] > MAX_VOLUME_ERROR:
        why.append(f"volume error {h['volume_error']:.2%}")
    if h["max_boundary_distance"] > MAX_BOUNDARY_DISTANCE:
        why.append(f"boundary distance {h['max_boundary_distance']:.1e}")
    lost = h.get("groups", {}).get("edges_not_followed", [])
    if lost:
        why.append(f"{len(lost)} CAD edges not followed")
    if h["min_scaled_jacobian"] < MIN_SCALED_JACOBIAN:
        why.append(f"min SJ {h['min_scaled_jacobian']:.3f}")
    return "; ".join(why) if why else "meshed"


def run_model(binary: Path, model: Path, timeout: float) -> dict:
    """One `medialhex run`: its report's figures, verdict and failure."""
    row = {"model": model.stem, "series": model.name[0]}
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out"
        start = time.monotonic()
        try:
            p = subprocess.run([str(binary), "run", str(model), "-o", str(out), "-q"], capture_output=True,
                               text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            row.update(verdict=f"over {timeout:g} s", failure="time limit")
            return row
        row["seconds"] = time.monotonic() - start
        report_file = out / "report.json"
        report = json.loads(report_file.read_text()) if report_file.exists() else {}
    row["route"] = report.get("route", "")
    row["blocks"] = report.get("blocks", {}).get("count", "")
    h = report.get("hex")
    if h:
        row.update(hexes=h["count"], min_sj=h["min_scaled_jacobian"], avg_sj=h["avg_scaled_jacobian"])
    err = report.get("error") or (p.stderr.strip().splitlines() or [""])[-1]
    row["verdict"] = verdict(report) if p.returncode == 0 else "failed"
    if p.returncode != 0 or row["verdict"] != "meshed":
        row["failure"] = err.replace("medialhex: error: ", "").replace(str(model) + ": ", "")
    return row


def invariance(binary: Path, model: Path, timeout: float) -> str:
    """'yes' when every copy of bench/invariance keeps the route, blocks and hexes, else what changed."""
    try:
        p = subprocess.run([str(binary), str(model)], capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return f"over {timeout:g} s"
    rows = [line.split("|")[1:-1] for line in p.stdout.splitlines() if line.startswith("|")][2:]
    if p.returncode != 0 or not rows:
        return "not run"
    seen = {(r[2].strip(), r[3].strip(), r[4].strip()) for r in rows}
    if len(seen) == 1:
        return "yes"
    hexes = sorted({int(r[4]) for r in rows if r[4].strip()})
    routes = {r[2].strip() for r in rows}
    blocks = {r[3].strip() for r in rows}
    if len(routes) > 1 or len(blocks) > 1:
        return f"no: {len(routes)} routes, blocks {'/'.join(sorted(blocks))}"
    return f"no: hexes {hexes[0]}–{hexes[-1]}"


def cell(v, fmt="{}"):
    return "" if v in (None, "") else fmt.format(v)


def table(rows: list[dict]) -> list[str]:
    out = ["| model | route | blocks | hexes | min SJ | avg SJ | time (s) | verdict | invariant | failure |",
           "|---|---|---:|---:|---:|---:|---:|---|---|---|"]
    for r in rows:
        failure = r.get("failure", "").replace("|", "/")
        if len(failure) > 160:
            failure = failure[:157] + "..."
        out.append(f"| {r['model']} | {r.get('route', '')} | {cell(r.get('blocks'))} | {cell(r.get('hexes'))} | "
                   f"{cell(r.get('min_sj'), '{:.3f}')} | {cell(r.get('avg_sj'), '{:.3f}')} | "
                   f"{cell(r.get('seconds'), '{:.1f}')} | {r['verdict']} | {r.get('invariant', '')} | {failure} |")
    return out


def write(rows: list[dict], args) -> None:
    commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip()
    lines = ["# Coverage of the HexMe models",
             "",
             f"Generated by `make hexme` (scripts/hexme.py) at commit {commit} on "
             f"{datetime.date.today().isoformat()}: never edit by hand. Each model: `medialhex run` at "
             f"default settings, at most {args.timeout:g} s. *Meshed*: exit 0, no inverted hex, no "
             f"non-conformal face, volume error ≤ {MAX_VOLUME_ERROR:.1%}, boundary nodes within "
             f"{MAX_BOUNDARY_DISTANCE:g} of the diagonal of the CAD boundary, every CAD edge followed by "
             f"mesh edges, worst scaled Jacobian ≥ {MIN_SCALED_JACOBIAN}. *Invariant* (meshed models "
             "only): the copies of `bench/invariance` (scaled by 1e-3, 1e3 and 1024, moved by 1e4 "
             "diagonals, turned, stored as B-splines) keep its route, blocks and hexes.",
             ""]
    for key, name in SERIES.items():
        series = [r for r in rows if r["series"] == key]
        if series:
            meshed = sum(r["verdict"] == "meshed" for r in series)
            invariant = sum(r.get("invariant") == "yes" for r in series)
            lines.append(f"- **{name}** ({key}): {meshed} of {len(series)} meshed, {invariant} of them invariant")
    lines += [""] + table(rows) + [""]
    DOC.write_text("\n".join(lines))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("build", nargs="?", default="build")
    ap.add_argument("--timeout", type=float, default=300)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--only", default="*", help="glob of model file names (default: all)")
    ap.add_argument("--no-invariance", action="store_true", help="leave the invariant column empty")
    args = ap.parse_args()
    build = (ROOT / args.build) if not Path(args.build).is_absolute() else Path(args.build)
    binary, bench = build / "src" / "app" / "medialhex", build / "bench" / "invariance"
    if not binary.exists():
        sys.exit(f"hexme: {binary} not found: build first (make build)")
    models = sorted(p for p in MODELS.glob(args.only) if p.suffix.lower() in (".step", ".stp"))
    if not models:
        sys.exit(f"hexme: no model in {MODELS} matches {args.only}")
    rows = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        for row, model in zip(pool.map(lambda m: run_model(binary, m, args.timeout), models), models):
            print(f"{row['model']}: {row['verdict']} ({row.get('seconds', args.timeout):.1f} s)", flush=True)
            if row["verdict"] == "meshed" and not args.no_invariance and bench.exists():
                row["invariant"] = invariance(bench, model, 7 * args.timeout)
                print(f"  invariant: {row['invariant']}", flush=True)
            rows.append(row)
    write(rows, args)
    print(f"wrote {DOC.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
