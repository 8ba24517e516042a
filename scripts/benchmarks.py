#!/usr/bin/env python3
"""Runs medialhex's benchmarks and writes docs/benchmarks.md from their results.

    python3 scripts/benchmarks.py [BUILD]            # `make bench`: every section
    python3 scripts/benchmarks.py --compare [BUILD]  # `make compare`: the Gmsh comparison only

BUILD is the CMake build tree (default: build) holding bench/bench_medial, bench/bench_fields,
bench/bench_network (Google Benchmark) and bench/compare_gmsh. Each Google Benchmark binary is
run with its JSON output in a temporary file, each benchmark repeated (--repetitions); the
tables give the median wall time over the repetitions and their range. compare_gmsh prints a
Markdown table, which goes into its own section as it is.

Each section of the file lies between `<!-- section: NAME -->` and `<!-- end: NAME -->`: a run
rewrites the sections it ran and keeps the others (`--compare` keeps the benchmark tables, a
run with `--no-compare` keeps the comparison). Standard library only.
"""
from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import re
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DOC = Path("docs/benchmarks.md")  # relative to ROOT; also the path left out of the dirty check

# What each benchmark family measures, per binary, in the order the tables list them.
BINARIES = {
    "bench_medial": {
        "title": "Stage 2: medial object",
        "about": "The medial stage per model at the default density, beside the bare CGAL Delaunay "
        "triangulation of the boundary samples at the spacing the stage settles on (the "
        "triangulation its Voronoi analysis starts from). *samples*: the number of those samples.",
        "families": {
            "BM_MedialStage": "medial stage (whole)",
            "BM_MedialNoRemesh": "medial stage without re-meshing the sheets",
            "BM_Delaunay": "Delaunay triangulation of the samples",
        },
        "ratios": [("medial stage / Delaunay", "BM_MedialStage", "BM_Delaunay"),
                   ("without re-meshing / Delaunay", "BM_MedialNoRemesh", "BM_Delaunay")],
    },
    "bench_fields": {
        "title": "Stages 3–4: frames, cross fields, singularity lines",
        "about": "Stages 3–4 on the medial object of each model (computed once at spacing 0.02), "
        "beside the medial stage on the same model; and one cross-field solve, the box's largest "
        "sheet, at three sample spacings (fractions of the diagonal). *vertices*: that sheet's "
        "vertices; *µs per vertex*: the solve's wall time divided by them.",
        "families": {
            "BM_MedialStage": "medial stage",
            "BM_Fields": "stages 3–4 (frames, cross fields, singularities)",
            "BM_CrossFieldScaling": "cross field of the largest sheet",
        },
        "ratios": [("stages 3–4 / medial stage", "BM_Fields", "BM_MedialStage")],
    },
    "bench_network": {
        "title": "Stages 5–6: line network, partition surfaces",
        "about": "Stages 5–6 as the pipeline runs them (tracing with the closer, then the boundary "
        "lines and partition surfaces) on the fields of each model, beside the medial stage on "
        "the same model. *pieces*: the traced streamline pieces (a model without "
        "singularity lines has none, and the stages have nothing to do).",
        "families": {
            "BM_MedialStage": "medial stage",
            "BM_NetworkAndPartition": "stages 5–6 (network, partition)",
        },
        "ratios": [("stages 5–6 / medial stage", "BM_NetworkAndPartition", "BM_MedialStage")],
    },
}

# Counters: how to show them (header, scale to apply, format).
COUNTERS = {
    "samples": ("samples", 1.0, "{:.0f}"),
    "vertices": ("vertices", 1.0, "{:.0f}"),
    "pieces": ("pieces", 1.0, "{:.0f}"),
    # kIsIterationInvariantRate | kInvert: seconds per vertex.
    "us_per_vertex": ("µs per vertex", 1e6, "{:.1f}"),
}

COMPARE_ABOUT = (
    "`bench/compare_gmsh`: for each model, the whole `medialhex run` pipeline (mesh size: "
    "diagonal / 50) against Gmsh's automatic all-hex route (a tetrahedral mesh with every "
    "tetrahedron split into four hexes, `Mesh.SubdivisionAlgorithm = 2`) at about the same number "
    "of hexes. Both meshes are measured with medialhex's scaled Jacobian (SJ). Times: medialhex's "
    "is the whole run from the file, Gmsh's only its 3D meshing call (from the BREP medialhex "
    "wrote). One run each, no repetitions."
)


def sh(args: list[str], **kw) -> str:
    return subprocess.run(args, cwd=ROOT, check=True, capture_output=True, text=True, **kw).stdout.strip()


# --- the header: machine, date, commit -------------------------------------------------------


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def memory() -> str:
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemTotal:"):
                return f"{int(line.split()[1]) / 1024 / 1024:.1f} GiB"
    except OSError:
        pass
    return "unknown"


def load_average() -> str:
    try:
        return " / ".join(Path("/proc/loadavg").read_text().split()[:3])
    except OSError:
        return "unknown"


def commit() -> str:
    try:
        rev = sh(["git", "rev-parse", "--short", "HEAD"])
        dirty = sh(["git", "--no-optional-locks", "status", "--porcelain", "--", ".", f":!{DOC}"])
    except (OSError, subprocess.CalledProcessError):
        return "unknown (not a git checkout)"
    return f"`{rev}`" + (" + uncommitted changes" if dirty else "")


def build_type(build: Path) -> str:
    try:
        m = re.search(r"^CMAKE_BUILD_TYPE:\w+=(.*)$", (build / "CMakeCache.txt").read_text(), re.M)
        return m.group(1) if m and m.group(1) else "unset"
    except OSError:
        return "unknown"


def now() -> str:
    return datetime.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")


def header(build: Path, stamp: dict) -> str:
    cores = os.cpu_count() or 0
    repeated = "" if not stamp.get("repetitions") else (
        f" Each benchmark was\nrepeated {stamp['repetitions']} times: *wall time* is the median of the repetitions' "
        "mean time per\niteration, *range* the fastest and slowest repetition.")
    return f"""# Benchmarks

*Generated by `make bench` (`scripts/benchmarks.py`, from the JSON output of the Google Benchmark
binaries in `bench/`): do not edit this file by hand; run `make bench` again
(`make compare` re-runs only the Gmsh comparison).*

| | |
|---|---|
| machine | {cpu_model()}, {cores} cores, {memory()} memory ({platform.system()} {platform.release()}) |
| date | {stamp['date']} |
| commit | {stamp['commit']} |
| build | `{build}`, CMAKE_BUILD_TYPE={build_type(build)} |
| load average (1 / 5 / 15 min) | {stamp['load_start']} at the start, {stamp['load_end']} at the end |
| duration | {stamp['duration']} |

All figures are **wall times** on a machine that may have been shared with other work while they
ran (its load average is above); the stages' parallel steps use their default worker threads.
Compare rows of one table, run together, rather than runs on different days.{repeated}
"""


# --- Google Benchmark binaries ----------------------------------------------------------------


def short_model(label: str) -> str:
    if label.startswith("builtin:"):
        return label[len("builtin:"):]
    if "/" in label or label.endswith((".step", ".stp", ".brep")):
        return Path(label).stem
    return label


def run_benchmark(exe: Path, repetitions: int, min_time: float) -> tuple[dict, float]:
    with tempfile.TemporaryDirectory(prefix="medialhex-bench-") as tmp:
        out = Path(tmp) / "out.json"
        args = [str(exe), f"--benchmark_repetitions={repetitions}", f"--benchmark_min_time={min_time}",
                "--benchmark_format=json", f"--benchmark_out={out}", "--benchmark_out_format=json"]
        t0 = time.monotonic()
        # The console copy of the JSON goes nowhere; progress is ours.
        subprocess.run(args, cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
        return json.loads(out.read_text()), time.monotonic() - t0


def to_ms(value: float, unit: str) -> float:
    return value * {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[unit]


def fmt_ms(ms: float) -> str:
    if ms >= 1000:
        return f"{ms / 1000:.2f} s"
    if ms >= 100:
        return f"{ms:.0f} ms"
    if ms >= 10:
        return f"{ms:.1f} ms"
    if ms >= 0.1:
        return f"{ms:.2f} ms"
    return f"{ms * 1000:.1f} µs"


def fmt_ratio(r: float) -> str:
    if r >= 10:
        return f"{r:.0f}×"
    if r >= 1:
        return f"{r:.1f}×"
    if r >= 0.01:
        return f"{r:.2f}×"
    return "< 0.01×"


def collect(data: dict) -> list[dict]:
    """One entry per benchmark instance: family, model, median / min / max wall time (ms), counters."""
    runs: dict[str, dict] = {}
    for b in data["benchmarks"]:
        if b.get("run_type", "iteration") != "iteration" or b.get("error_occurred"):
            continue
        name = b.get("run_name", b["name"])
        r = runs.setdefault(name, {
            "family": name.split("/")[0], "model": short_model(b.get("label", "") or name),
            "label": b.get("label", ""), "times": [], "counters": {}, "iterations": b["iterations"],
        })
        r["times"].append(to_ms(b["real_time"], b["time_unit"]))
        for key in COUNTERS:
            if key in b:
                r["counters"][key] = b[key]
        for key, value in b.items():  # counters no table knows: keep them too
            if key not in r["counters"] and key not in KNOWN_KEYS and isinstance(value, (int, float)):
                r["counters"][key] = value
    for r in runs.values():
        r["median"] = statistics.median(r["times"])
        m = re.match(r"spacing ([0-9.]+)$", r["label"])
        if m:  # BM_CrossFieldScaling: one model at several spacings
            r["model"] = f"box, spacing {float(m.group(1)):g}"
    return list(runs.values())


KNOWN_KEYS = {"family_index", "per_family_instance_index", "repetitions", "repetition_index", "threads",
              "iterations", "real_time", "cpu_time", "time_unit"}


def benchmark_section(name: str, data: dict, seconds: float) -> str:
    spec = BINARIES[name]
    runs = collect(data)
    families = list(spec["families"])
    families += [f for f in dict.fromkeys(r["family"] for r in runs) if f not in families]
    models = list(dict.fromkeys(r["model"] for r in runs))
    counters = list(dict.fromkeys(k for r in runs for k in r["counters"]))
    heads = [COUNTERS.get(k, (k, 1.0, "{:g}"))[0] for k in counters]
    ctx = data.get("context", {})
    load = " / ".join(f"{x:.2f}" for x in ctx.get("load_avg", [])) or "unknown"
    lines = [f"## {spec['title']} (`bench/{name}`)", "", spec["about"], "",
             f"Ran in {seconds:.0f} s; load average when it started: {load}.", "",
             "| model | measured | wall time | range | iterations | " + " | ".join(heads) + (" |" if heads else ""),
             "|---|---|--:|--:|--:|" + "--:|" * len(heads)]
    by_key = {(r["model"], r["family"]): r for r in runs}
    for model in models:
        for fam in families:
            r = by_key.get((model, fam))
            if not r:
                continue
            cells = []
            for k in counters:
                label, scale, form = COUNTERS.get(k, (k, 1.0, "{:g}"))
                cells.append(form.format(r["counters"][k] * scale) if k in r["counters"] else "")
            what = spec["families"].get(fam, fam.removeprefix("BM_"))
            spread = f"{fmt_ms(min(r['times']))} – {fmt_ms(max(r['times']))}"
            lines.append(f"| {model} | {what} | {fmt_ms(r['median'])} | {spread} | {r['iterations']} | "
                         + " | ".join(cells) + (" |" if cells else ""))
    for title, num, den in spec.get("ratios", []):
        rows = []
        for model in models:
            a, b = by_key.get((model, num)), by_key.get((model, den))
            if a and b and b["median"] > 0:
                rows.append(f"| {model} | {fmt_ms(a['median'])} | {fmt_ms(b['median'])} | "
                            f"{fmt_ratio(a['median'] / b['median'])} |")
        if rows:
            n, d = spec["families"].get(num, num), spec["families"].get(den, den)
            lines += ["", f"**{title}**, per model (medians):", "", f"| model | {n} | {d} | ratio |",
                      "|---|--:|--:|--:|", *rows]
    return "\n".join(lines) + "\n"


# --- compare_gmsh -----------------------------------------------------------------------------


def compare_section(exe: Path, timeout: float) -> str:
    stamp = f"Run on {now()} at commit {commit()}, load average {load_average()} at the start"
    t0 = time.monotonic()
    rows: list[str] = []
    with tempfile.TemporaryFile("w+") as err:
        proc = subprocess.Popen([str(exe)], cwd=ROOT, stdout=subprocess.PIPE, stderr=err, text=True,
                                start_new_session=True)
        timer = threading.Timer(timeout, lambda: os.killpg(proc.pid, signal.SIGKILL))
        timer.start()
        try:
            assert proc.stdout is not None
            for line in proc.stdout:  # one row per model, flushed as it is done
                line = line.rstrip("\n")
                if line.startswith("|"):
                    rows.append(line)
                    print(line, flush=True)
            proc.wait()
        finally:
            timer.cancel()
        note = ""
        if time.monotonic() - t0 >= timeout and proc.returncode != 0:
            note = f"\n*compare_gmsh was stopped after {timeout:.0f} s; the rows above are the models it finished.*\n"
        elif proc.returncode != 0:
            err.seek(0)
            last = (err.read().strip().splitlines() or [""])[-1]
            note = f"\n*compare_gmsh stopped (exit code {proc.returncode}) after the rows above: {last}*\n"
    seconds = time.monotonic() - t0
    return ("## medialhex against Gmsh's all-hex subdivision (`bench/compare_gmsh`)\n\n"
            f"{COMPARE_ABOUT}\n\n{stamp}; it took {seconds:.0f} s.\n\n" + "\n".join(rows) + "\n" + note)


# --- the file ---------------------------------------------------------------------------------


NOTICE = "<!-- Generated by `make bench` (scripts/benchmarks.py): do not edit this file by hand. -->\n"


def wrap(name: str, body: str) -> str:
    return f"<!-- section: {name} -->\n{body.rstrip()}\n<!-- end: {name} -->\n"


def read_sections(text: str) -> dict[str, str]:
    return {m.group(1): m.group(0) for m in
            re.finditer(r"<!-- section: (\S+) -->\n.*?<!-- end: \1 -->\n", text, re.S)}


def write_doc(path: Path, sections: dict[str, str], order: list[str]) -> None:
    old = read_sections(path.read_text()) if path.exists() else {}
    merged = {**old, **sections}
    names = order + [n for n in merged if n not in order]
    path.write_text(NOTICE + "\n".join(merged[n] for n in names if n in merged))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("build", nargs="?", default="build", help="CMake build tree (default: build)")
    ap.add_argument("--compare", action="store_true", help="run only compare_gmsh and replace its section")
    ap.add_argument("--no-compare", action="store_true", help="skip compare_gmsh (keep its old section)")
    ap.add_argument("--repetitions", type=int, default=3, help="repetitions of each benchmark (default 3)")
    ap.add_argument("--min-time", type=float, default=0.5,
                    help="--benchmark_min_time in seconds, for benchmarks without a fixed iteration count")
    ap.add_argument("--compare-timeout", type=float, default=900, help="stop compare_gmsh after this many seconds")
    ap.add_argument("--out", default=str(DOC), help=f"the Markdown file to write (default {DOC})")
    args = ap.parse_args()
    build = Path(args.build)
    build_abs = build if build.is_absolute() else (Path.cwd() / build).resolve()
    out = Path(args.out) if Path(args.out).is_absolute() else ROOT / args.out
    order = ["header", *BINARIES, "compare_gmsh"]
    sections: dict[str, str] = {}

    if args.compare:
        print("compare_gmsh ...", flush=True)
        sections["compare_gmsh"] = wrap("compare_gmsh", compare_section(build_abs / "bench" / "compare_gmsh",
                                                                         args.compare_timeout))
        if not out.exists():  # a file needs its header even when only the comparison is in it
            stamp = {"date": now(), "commit": commit(), "load_start": load_average(), "load_end": load_average(),
                     "duration": "(only `make compare` has run)", "repetitions": 0}
            sections["header"] = wrap("header", header(build, stamp))
        write_doc(out, sections, order)
        print(f"wrote {out.relative_to(ROOT) if out.is_relative_to(ROOT) else out}")
        return 0

    stamp = {"date": now(), "commit": commit(), "load_start": load_average(), "repetitions": args.repetitions}
    t0 = time.monotonic()
    for name in BINARIES:
        exe = build_abs / "bench" / name
        print(f"{name} ...", flush=True)
        data, seconds = run_benchmark(exe, args.repetitions, args.min_time)
        print(f"{name}: {seconds:.0f} s", flush=True)
        sections[name] = wrap(name, benchmark_section(name, data, seconds))
    if not args.no_compare:
        print("compare_gmsh ...", flush=True)
        sections["compare_gmsh"] = wrap("compare_gmsh", compare_section(build_abs / "bench" / "compare_gmsh",
                                                                         args.compare_timeout))
    total = time.monotonic() - t0
    stamp["load_end"] = load_average()
    stamp["duration"] = f"{total / 60:.1f} min for the runs below" + (
        "" if not args.no_compare else " (the comparison kept from an earlier run)")
    sections["header"] = wrap("header", header(build, stamp))
    write_doc(out, sections, order)
    print(f"wrote {out.relative_to(ROOT) if out.is_relative_to(ROOT) else out} in {total / 60:.1f} min")
    return 0


if __name__ == "__main__":
    sys.exit(main())
