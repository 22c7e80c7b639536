#!/usr/bin/env python3
"""Turns bench_detect's JSON into the Markdown tables of docs/performance.md.

    build/bench/bench_detect --benchmark_out=build/bench.json --benchmark_out_format=json
    python3 tools/bench_report.py build/bench.json

Prints, per image size, the median wall time of every detector and its ratio to the faster OpenCV AKAZE
thread setting measured in the same run, then the per-stage times of the kazeslam backends.
"""
import json
import sys
from collections import defaultdict

STAGES = ["contrast", "smoothing", "conductivity", "diffusion", "hessian", "candidates", "selection"]


def load(path):
    with open(path, encoding="utf-8") as f:
        data = json.load(f)
    runs = defaultdict(list)
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        tokens = b.get("run_name", b["name"]).split("/")
        detector = tokens[0]
        size = [t for t in tokens[1:] if t.isdigit()]
        threads = [t.split(":")[1] for t in tokens if t.startswith("threads:")]
        if threads:
            detector = f"{detector} {threads[0]}T"
        runs["x".join(size)].append((detector, b))
    return data.get("context", {}), runs


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: bench_report.py BENCH.json")
    context, runs = load(sys.argv[1])
    print(f"Machine: {context.get('num_cpus', '?')} CPUs at {context.get('mhz_per_cpu', '?')} MHz, "
          f"{context.get('date', '')}\n")
    for size, entries in runs.items():
        by_name = {}
        for detector, b in entries:
            by_name[detector] = b  # the median aggregate wins when repetitions were run
        opencv = [b["real_time"] for d, b in by_name.items() if d.startswith("opencv_akaze")]
        best_opencv = min(opencv) if opencv else None
        print(f"### {size}\n")
        print("| detector | ms | keypoints | OpenCV AKAZE (faster setting) / this |")
        print("|---|---|---|---|")
        for detector, b in sorted(by_name.items(), key=lambda kv: kv[1]["real_time"]):
            ratio = f"{best_opencv / b['real_time']:.1f}x" if best_opencv else "-"
            print(f"| {detector} | {b['real_time']:.2f} | {int(b.get('keypoints', 0))} | {ratio} |")
        staged = [(d, b) for d, b in by_name.items() if "diffusion_ms" in b]
        if staged:
            print("\n| backend | " + " | ".join(STAGES) + " |")
            print("|---|" + "---|" * len(STAGES))
            for detector, b in staged:
                print(f"| {detector} | " + " | ".join(f"{b[s + '_ms']:.2f}" for s in STAGES) + " |")
        print()


if __name__ == "__main__":
    main()
