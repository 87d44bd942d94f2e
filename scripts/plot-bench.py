#!/usr/bin/env python3
"""Plots the sweep benchmarks: ms/frame against mesh size, one line per
sweep and thread count, from Google Benchmark's JSON output.

    build/csmfrac_bench --benchmark_filter=Sweep \
        --benchmark_out=build/bench.json --benchmark_out_format=json
    python3 scripts/plot-bench.py build/bench.json docs/img/bench_sweeps.png

A frame is `--iterations` sweeps (default 20, the CPU-speed target's
count; the thesis scenes use 100). Needs python3-matplotlib (Debian);
`make bench` installs it.
"""
import argparse
import json
import re
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("json", help="Google Benchmark JSON (--benchmark_out_format=json)")
    ap.add_argument("png", help="image to write")
    ap.add_argument("--iterations", type=int, default=20, help="sweeps per frame (default 20)")
    args = ap.parse_args()
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        sys.exit(f"plot-bench: matplotlib is missing for {sys.executable}: run it with Debian's /usr/bin/python3 "
                 "after `bash scripts/install-deps.sh --plot` (make bench does both)")
    try:
        with open(args.json) as f:
            data = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f"plot-bench: {args.json}: {e}")

    # With --benchmark_repetitions the medians are plotted, else the single runs.
    runs = data.get("benchmarks", [])
    medians = [b for b in runs if b.get("run_type") == "aggregate" and b.get("aggregate_name") == "median"]
    chosen = medians if medians else [b for b in runs if b.get("run_type", "iteration") == "iteration"]
    series = {}  # label -> [(tets, ms/frame, ns/member)]
    for b in chosen:
        m = re.match(r"BM_Sweep(GaussSeidel|Jacobi|ColoredGaussSeidel)/(\d+)(?:/(\d+))?$",
                     b.get("run_name", b.get("name", "")))
        if not m:
            continue
        kind = {"GaussSeidel": "Gauss-Seidel", "Jacobi": "Jacobi", "ColoredGaussSeidel": "coloured Gauss-Seidel"}[m.group(1)]
        threads = int(m.group(3) or 1)
        members = b["members"]
        tets = {"0": 1944, "1": 10368, "2": 105456, "3": 998250}[m.group(2)]
        unit = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b.get("time_unit", "ns")]
        ms_sweep = b["real_time"] * unit
        label = f"{kind}, {threads} thread{'s' if threads > 1 else ''}"
        series.setdefault(label, []).append((tets, ms_sweep * args.iterations, ms_sweep * 1e6 / members))
    if not series:
        sys.exit(f"plot-bench: {args.json}: no BM_Sweep results (run csmfrac_bench --benchmark_filter=Sweep)")

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    for label, points in sorted(series.items()):
        points.sort()
        x = [p[0] for p in points]
        ax1.loglog(x, [p[1] for p in points], marker="o", label=label)
        ax2.semilogx(x, [p[2] for p in points], marker="o", label=label)
    ax1.set_xlabel("tets")
    ax1.set_ylabel(f"ms/frame ({args.iterations} sweeps)")
    ax1.set_title("Sweep time per frame")
    ax1.grid(True, which="both", alpha=0.3)
    ax1.legend()
    ax2.set_xlabel("tets")
    ax2.set_ylabel("ns per cluster member per sweep")
    ax2.set_title("Cost per member (flat = scales linearly)")
    ax2.set_ylim(bottom=0)
    ax2.grid(True, which="both", alpha=0.3)
    fig.suptitle(data.get("context", {}).get("date", ""), fontsize=8)
    fig.tight_layout()
    fig.savefig(args.png, dpi=100)
    print(f"plot-bench: wrote {args.png}")


if __name__ == "__main__":
    main()
