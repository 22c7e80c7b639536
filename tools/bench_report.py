#!/usr/bin/env python3
"""Turns bench_detect's JSON into the Markdown tables of docs/performance.md.

    build/bench/bench_detect --benchmark_out=build/bench.json --benchmark_out_format=json
    python3 tools/bench_report.py build/bench.json

Prints, per image size, the median wall time of every detector and its ratio to the faster CPU thread
setting of OpenCV's AKAZE measured in the same run, then the per-stage times of the kazeslam backends
and whether they found the same number of keypoints.
A detector is its benchmark name without the image size ("opencl/schedule:bands" and "opencl" are two);
runs that reported an error (an OpenCL run without a platform, say) are listed with their message.
Anything else that is not a Google Benchmark result is refused, naming the file and the entry.
"""
import json
import math
import signal
import sys
from collections import defaultdict

STAGES = ["contrast", "smoothing", "conductivity", "diffusion", "hessian", "candidates", "selection"]
MS_PER_UNIT = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}
OPENCV_CPU_BASELINE = "opencv_akaze"  # with its thread count; not opencv_akaze_opencl, a UMat on some device
KAZESLAM_BACKENDS = {"reference", "cpu", "opencl"}  # the first word of their detector names


class ReportError(Exception):
    pass


def read_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except OSError as e:
        raise ReportError(f"cannot read: {e.strerror}") from e
    except UnicodeDecodeError as e:
        raise ReportError("not a text file") from e
    except json.JSONDecodeError as e:
        raise ReportError(f"not JSON: {e.msg} at line {e.lineno}, column {e.colno}") from e


def finite_positive(value, what):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
        raise ReportError(f"{what} is {value!r}, not a positive number")
    return float(value)


def parse_name(name):
    """("cpu 2T", "640x480") from "cpu/threads:2/640/480/real_time"."""
    tokens = [t for t in name.split("/") if t and t != "real_time"]
    size = [t for t in tokens if t.isdigit()]
    words = []
    for t in tokens:
        if t.isdigit():
            continue
        if t.startswith("threads:") and t[len("threads:"):].isdigit():
            words.append(t[len("threads:"):] + "T")
        else:
            words.append(t)
    if not words or len(size) != 2:
        raise ReportError(f"benchmark name {name!r} is not DETECTOR[/...]/WIDTH/HEIGHT")
    return " ".join(words), "x".join(size)


class Result:
    """One detector at one size: the median of its repetitions (or the median aggregate), or its error."""

    def __init__(self):
        self.rows = []
        self.median_row = None
        self.error = None

    def add(self, row):
        if row.get("error_occurred"):
            self.error = str(row.get("error_message", "error"))
        elif row.get("run_type") == "aggregate":
            self.median_row = row  # load() passes on the median aggregate only
        else:
            self.rows.append(row)

    def chosen(self):
        """The row whose numbers the tables show: the median aggregate, else the repetition with the median
        time (the lower middle one of an even count)."""
        if self.median_row is not None:
            return self.median_row
        ordered = sorted(self.rows, key=lambda r: r["real_time_ms"])
        return ordered[(len(ordered) - 1) // 2]


def load(path):
    data = read_json(path)
    if not isinstance(data, dict) or not isinstance(data.get("benchmarks"), list):
        raise ReportError('not a Google Benchmark JSON file: no "benchmarks" list')
    context = data.get("context") if isinstance(data.get("context"), dict) else {}
    results = defaultdict(lambda: defaultdict(Result))  # size -> detector -> Result
    for index, row in enumerate(data["benchmarks"]):
        where = f"benchmark {index}"
        if not isinstance(row, dict) or not isinstance(row.get("name"), str):
            raise ReportError(f"{where} is not an object with a name")
        if row.get("run_type") == "aggregate" and row.get("aggregate_name") != "median":
            continue  # means, deviations and coefficients of variation (NaN for a single repetition)
        where = f"benchmark {index} ({row['name']})"
        detector, size = parse_name(row.get("run_name", row["name"]))
        if not row.get("error_occurred"):
            unit = row.get("time_unit", "ns")
            if unit not in MS_PER_UNIT:
                raise ReportError(f"{where}: unknown time_unit {unit!r}")
            row["real_time_ms"] = finite_positive(row.get("real_time"), f"{where}: real_time") * MS_PER_UNIT[unit]
            for key in ["keypoints"] + [s + "_ms" for s in STAGES]:
                if key in row and not (isinstance(row[key], (int, float)) and math.isfinite(row[key]) and row[key] >= 0):
                    raise ReportError(f"{where}: {key} is {row[key]!r}, not a number >= 0")
        results[size][detector].add(row)
    return context, results


def print_size(size, detectors):
    measured = {d: r.chosen() for d, r in detectors.items() if r.error is None and (r.rows or r.median_row)}
    baseline = [row["real_time_ms"] for d, row in measured.items() if d.split(" ")[0] == OPENCV_CPU_BASELINE]
    best_opencv = min(baseline) if baseline else None
    print(f"### {size}\n")
    print("| detector | ms | keypoints | OpenCV AKAZE (faster setting) / this |")
    print("|---|---|---|---|")
    for detector, row in sorted(measured.items(), key=lambda kv: kv[1]["real_time_ms"]):
        ratio = f"{best_opencv / row['real_time_ms']:.1f}x" if best_opencv else "-"
        keypoints = str(int(row["keypoints"])) if "keypoints" in row else "-"
        print(f"| {detector} | {row['real_time_ms']:.2f} | {keypoints} | {ratio} |")
    for detector, r in sorted(detectors.items()):
        if r.error is not None:
            print(f"| {detector} | error: {r.error} | - | - |")
    staged = [(d, row) for d, row in measured.items() if any(s + "_ms" in row for s in STAGES)]
    if staged:
        print("\n| backend | " + " | ".join(STAGES) + " |")
        print("|---|" + "---|" * len(STAGES))
        for detector, row in staged:
            cells = [f"{row[s + '_ms']:.2f}" if s + "_ms" in row else "-" for s in STAGES]
            print(f"| {detector} | " + " | ".join(cells) + " |")
    print_keypoint_agreement(measured)
    print()


def print_keypoint_agreement(measured):
    """Whether this library's backends found the same keypoints: a device that computes differently shows
    here first (the tests compare the keypoints themselves)."""
    counts = {d: int(row["keypoints"]) for d, row in measured.items()
              if d.split(" ")[0] in KAZESLAM_BACKENDS and "keypoints" in row}
    if len(counts) < 2:
        return
    if len(set(counts.values())) == 1:
        print(f"\nKeypoints: the same {next(iter(counts.values()))} from every kazeslam backend.")
        return
    largest = max(counts.values())
    spread = (largest - min(counts.values())) / largest if largest else 0.0
    listed = ", ".join(f"{d} {n}" for d, n in sorted(counts.items()))
    print(f"\nKeypoints differ between kazeslam backends: {listed} (largest difference {spread:.1%}).")


def main():
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)  # `| head` ends the report quietly
    if len(sys.argv) != 2:
        sys.exit("usage: bench_report.py BENCH.json")
    path = sys.argv[1]
    try:
        context, results = load(path)
    except ReportError as e:
        sys.exit(f"bench_report.py: {path}: {e}")
    if not results:
        sys.exit(f"bench_report.py: {path}: no benchmark results")
    print(f"Machine: {context.get('num_cpus', '?')} CPUs at {context.get('mhz_per_cpu', '?')} MHz, "
          f"{context.get('date', '')}" + (f"; image {context['image']}" if "image" in context else "") + "\n")
    for size, detectors in results.items():
        print_size(size, detectors)


if __name__ == "__main__":
    main()
