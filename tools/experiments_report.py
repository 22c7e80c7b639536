#!/usr/bin/env python3
"""Tables and figures of docs/results.md for tools/experiments.sh (Python standard library only).

    experiments_report.py report --out OUT --results docs/results.md
    experiments_report.py pick-frame STATS.csv          # the Fig. 3 frame of an AKAZE run
    experiments_report.py median-seed OUT SEQ EXPOSURE DETECTOR   # seed of the median run of a cell
    experiments_report.py shrink-png SRC.png DST.png    # copy, palette-quantised when over 300 KB

The numbers all come from the files that experiments.sh leaves under OUT (manifest.tsv, meta.txt, the
runs' JSON and statistics, the renders' logs); the verdicts are computed from them, not written by hand.
"""

import argparse
import csv
import itertools
import json
import math
import os
import re
import shutil
import statistics
import struct
import sys
import zlib

DETECTOR_NAMES = {"fast": "FAST", "orb": "ORB", "akaze": "AKAZE"}
STATS = [("rmse", "RMSE"), ("mean", "Mean"), ("median", "Median"), ("std", "Standard deviation"),
         ("min", "Min. error"), ("max", "Max. error")]
# The verdicts' rule: AKAZE is better or worse than another detector in a cell only when the two-sided
# Mann-Whitney U test of their ATE RMSEs over the RANSAC seeds gives p below ALPHA (exact up to
# ENUMERATE_LIMIT splits of the pooled runs: 252 for 5 seeds against 5).
ALPHA = 0.05
ENUMERATE_LIMIT = 200_000
PNG_LIMIT = 300_000


# ------------------------------------------------------------------ small PNG codec (figures)

def _png_chunks(data):
    pos = 8
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        yield data[pos + 4:pos + 8], data[pos + 8:pos + 8 + length]
        pos += 12 + length


def read_png_rgb(path):
    """8-bit grey, RGB or RGBA non-interlaced PNG -> (width, height, list of RGB rows as bytearrays)."""
    with open(path, "rb") as f:
        data = f.read()
    idat = []
    for kind, body in _png_chunks(data):
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
    channels = {0: 1, 2: 3, 4: 2, 6: 4}.get(colour)
    if depth != 8 or interlace or channels is None:
        raise ValueError(f"{path}: only 8-bit non-interlaced grey/RGB(A) PNGs are handled")
    raw = zlib.decompress(b"".join(idat))
    stride = width * channels
    rows, prev, pos = [], bytearray(stride), 0
    for _ in range(height):
        kind = raw[pos]
        line = bytearray(raw[pos + 1:pos + 1 + stride])
        pos += 1 + stride
        if kind == 1:
            for x in range(channels, stride):
                line[x] = (line[x] + line[x - channels]) & 255
        elif kind == 2:
            for x in range(stride):
                line[x] = (line[x] + prev[x]) & 255
        elif kind == 3:
            for x in range(stride):
                left = line[x - channels] if x >= channels else 0
                line[x] = (line[x] + ((left + prev[x]) >> 1)) & 255
        elif kind == 4:
            for x in range(stride):
                a = line[x - channels] if x >= channels else 0
                b = prev[x]
                c = prev[x - channels] if x >= channels else 0
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    if channels != 3:
        rgb_rows = []
        for line in rows:
            out = bytearray()
            for x in range(0, stride, channels):
                out.extend((line[x],) * 3 if channels < 3 else line[x:x + 3])
            rgb_rows.append(out)
        rows = rgb_rows
    return width, height, rows


def _chunk(kind, body):
    return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)


def write_palette_png(path, width, height, rows):
    """Palette PNG: 128 grey levels (the tracker's frames are grey) plus the 128 most frequent colours of
    the marks; other colours go to the nearest palette entry. About a third of OpenCV's RGB PNG size."""
    counts = {}
    for line in rows:
        for x in range(0, len(line), 3):
            key = bytes(line[x:x + 3])
            if not key[0] == key[1] == key[2]:
                counts[key] = counts.get(key, 0) + 1
    colours = sorted(counts, key=lambda k: -counts[k])[:128]
    palette = [bytes((g, g, g)) for g in range(0, 256, 2)] + colours
    index = {c: i for i, c in enumerate(palette)}

    def nearest(key):
        if key[0] == key[1] == key[2]:
            return min(127, (key[0] + 1) // 2)
        return min(range(len(palette)), key=lambda i: sum((p - q) ** 2 for p, q in zip(palette[i], key)))

    raw = bytearray()
    for line in rows:
        raw.append(0)
        for x in range(0, len(line), 3):
            key = bytes(line[x:x + 3])
            if key not in index:
                index[key] = nearest(key)
            raw.append(index[key])
    header = struct.pack(">IIBBBBB", width, height, 8, 3, 0, 0, 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", header) + _chunk(b"PLTE", b"".join(palette))
                + _chunk(b"IDAT", zlib.compress(bytes(raw), 9)) + _chunk(b"IEND", b""))


def shrink_png(src, dst):
    if os.path.getsize(src) <= PNG_LIMIT:
        shutil.copyfile(src, dst)
    else:
        write_palette_png(dst, *read_png_rgb(src))
    if os.path.getsize(dst) > PNG_LIMIT:
        print(f"warning: {dst} is {os.path.getsize(dst)} bytes, over {PNG_LIMIT}", file=sys.stderr)


# ------------------------------------------------------------------ per-frame statistics

def read_stats(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def rejected(row):
    """Matches that 1-point RANSAC rejected: matched, but neither low-innovation inlier nor rescued."""
    return int(row["matched"]) - int(row["low_innovation_inliers"]) - int(row["rescued"])


def pick_frame(path):
    """A tracked frame with detections drawn (detected), a few RANSAC rejections and the most inliers,
    past the first second so that the map is established; the first frame if nothing qualifies."""
    rows = read_stats(path)
    best, best_score = 0, None
    for row in rows:
        if row["detected"] != "1" or row["degraded"] != "0" or row["lost"] != "0":
            continue
        frame = int(row["frame"])
        inliers = int(row["low_innovation_inliers"]) + int(row["rescued"])
        score = (frame >= min(30, len(rows) // 2), min(rejected(row), 4), inliers)
        if best_score is None or score > best_score:
            best, best_score = frame, score
    return best


# ------------------------------------------------------------------ loading the experiment

def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def read_meta(out):
    meta = {}
    with open(os.path.join(out, "meta.txt")) as f:
        for line in f:
            key, _, value = line.rstrip("\n").partition("=")
            meta[key] = value
    return meta


def read_manifest(out):
    fields = ["kind", "seq", "exposure", "detector", "backend", "schedule", "realtime", "repeat", "seed",
              "status", "prefix", "load", "error"]
    runs = []
    with open(os.path.join(out, "manifest.tsv")) as f:
        for line in f:
            values = line.rstrip("\n").split("\t")
            values += [""] * (len(fields) - len(values))
            run = dict(zip(fields, values))
            run["run"] = load_json(run["prefix"] + ".json") if run["status"] == "ok" else None
            run["eval"] = load_json(run["prefix"] + ".eval.json")
            runs.append(run)
    return runs


def median_run(runs):
    """The run whose Sim(3) ATE RMSE is the median of the evaluated runs (the lower of the two middle ones
    when their number is even); None when no run was evaluated."""
    done = sorted((r for r in runs if r.get("eval") and r["eval"].get("sim3")),
                  key=lambda r: (r["eval"]["sim3"]["rmse"], int(r["seed"] or 0)))
    return done[(len(done) - 1) // 2] if done else None


def read_tum(path):
    poses = []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if not parts or parts[0].startswith("#"):
                continue
            poses.append((parts[0], [float(v) for v in parts[1:8]]))
    return poses


def render_info(directory):
    """Frames, duration, path length and rotation speed of a rendered sequence, and its render log."""
    info = {"dir": directory}
    stamps = set()
    with open(os.path.join(directory, "rgb.txt")) as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                stamps.add(line.split()[0])
    info["frames"] = len(stamps)
    gt = {s: v for s, v in read_tum(os.path.join(directory, "groundtruth.txt"))}
    at_frames = sorted((float(s), gt[s]) for s in stamps if s in gt)
    length, angle, peak = 0.0, 0.0, 0.0
    for (t0, a), (t1, b) in zip(at_frames, at_frames[1:]):
        length += math.dist(a[:3], b[:3])
        dot = abs(sum(x * y for x, y in zip(a[3:], b[3:])))
        step = math.degrees(2 * math.acos(min(1.0, dot)))
        angle += step
        if t1 > t0:
            peak = max(peak, step / (t1 - t0))
    duration = at_frames[-1][0] - at_frames[0][0] if len(at_frames) > 1 else 0.0
    info.update(duration=duration, length=length, rotation=angle,
                mean_rate=angle / duration if duration else 0.0, peak_rate=peak)
    log = ""
    path = os.path.join(directory, "render.out")
    if os.path.exists(path):
        with open(path) as f:
            log = f.read()
    m = re.search(r"([\d.]+) sub-frames per frame on average, longest blur ([\d.]+) px", log)
    info["subframes"], info["longest_blur"] = (float(m.group(1)), float(m.group(2))) if m else (1.0, 0.0)
    seconds = os.path.join(directory, "render.seconds")
    info["render_s"] = int(open(seconds).read()) if os.path.exists(seconds) else None
    return info


# ------------------------------------------------------------------ statistics over the seeds

def midranks(values):
    """Ranks 1..N of the values, ties sharing the mean of their ranks."""
    order = sorted(range(len(values)), key=lambda i: values[i])
    ranks = [0.0] * len(values)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and values[order[j + 1]] == values[order[i]]:
            j += 1
        for k in range(i, j + 1):
            ranks[order[k]] = (i + j) / 2.0 + 1.0
        i = j + 1
    return ranks


def mann_whitney(a, b):
    """Two-sided Mann-Whitney U test of the samples a and b (here: the RMSEs of two detectors' runs).

    Returns (lower, p): lower is the number of pairs (x from a, y from b) with x < y, a tie counting one
    half; p is the two-sided p-value. Under the null hypothesis (both samples from one distribution) every
    split of the n + m pooled values into a group of n and a group of m is equally likely: p is the share
    of the C(n + m, n) splits whose rank sum lies at least as far from its expectation as the observed one
    (exact, ties by midranks), counted by enumeration up to ENUMERATE_LIMIT splits and by the normal
    approximation with the tie correction beyond."""
    n, m = len(a), len(b)
    if not n or not m:
        return None, None
    lower = sum(1.0 if x < y else 0.5 if x == y else 0.0 for x in a for y in b)
    ranks = midranks(list(a) + list(b))
    total_n = n + m
    centre = n * (total_n + 1) / 2.0
    observed = abs(sum(ranks[:n]) - centre)
    splits = math.comb(total_n, n)
    if splits <= ENUMERATE_LIMIT:
        hits = sum(1 for chosen in itertools.combinations(ranks, n) if abs(sum(chosen) - centre) >= observed - 1e-9)
        return lower, hits / splits
    counts = {}
    for r in ranks:
        counts[r] = counts.get(r, 0) + 1
    tie_term = sum(t ** 3 - t for t in counts.values()) / (total_n * (total_n - 1))
    variance = n * m / 12.0 * (total_n + 1 - tie_term)
    if variance <= 0:
        return lower, 1.0
    return lower, min(1.0, math.erfc(observed / math.sqrt(variance) / math.sqrt(2.0)))


def u_distribution(n, m):
    """Number of orderings of n + m distinct values giving each U = 0 .. n*m (pairs with the first
    sample's value lower): f(n, m, u) = f(n - 1, m, u - m) + f(n, m - 1, u)."""
    table = {}
    for i in range(n + 1):
        for j in range(m + 1):
            if i == 0 or j == 0:
                table[i, j] = [1] + [0] * (i * j)
                continue
            counts = [0] * (i * j + 1)
            for u, c in enumerate(table[i - 1, j]):
                counts[u + j] += c
            for u, c in enumerate(table[i, j - 1]):
                counts[u] += c
            table[i, j] = counts
    return table[n, m]


def critical_pairs(n, m):
    """The largest k for which 'lower in at most k (or at least n*m - k) of the n*m pairs' has a two-sided
    exact p below ALPHA, without ties; -1 when no outcome can reach it. Also the smallest possible p."""
    counts = u_distribution(n, m)
    total = sum(counts)
    k, cumulative = -1, 0
    for u in range(n * m // 2 + 1):
        cumulative += counts[u]
        if 2 * cumulative / total < ALPHA:
            k = u
        else:
            break
    return k, min(1.0, 2 * counts[0] / total)


def median(values):
    return statistics.median(values) if values else None


def spread_cell(values, digits=4):
    """'median [min-max]' of a list of RMSEs."""
    if not values:
        return "-"
    return f"{median(values):.{digits}f} [{min(values):.{digits}f}-{max(values):.{digits}f}]"


def p_text(p):
    return "p < 0.001" if p < 0.001 else f"p = {p:.3f}"


def rel_pct(akaze, other):
    """AKAZE's median relative to the other's, in percent of the other's (negative: AKAZE's is lower)."""
    return (akaze - other) / other * 100.0 if other else 0.0


def signed_pct(value):
    text = f"{value:+.0f}%"
    return "0%" if text in ("+0%", "-0%") else text


def join_words(items, empty="none"):
    items = list(items)
    if not items:
        return empty
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


# ------------------------------------------------------------------ formatting
def timing_variant(seq_name):
    """The frame format and initialisation surplus ("" for none) of a timing run's sequence field:
    fr1_room.FORMAT, with .surplusN when the run initialises features up to 25 + N."""
    parts = seq_name.split(".", 2)
    frame_format = parts[1] if len(parts) > 1 else "png"
    variant = parts[2] if len(parts) > 2 else ""
    return frame_format, variant[len("surplus"):] if variant.startswith("surplus") else ""


def ms_label(exposure):
    return f"{float(exposure) * 1000:g} ms"


def metres(value):
    return "-" if value is None else f"{value:.4f}"


def frames_cell(run):
    r = run["run"]
    text = f"{r['tracked_frames']} / {r['degraded_frames']} / {r['lost_frames']}"
    return f"**{text} (LOST)**" if r["lost_frames"] else text


def rmse(run, alignment):
    ev = run and run.get("eval")
    return ev[alignment]["rmse"] if ev and ev.get(alignment) else None


def rpe_cell(run):
    rpe = run.get("eval") and run["eval"].get("rpe")
    if not rpe:
        return "-"
    return f"{rpe['translation']['rmse']:.3f} / {rpe['rotation_deg']['rmse']:.1f}"


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


# ------------------------------------------------------------------ the report

class ReportError(Exception):
    """Inputs the report cannot be made from; main() prints it as one line."""


class Report:
    def __init__(self, out, results):
        self.out = out
        self.results = results
        self.meta = read_meta(out)
        self.runs = read_manifest(out)
        if not any(r["kind"] == "accuracy" for r in self.runs):
            # What a run stopped before its first tracking leaves; writing it would replace the results.
            raise ReportError(f"{os.path.join(out, 'manifest.tsv')} lists no accuracy run: {results} left as it is")
        for key in ("exposures", "sequences"):
            if key not in self.meta:
                raise ReportError(f"{os.path.join(out, 'meta.txt')} has no '{key}' line")
        self.exposures = self.meta["exposures"].split()
        self.sequences = self.meta["sequences"].split()
        self.seeds = self.meta.get("seeds", "1").split()
        self.figdir = os.path.join(os.path.dirname(results), "figures")
        self.renders = {}
        for seq in self.sequences:
            for e in self.exposures:
                path = self.meta.get(f"render_{seq}_{e}")
                if path and os.path.exists(os.path.join(path, "rgb.txt")):
                    self.renders[(seq, e)] = render_info(path)
        self.lines = []

    def cell(self, seq, exposure, detector):
        """The accuracy runs of one (sequence, exposure, detector) cell, one per seed, in seed order."""
        return [run for run in self.runs if run["kind"] == "accuracy" and
                (run["seq"], run["exposure"], run["detector"]) == (seq, exposure, detector)]

    @staticmethod
    def rmses(runs, alignment):
        return [v for v in (rmse(r, alignment) for r in runs) if v is not None]

    def compare(self, akaze_runs, other_runs, alignment="sim3"):
        """The stated rule: AKAZE better / worse than the other only when the two-sided exact Mann-Whitney
        U test of their RMSEs over the seeds gives p < ALPHA, the side being that of the lower median."""
        a, o = self.rmses(akaze_runs, alignment), self.rmses(other_runs, alignment)
        if not a or not o:
            return None
        lower, p = mann_whitney(a, o)
        ma, mo = median(a), median(o)
        if p < ALPHA and ma < mo:
            verdict = "better"
        elif p < ALPHA and ma > mo:
            verdict = "worse"
        else:
            verdict = "none"
        return {"verdict": verdict, "p": p, "lower": lower, "pairs": len(a) * len(o), "akaze": a, "other": o,
                "rel": rel_pct(ma, mo)}

    @staticmethod
    def verdict_word(c, name):
        if c["verdict"] == "better":
            return f"**AKAZE better than {name}**"
        if c["verdict"] == "worse":
            return f"**AKAZE worse than {name}**"
        return "no significant difference"

    @staticmethod
    def verdict_cell(c):
        if not c:
            return "-"
        word = {"better": "**better**", "worse": "**worse**", "none": "n.s."}[c["verdict"]]
        return f"{word} {signed_pct(c['rel'])}, {p_text(c['p'])}"

    def comparisons(self, alignment="sim3"):
        """[(seq, exposure, other, comparison)] over the rendered cells."""
        out = []
        for seq in self.sequences:
            for e in self.exposures:
                for other in ("fast", "orb"):
                    out.append((seq, e, other, self.compare(self.cell(seq, e, "akaze"), self.cell(seq, e, other),
                                                            alignment)))
        return out

    def emit(self, *text):
        self.lines.extend(text)

    def rel(self, path):
        return os.path.relpath(path, self.meta["root"])

    def figure(self, name):
        path = os.path.join(self.figdir, name)
        return os.path.relpath(path, os.path.dirname(self.results)) if os.path.exists(path) else None

    # ---------------------------------------------------------------- sections
    def header(self):
        m = self.meta
        full = self.meta["max_frames"] == "0"
        self.emit(
            "# Results: AKAZE, FAST and ORB features in EKF MonoSLAM (the paper's section 3)",
            "",
            "Generated by `tools/experiments.sh` (tables by `tools/experiments_report.py`); do not edit by hand, run the "
            "script again. It reproduces the experiments of Sengupta & Elanattil (`../shared/paper/`, section 3): "
            "Table 1 (fr1_room, FAST vs AKAZE), Table 2 (fr1_360, ORB vs AKAZE), Figs. 1-2 (trajectories with "
            "FAST and AKAZE) and Fig. 3 (a frame's detections, matches and RANSAC rejections), with all three "
            "detectors in every table, plus the combined-runtime table of each detector.",
            "",
            "The real fr1_room and fr1_360 images are not on these machines, so the sequences are **rendered** "
            "(`kazeslam render`, docs/renderer.md): a textured room seen along the real ground-truth "
            "trajectories at the real frame stamps, with motion blur over the exposure time and noise "
            "(sigma 2 grey levels), with exact ground truth. Rendered images are not the real ones (no "
            "rolling shutter, no auto-exposure, unlit photographs on the walls), so the absolute errors are not "
            "comparable to the paper's; the comparison of the detectors on the same images, and how it moves "
            "with the exposure (the blur), is what these runs can show. The 37 real fr1_xyz frames are the "
            "real-image check.",
            "",
            "## What was run",
            "",
            f"- Command: `{m['invocation']}`, from {m['date_start']} to {m['date_end']} "
            f"({int(m['seconds']) / 60:.1f} min wall time).",
            f"- Frames: {'all frames of each sequence' if full else 'the first ' + m['max_frames'] + ' frames of each sequence'}; "
            f"exposures {', '.join(ms_label(e) for e in self.exposures)}.",
        )
        if not full:
            self.emit("  This is a shortened run, sized to the shared machine's time; the script's defaults "
                      "(`--max-frames 0`, exposures 0, 20, 40 ms) run the full sequences and are for a later, longer run.")
        self.emit(
            f"- Seeds: every accuracy run (each sequence, exposure and detector, and the 37 real frames) was made "
            f"{len(self.seeds)} times, with `kazeslam run --seed S` for S = {', '.join(self.seeds)} (the seed of "
            f"1-point RANSAC's hypotheses; the images are the same), and the verdicts compare the {len(self.seeds)} "
            f"runs of one detector with those of another, not single runs.",
            f"- Machine: `nproc` {m['nproc']}, {m['cpu']}; {m['os']}, {m['kernel']}; build `{m['build']}` "
            f"({m['build_type'] or 'unknown build type'}). Load average (1, 5, 15 min) {m['load_start']} at the start "
            f"and {m['load_end']} at the end.",
            f"- Program: `{m['binary']}`, a copy of `{m['binary_source']}` taken at the start (so that a rebuild of the "
            "shared build tree during the run cannot change it half-way).",
            "- **The machine is a shared 2-core VM**: other engineers' builds and runs shared it, so every timing "
            "here is indicative only (the accuracy numbers are not affected: a run is deterministic for a given seed).",
            f"- Generated data: `{m['out']}/` (renders, trajectories, per-frame statistics, eval JSON, logs); "
            "only this page and the PNGs in `docs/figures/` are in the repository.",
            "",
        )
        rows = []
        for seq in self.sequences:
            for e in self.exposures:
                info = self.renders.get((seq, e))
                if not info:
                    rows.append([seq, ms_label(e), "not rendered", "", "", "", "", ""])
                    continue
                rows.append([seq, ms_label(e), info["frames"], f"{info['duration']:.1f}", f"{info['length']:.2f}",
                             f"{info['mean_rate']:.0f} / {info['peak_rate']:.0f}",
                             f"{info['subframes']:.1f} / {info['longest_blur']:.0f} px",
                             "reused" if info["render_s"] is None else f"{info['render_s']} s"])
        self.emit("Rendered sequences (640x480, fr1 camera with its distortion, 30 Hz real stamps):", "",
                  table(["sequence", "exposure", "frames", "duration [s]", "path [m]", "rotation mean / peak [deg/s]",
                         "sub-frames mean / longest blur", "render time (when made)"], rows), "")
        with open(os.path.join(self.out, "commands.txt")) as f:
            commands = f.read().strip()
        self.emit("<details><summary>Every command the script ran (paths relative to the repository)</summary>", "",
                  "```sh", commands, "```", "", "</details>", "")

    def alignment_note(self):
        self.emit(
            "## SE(3) and Sim(3) alignment",
            "",
            "The ATE is computed as TUM's `evaluate_ate.py` does (`kazeslam eval`: stamps associated within "
            "0.02 s, closed-form alignment, translational error of every pose; `../shared/docs/reference.md` "
            "section 3). A monocular camera cannot observe the scale of the world: the filter's length unit is "
            "set by its inverse-depth prior (the first features are about one unit away, docs/slam.md), so the "
            "estimate is in an arbitrary unit. After **SE(3)** alignment (rotation and translation only, Horn) "
            "the error therefore mixes the trajectory's shape error with the mismatch between that unit and a "
            "metre, and it mostly measures how far the first features happened to be. **Sim(3)** alignment "
            "(Umeyama, with scale; `evo_ape -as`) also fits the scale, and what remains is the error of the "
            "trajectory's shape: that is the meaningful number for a monocular system, and the verdicts below "
            "use it. Both are reported, as the protocol asks; the paper does not say which it used.",
            "",
        )

    def verdicts(self):
        seeds = self.seeds
        n = len(seeds)
        k, min_p = critical_pairs(n, n)
        comps = self.comparisons("sim3")
        tests = [c for c in comps if c[3]]
        self.emit("## Does AKAZE beat FAST and ORB?", "")
        # How much the seed alone moves one cell.
        factors = []
        for seq in self.sequences:
            for e in self.exposures:
                for det in ("fast", "orb", "akaze"):
                    v = self.rmses(self.cell(seq, e, det), "sim3")
                    if len(v) > 1 and min(v) > 0:
                        factors.append((max(v) / min(v), seq, e, det, v))
        spread = ""
        if factors:
            widest = max(factors)
            spread = (f" Yet the seed alone moves a detector's Sim(3) ATE RMSE within one cell (max / min over "
                      f"the seeds) by a factor of {median([f[0] for f in factors]):.1f} in the median of the "
                      f"{len(factors)} cells, and by up to {widest[0]:.1f} ({DETECTOR_NAMES[widest[3]]} on "
                      f"{widest[1]} at {ms_label(widest[2])}: {spread_cell(widest[4])} m): one run per cell "
                      f"cannot rank the detectors.")
        rule = (f"**Method.** Every (sequence, exposure, detector) cell was tracked {n} times, with `kazeslam run "
                f"--seed S` for S = {', '.join(seeds)} (the seed of 1-point RANSAC's hypotheses); the images, the "
                f"detector and every other setting are the same.{spread} Each cell is therefore given as the "
                f"median Sim(3) RMSE over its seeds and the range [min-max]; a run that lost track keeps its place "
                f"in its cell, with its large error (losing track is an outcome of the detector too).")
        self.emit(rule, "")
        rule = (f"**The rule.** AKAZE is called "
                f"**better** (or **worse**) than FAST or ORB in a cell only when a two-sided Mann-Whitney U test "
                f"of its {n} RMSEs against the other detector's {n} gives p < {ALPHA:g}, the side being that of "
                f"the lower median; otherwise the cell reads **no significant difference** (n.s.). The runs are "
                f"not paired by seed: seed S draws different hypotheses from different detectors' features, so "
                f"two detectors' runs are two independent samples. The p-value is exact: if the detector made "
                f"no difference, each of the C({2 * n}, {n}) = {math.comb(2 * n, n)} ways to split the "
                f"{2 * n} RMSEs into two groups of {n} would be equally likely, and p is the share of the splits "
                f"at least as lopsided as the observed one.")
        if k >= 0:
            rule += (f" A reader can check it by hand: p < {ALPHA:g} exactly when AKAZE's RMSE is the lower in at "
                     f"most {k} or at least {n * n - k} of the {n * n} (AKAZE run, other run) pairs; the smallest "
                     f"possible p is {min_p:.3f}.")
        else:
            rule += (f" With {n} runs per cell the smallest possible p is {min_p:.3f}, so **no difference can be "
                     f"significant**: more seeds are needed.")
        self.emit(rule, "")
        rule = ""
        if tests:
            rule += (f"With {len(tests)} such tests (AKAZE vs FAST and vs ORB in {len(tests) // 2} cells), about "
                     f"{ALPHA * len(tests):.1f} would come out significant by chance alone if the detector made no "
                     f"difference at all, so one significant cell on its own is weak evidence; a consistent "
                     f"pattern is what counts.")
        rule += (" " if rule else "") + ("Percentages are AKAZE's median relative to the other's median (negative: AKAZE's error is "
                 "lower; the paper reports 24% lower than FAST on fr1_room and 5% lower than ORB on fr1_360).")
        self.emit(rule, "")
        if not tests:
            self.emit("No cell has results for both detectors: nothing to compare.", "")
            return

        def where(items):
            return join_words(f"{DETECTOR_NAMES[o]} on {s} at {ms_label(e)}" for s, e, o, _ in items)

        better = [c for c in tests if c[3]["verdict"] == "better"]
        worse = [c for c in tests if c[3]["verdict"] == "worse"]
        none = len(tests) - len(better) - len(worse)
        if not better and not worse:
            answer = (f"**Answer: no.** In none of the {len(tests)} comparisons is AKAZE's Sim(3) error significantly "
                      f"different from FAST's or ORB's: the gaps between the detectors' medians are within the "
                      f"spread that the RANSAC seed alone produces.")
        elif not better:
            answer = (f"**Answer: no.** AKAZE is significantly better in none of the {len(tests)} comparisons; it is "
                      f"significantly worse in {len(worse)} (against {where(worse)}), and not significantly "
                      f"different in the other {none}.")
        elif not worse:
            answer = (f"**Answer: only in part.** AKAZE is significantly better in {len(better)} of the {len(tests)} "
                      f"comparisons (against {where(better)}), never significantly worse, and not significantly "
                      f"different in the other {none}.")
        else:
            answer = (f"**Answer: mixed.** AKAZE is significantly better in {len(better)} of the {len(tests)} comparisons "
                      f"(against {where(better)}), significantly worse in {len(worse)} (against {where(worse)}), "
                      f"and not significantly different in the other {none}.")
        if better or worse:
            answer += (f" That is {len(better) + len(worse)} significant results of {len(tests)}, where chance alone "
                       f"would give about {ALPHA * len(tests):.1f}.")
        # The paper's two claims, cell by cell.
        claims = []
        for seq, other, paper in (("fr1_room", "fast", "lower than FAST's on fr1_room (by 24% there)"),
                                  ("fr1_360", "orb", "lower than ORB's on fr1_360 (by 5% there)")):
            mine = [(e, c) for s, e, o, c in tests if s == seq and o == other]
            if not mine:
                continue
            wins = [ms_label(e) for e, c in mine if c["verdict"] == "better"]
            text = f"the paper's finding that AKAZE's error is {paper} is significant here "
            if len(wins) == len(mine):
                text += "at every exposure"
            elif wins:
                text += f"only at {join_words(wins)}"
            else:
                text += "at no exposure"
            text += " (" + "; ".join(f"{ms_label(e)}: {'better' if c['verdict'] == 'better' else 'worse' if c['verdict'] == 'worse' else 'n.s.'} {signed_pct(c['rel'])}" for e, c in mine) + ")"
            claims.append(text)
        if claims:
            answer += " In particular, " + "; ".join(claims) + "."
        self.emit(answer, "")

        for seq in self.sequences:
            for other in ("fast", "orb"):
                self.emit(self.verdict_line(seq, other))
        self.emit("")
        self.emit(self.exposure_paragraph(tests), "")
        se3 = [c for c in self.comparisons("se3") if c[3]]
        if se3:
            b = [c for c in se3 if c[3]["verdict"] == "better"]
            w = [c for c in se3 if c[3]["verdict"] == "worse"]
            self.emit(f"After SE(3) alignment, which mostly measures the arbitrary unit of the map (see above), "
                      f"the same rule finds AKAZE better in {len(b)}" + (f" ({where(b)})" if b else "") +
                      f", worse in {len(w)}" + (f" ({where(w)})" if w else "") +
                      f" and not significantly different in {len(se3) - len(b) - len(w)} of the {len(se3)} "
                      f"comparisons (last two columns of the summary).", "")
        self.emit(self.ranking_line(), "")

        rows = []
        for seq in self.sequences:
            for e in self.exposures:
                row = [seq, ms_label(e)]
                for det in ("fast", "orb", "akaze"):
                    runs = self.cell(seq, e, det)
                    values = self.rmses(runs, "sim3")
                    lost = sum(1 for r in runs if r["run"] and r["run"]["lost_frames"])
                    text = spread_cell(values) if values else ("failed" if runs else "-")
                    if len(values) < len(runs):
                        text += f" ({len(runs) - len(values)} failed)"
                    row.append(text + (f" ({lost} lost track)" if lost else ""))
                for alignment in ("sim3", "se3"):
                    for other in ("fast", "orb"):
                        row.append(self.verdict_cell(self.compare(self.cell(seq, e, "akaze"), self.cell(seq, e, other),
                                                                  alignment)))
                rows.append(row)
        self.emit(f"Summary: Sim(3) ATE RMSE [m] over the {n} seeds, median [min-max], and the rule's verdict for "
                  f"AKAZE against FAST and ORB with AKAZE's median relative to the other's and the test's p, "
                  f"after Sim(3) and (last two columns) after SE(3) alignment:", "",
                  table(["sequence", "exposure", "FAST", "ORB", "AKAZE", "AKAZE vs FAST", "AKAZE vs ORB",
                         "SE(3): AKAZE vs FAST", "SE(3): AKAZE vs ORB"], rows), "")
        rows = []
        for seq in self.sequences:
            for e in self.exposures:
                for det in ("fast", "orb", "akaze"):
                    runs = self.cell(seq, e, det)
                    by_seed = {r["seed"]: r for r in runs}
                    row = [seq, ms_label(e), DETECTOR_NAMES[det]]
                    for s in seeds:
                        r = by_seed.get(s)
                        v = rmse(r, "sim3")
                        row.append("-" if v is None else metres(v) + (" (L)" if r["run"]["lost_frames"] else ""))
                    values = self.rmses(runs, "sim3")
                    row.append(metres(median(values)) if values else "-")
                    row.append(f"{max(values) / min(values):.1f}" if values and min(values) > 0 else "-")
                    rows.append(row)
        self.emit(f"Sim(3) ATE RMSE [m] of every run, by seed ((L): the run lost track; max / min: how much the "
                  f"seed alone moves the cell):", "",
                  table(["sequence", "exposure", "detector"] + [f"seed {s}" for s in seeds] + ["median", "max / min"],
                        rows), "")

    def exposure_paragraph(self, tests):
        """How the verdicts move with the exposure (the blur): a table of the verdicts and the medians' gaps
        per exposure, and where the significant results lie."""
        columns = [(s, o) for s in self.sequences for o in ("fast", "orb")]
        rows, net, wins_at, losses_at, quiet, highers = [], {}, [], [], [], []
        for e in self.exposures:
            mine = {(s, o): c for s, x, o, c in tests if x == e}
            b = sum(c["verdict"] == "better" for c in mine.values())
            w = sum(c["verdict"] == "worse" for c in mine.values())
            higher = sum(c["rel"] > 0 for c in mine.values())
            highers.append((e, higher, len(mine)))
            net[e] = b - w
            if b:
                wins_at.append(ms_label(e))
            if w:
                losses_at.append(ms_label(e))
            if mine and not b and not w:
                quiet.append(ms_label(e))
            rows.append([ms_label(e), b, w, len(mine) - b - w, f"{higher} of {len(mine)}"] +
                        [signed_pct(mine[k]["rel"]) if k in mine else "-" for k in columns])
        n_wins = sum(c["verdict"] == "better" for *_, c in tests)
        n_losses = sum(c["verdict"] == "worse" for *_, c in tests)

        def placed(count, what, at):
            if not count:
                return f"AKAZE has no significant {what} at any exposure"
            return f"AKAZE's {count} significant {what}{'es' if count > 1 and what == 'loss' else 's' if count > 1 else ''} " \
                   f"{'are' if count > 1 else 'is'} at {join_words(at)}"

        text = f"**With the exposure.** {placed(n_wins, 'win', wins_at)}; {placed(n_losses, 'loss', losses_at)}"
        text += (f"; at {join_words(quiet)} no difference is significant." if quiet else ".")
        if len(self.exposures) >= 2:
            first, last = self.exposures[0], self.exposures[-1]
            if net[last] > net[first]:
                text += (f" Counted as significant wins minus losses, AKAZE fares better against FAST and ORB at "
                         f"{ms_label(last)} than without blur ({net[first]:+d} at {ms_label(first)}, "
                         f"{net[last]:+d} at {ms_label(last)}).")
            elif net[last] < net[first]:
                text += (f" Counted as significant wins minus losses, AKAZE fares worse against FAST and ORB at "
                         f"{ms_label(last)} than at {ms_label(first)} ({net[first]:+d}, then {net[last]:+d}): "
                         f"the data do not show AKAZE gaining on the others as the blur grows.")
            else:
                text += (f" Counted as significant wins minus losses, AKAZE does as well against FAST and ORB at "
                         f"{ms_label(last)} as at {ms_label(first)} ({net[first]:+d}): no trend with the blur.")
        header = ["exposure", "AKAZE better", "AKAZE worse", "n.s.", "AKAZE's median the higher"] + \
                 [f"AKAZE vs {DETECTOR_NAMES[o]}, {s}" for s, o in columns]
        text += (" Significant or not, AKAZE's median is the higher one in " +
                 join_words(f"{h} of {t} comparisons at {ms_label(e)}" for e, h, t in highers) + ".")
        text += (" The table counts the verdicts per exposure and gives AKAZE's median relative to the other's in "
                 "each comparison.")
        return text + "\n\n" + table(header, rows)

    def ranking_line(self):
        """Which detector has the lowest median Sim(3) error in how many (sequence, exposure) cells."""
        best, cells = {d: [] for d in ("fast", "orb", "akaze")}, 0
        for seq in self.sequences:
            for e in self.exposures:
                values = {d: median(self.rmses(self.cell(seq, e, d), "sim3")) for d in best}
                if None in values.values():
                    continue
                cells += 1
                winner = min(values, key=values.get)
                best[winner].append(f"{seq} {ms_label(e)}")
        if not cells:
            return "No complete (sequence, exposure) cell to rank."
        parts = [f"{DETECTOR_NAMES[d]} in {len(v)}" + (f" ({', '.join(v)})" if v else "") for d, v in best.items()]
        return (f"Lowest median Sim(3) error of the three, over the {cells} rendered (sequence, exposure) cells: "
                + "; ".join(parts) + ". A lowest median alone is not a significant difference.")

    def verdict_line(self, seq, other):
        name = DETECTOR_NAMES[other]
        parts, found, lost_notes = [], [], []
        for e in self.exposures:
            a_runs, o_runs = self.cell(seq, e, "akaze"), self.cell(seq, e, other)
            c = self.compare(a_runs, o_runs)
            if not c:
                parts.append(f"{ms_label(e)}: no result")
                continue
            found.append(c)
            parts.append(f"{ms_label(e)}: {self.verdict_word(c, name)} (AKAZE {spread_cell(c['akaze'])} vs "
                         f"{spread_cell(c['other'])} m, {signed_pct(c['rel'])}, AKAZE lower in "
                         f"{c['lower']:g} of {c['pairs']} pairs, {p_text(c['p'])})")
            for runs, label in ((a_runs, "AKAZE"), (o_runs, name)):
                lost = sum(1 for r in runs if r["run"] and r["run"]["lost_frames"])
                if lost:
                    lost_notes.append(f"{lost} of {label}'s runs at {ms_label(e)} lost track")
        b = sum(c["verdict"] == "better" for c in found)
        w = sum(c["verdict"] == "worse" for c in found)
        if not found:
            overall = "no comparison possible"
        elif not b and not w:
            overall = "no significant difference at any exposure"
        else:
            overall = (f"AKAZE better at {b}, worse at {w}, no significant difference at {len(found) - b - w} of "
                       f"{len(found)} exposures")
        lost = f". Note: {'; '.join(lost_notes)}" if lost_notes else ""
        return f"- {seq}, AKAZE vs {name}: {overall}. " + "; ".join(parts) + lost

    def stats_table(self, title, runs_by_det, names):
        """The paper's rows for each detector's median run, then the RMSE over the seeds."""
        shown = [median_run(runs) for runs in runs_by_det]
        n = len(self.seeds)
        header = [title] + [f"{nm} SE(3)" for nm in names] + [f"{nm} Sim(3)" for nm in names]
        rows = []
        for key, label in STATS:
            row = [label + " [m]"]
            for alignment in ("se3", "sim3"):
                for run in shown:
                    row.append(metres(run["eval"][alignment][key]) if run else "-")
            rows.append(row)
        rows.append([f"**RMSE over the {n} seeds: median [min-max] [m]**"] +
                    [spread_cell(self.rmses(runs, alignment)) for alignment in ("se3", "sim3") for runs in runs_by_det])
        rows.append(["Seed of the run shown"] + [r["seed"] if r else "-" for r in shown] * 2)
        rows.append(["Scale (metres per estimate unit), run shown"] + ["1"] * len(shown) +
                    [f"{r['eval']['sim3']['scale']:.3f}" if r else "-" for r in shown])
        rows.append(["Poses associated, run shown"] + [str(r["eval"]["pairs"]) if r else "-" for r in shown] * 2)
        rows.append(["Frames tracked / degraded / lost, run shown"] +
                    [frames_cell(r) if r and r["run"] else "-" for r in shown] * 2)
        lost = []
        for runs in runs_by_det:
            bad = sum(1 for r in runs if r["run"] and r["run"]["lost_frames"])
            failed = sum(1 for r in runs if not r["run"] or not r.get("eval"))
            lost.append(f"{bad} of {len(runs)}" + (f" ({failed} failed)" if failed else ""))
        rows.append([f"Runs that lost track, of all {n} seeds"] + lost * 2)
        return table(header, rows)

    def accuracy_table(self, number, seq, order, paper):
        names = [DETECTOR_NAMES[d] for d in order]
        n = len(self.seeds)
        self.emit(f"## Table {number}: {seq} ({' vs '.join(names[:2])}, also {names[2]})", "")
        self.emit(paper, "")
        self.emit(f"Each detector has {n} runs per exposure (seeds {', '.join(self.seeds)}). The paper's rows "
                  f"(RMSE to max. error) are those of **the detector's median run**: of its {n} runs, the one "
                  f"whose Sim(3) RMSE is the median{'' if n % 2 else ' (the lower of the two middle ones)'} (its "
                  f"seed is given); the SE(3) columns show that same run "
                  f"after SE(3) alignment. The bold row gives the RMSE of all {n} runs, median [min-max], SE(3) in "
                  f"the SE(3) columns and Sim(3) in the Sim(3) columns: that row, not one run, is what compares "
                  f"the detectors (see the verdicts above).", "")
        for e in self.exposures:
            self.emit(self.stats_table(f"{seq}, {ms_label(e)}", [self.cell(seq, e, d) for d in order], names), "")
        self.emit("Tracked: measured with at least 3 RANSAC inliers; degraded: predicted but not tracked (the first "
                  "frame, which has no features yet, is always one); lost: after more than 10 untracked frames "
                  "in a row the map is dropped and restarted (docs/slam.md), so a run with lost frames has "
                  "several maps in several units and its Sim(3) error (one scale for all) is large by "
                  "construction.", "")

    def tracking_table(self):
        rows = []
        for seq in self.sequences:
            for e in self.exposures:
                for det in ("fast", "orb", "akaze"):
                    for run in self.cell(seq, e, det):
                        if not run["run"]:
                            rows.append([seq, ms_label(e), DETECTOR_NAMES[det], run["seed"],
                                         f"failed: {run['error']}"] + [""] * 6)
                            continue
                        r = run["run"]
                        rows.append([seq, ms_label(e), DETECTOR_NAMES[det], run["seed"], r["frames"], frames_cell(run),
                                     r["detected_frames"], f"{r['fps']:.1f}", metres(rmse(run, "se3")),
                                     metres(rmse(run, "sim3")), rpe_cell(run)])
        self.emit("## Tracking per run", "",
                  "Frames tracked / degraded / lost for every run (a run that loses track shows **LOST**), frames "
                  "on which the detector ran (it runs only when the map needs features), the speed of the "
                  "accuracy run (pipelined, not a timing run), its ATE and its RPE. The RPE (`kazeslam eval "
                  "--rpe-sim3-scale`, TUM's `evaluate_rpe.py` over 1 s pairs, the estimate's motion scaled by its "
                  "Sim(3) scale) gives the drift per second, rotation included, which the ATE hides.", "")
        lost = [r for r in self.runs if r["kind"] == "accuracy" and r["run"] and r["run"]["lost_frames"]]
        failed = [r for r in self.runs if r["kind"] == "accuracy" and not r["run"]]
        total = sum(1 for r in self.runs if r["kind"] == "accuracy")
        self.emit(f"Of the {total} accuracy runs (the 37 real frames included), {len(lost)} lost track and "
                  f"{len(failed)} failed.", "")
        self.emit(f"<details><summary>All {len(rows)} rendered-sequence runs</summary>", "",
                  table(["sequence", "exposure", "detector", "seed", "frames", "tracked / degraded / lost",
                         "detected", "frames/s", "ATE SE(3) [m]", "ATE Sim(3) [m]",
                         "RPE over 1 s: translation [m] / rotation [deg]"], rows), "", "</details>", "")

    def real_frames(self):
        order = ("fast", "orb", "akaze")
        cells = [self.cell("fr1_xyz_real37", "real", d) for d in order]
        names = [DETECTOR_NAMES[d] for d in order]
        self.emit("## The 37 real frames (fr1_xyz)", "",
                  "The first 37 real frames of fr1_xyz (`../shared/data/tum/rgbd_dataset_freiburg1_xyz_first37`, "
                  "fr1 calibration from the folder's name; the camera moves 0.39 m in 1.2 s), each detector run "
                  f"with the same {len(self.seeds)} seeds; as in Tables 1-2, the paper's rows are those of the "
                  "median run and the bold row is over all seeds:", "")
        self.emit(self.stats_table("fr1_xyz, 37 real frames", cells, names), "")
        rows = []
        for det, runs in zip(order, cells):
            by_seed = {r["seed"]: r for r in runs}
            rows.append([DETECTOR_NAMES[det]] + [metres(rmse(by_seed.get(s), "sim3")) for s in self.seeds])
        self.emit("Sim(3) ATE RMSE [m] by seed:", "",
                  table(["detector"] + [f"seed {s}" for s in self.seeds], rows), "")
        parts = []
        for other, runs in (("fast", cells[0]), ("orb", cells[1])):
            c = self.compare(cells[2], runs)
            if c:
                parts.append(f"against {DETECTOR_NAMES[other]}: {self.verdict_word(c, DETECTOR_NAMES[other])} "
                             f"(AKAZE {spread_cell(c['akaze'])} vs {spread_cell(c['other'])} m, "
                             f"{signed_pct(c['rel'])}, {p_text(c['p'])})")
        if parts:
            self.emit("By the rule above, AKAZE " + "; ".join(parts) + ". 37 frames (1.2 s) are far too few to "
                      "rank the detectors on real images in any case: these differences are millimetres.", "")

    def figures(self):
        e = self.meta["figure_exposure"]
        n = len(self.seeds)
        self.emit("## Figures 1-3", "")
        for number, det in ((1, "fast"), (2, "akaze")):
            fig = self.figure(f"fr1_room_{det}_trajectory.png")
            runs = self.cell("fr1_room", e, det)
            seed = self.meta.get(f"fig_{det}_seed", "")
            run = next((r for r in runs if r["seed"] == seed), None)
            if fig and run and run.get("eval"):
                self.emit(f"**Fig. {number}.** Localisation using {DETECTOR_NAMES[det]} on fr1_room ({ms_label(e)} "
                          f"exposure), the detector's median run of its {n} seeds (seed {seed}, the run of Table 1): "
                          f"top view of the ground truth (grey) and the Sim(3)-aligned estimate coloured by its "
                          f"error, and the error over time (`kazeslam eval --plot`). Sim(3) RMSE "
                          f"{metres(run['eval']['sim3']['rmse'])} m (over the seeds "
                          f"{spread_cell(self.rmses(runs, 'sim3'))} m).", "", f"![Fig. {number}]({fig})", "")
            else:
                self.emit(f"Fig. {number}: not produced (the {DETECTOR_NAMES[det]} runs or their evaluation failed).", "")
        self.overlay_figure("fr1_room_akaze_overlay.png", "fig3", "fr1_room", e, "fig_akaze_seed",
                            f"Frame {{frame}} of AKAZE's median run on fr1_room ({ms_label(e)} exposure, seed {{seed}}, "
                            "the run of Fig. 2)")
        self.overlay_figure("real37_akaze_overlay.png", "fig3_real", "fr1_xyz_real37", "real", "fig_akaze_real_seed",
                            "Frame {frame} of the 37 real fr1_xyz images, AKAZE's median run (seed {seed}, the run of "
                            "the real-frame table)")

    def overlay_figure(self, png, key, seq, exposure, seed_key, title):
        """A Fig. 3 panel: the overlay of one frame of AKAZE's median run of a cell, with that frame's counts
        from the run's statistics, checked against the overlay run's own."""
        fig = self.figure(png)
        frame = self.meta.get(f"{key}_frame", "")
        seed = self.meta.get(seed_key, "")
        run = next((r for r in self.cell(seq, exposure, "akaze") if r["seed"] == seed), None)
        if not (fig and frame and run):
            self.emit(f"Fig. 3 ({seq}): not produced (the AKAZE overlay run failed).", "")
            return
        row = next((r for r in read_stats(run["prefix"] + ".stats.csv") if r["frame"] == frame), None)
        counts = ""
        own_path = os.path.join(self.out, f"{key}.stats.csv")
        own = read_stats(own_path) if os.path.exists(own_path) else []
        keys = ("detections", "predicted", "searched", "matched", "low_innovation_inliers", "rescued")
        same = bool(own and row) and all(own[-1][k] == row[k] for k in keys)
        if row:
            counts = (f" In this frame {row['detections']} AKAZE detections, {row['predicted']} features "
                      f"predicted, {row['matched']} matched, of which {row['low_innovation_inliers']} "
                      f"low-innovation inliers and {row['rescued']} rescued, and {rejected(row)} rejected by "
                      f"1-point RANSAC" + (" (the overlay run's statistics of this frame are those of the "
                                           "table's run)." if same else "; WARNING: the overlay run's statistics "
                                           "of this frame differ from the table's run."))
        self.emit(f"**Fig. 3.** {title.format(frame=frame, seed=seed)}; `kazeslam run --seed {seed} --max-frames "
                  f"{int(frame) + 1} --viz DIR --viz-frames {frame}`. "
                  f"Green rings: the features detected by AKAZE; ellipses: the 95% search regions of the "
                  f"predicted features, red: matched and accepted by 1-point RANSAC (low-innovation inliers), "
                  f"orange: matched and accepted by the rescue step (high-innovation inliers; the paper draws "
                  f"both as matched), pink: rejected by 1-point RANSAC, blue: not found in the "
                  f"region.{counts} The frame was chosen from the run's statistics (a tracked frame with "
                  f"detections and some RANSAC rejections); the PNG is stored as a 256-colour palette image.",
                  "", f"![Fig. 3]({fig})", "")

    # ---------------------------------------------------------------- combined runtime
    def timing(self):
        m = self.meta
        runs = [r for r in self.runs if r["kind"] == "timing"]
        surpluses = sorted({timing_variant(r["seq"])[1] for r in runs} - {""})
        surplus_text = "".join(
            f" AKAZE on cpu runs once more with `--init-surplus {n}`: each initialisation adds features up to "
            f"{25 + int(n)} measured instead of the reference's 25, so that a detection lasts for several frames "
            f"(docs/slam.md measures what that does to the error; the trajectory differs from the other AKAZE "
            f"runs)." for n in surpluses)
        self.emit("## Combined runtime", "",
                  f"The first {m['timing_frames']} frames (`--max-frames {m['timing_frames']}`) of the fr1_room "
                  f"render at {ms_label(m['timing_exposure'])} exposure (640x480), RANSAC seed 1, per detector: offline with `--pipeline off` (read, detect and filter one "
                  f"after another on one thread, AKAZE's parallel loops on both cores) and `--pipeline on` (a reader thread, "
                  f"and detection of frame k as a task beside the filter on frame k, which the tracker's thread joins when "
                  f"its filter is done: docs/design.md), {m['timing_repeats']} runs each, "
                  f"interleaved, the run with the median frame rate shown; then one `--realtime` pipelined run "
                  f"(frames delivered at their stamps, dropped when the tracker is behind). The runs are one at a "
                  f"time, after an untimed warm-up run (page cache, OpenCL kernel cache). AKAZE uses every core "
                  f"(`--threads 0`). **Shared 2-core VM: indicative timings only**; the 1-minute load average at "
                  f"the start of each shown run is given. Every detector reads the frames from a PGM copy of the "
                  f"render (the same pixels), AKAZE on cpu also from the PNG frames: decoding a 640x480 PNG takes "
                  f"about 3 ms here, as long as the filter, which the reader thread must find beside the rest."
                  + surplus_text, "")
        ocl = load_json(os.path.join(self.out, "timing", "opencl_detect.json"))
        if ocl:
            self.emit(f"OpenCL device: {ocl.get('backend_description', ocl.get('backend', '?'))}.", "")
        else:
            err = os.path.join(self.out, "timing", "opencl_detect.err")
            msg = open(err).read().strip().splitlines()[-1:] if os.path.exists(err) else []
            self.emit(f"OpenCL device: none ({msg[0] if msg else 'no output'}).", "")
        self.emit("Stages are mean milliseconds per frame over all frames: read (load and decode), detect (over "
                  "all frames, 0 on frames not detected; per detected frame in brackets), predict (EKF "
                  "prediction), match (predicted measurements, gates and patch search), RANSAC (hypotheses), "
                  "update (low-innovation update, rescue and high-innovation update), map management; filter is "
                  "the whole filter step (map management to update), detect wait the time the filter waited "
                  "for detection. End to end is wall time per frame (1000 / frames per second); in real time "
                  "it is paced by the sequence's 30 Hz. Latency is from a frame's arrival to its pose: in real time "
                  "the arrival is the frame's stamp, offline it is the start of its read, so offline pipelined "
                  "latency includes the wait in the read-ahead queue (4 frames in flight) and only the real-time "
                  "latency is the one a live camera would see.", "")
        configs = []
        for r in runs:
            key = (r["detector"], r["backend"], r["seq"])
            if key not in configs:
                configs.append(key)
        summary = []
        for det, backend, seq_name in configs:
            mine = [r for r in runs if (r["detector"], r["backend"], r["seq"]) == (det, backend, seq_name)]
            frame_format, surplus = timing_variant(seq_name)
            title = f"{DETECTOR_NAMES[det]}" + (f" ({backend})" if det == "akaze" else "") + f", {frame_format.upper()} frames"
            if surplus:
                title += f", `--init-surplus {surplus}`"
            self.emit(f"### {title}", "")
            failed = [r for r in mine if r["status"] != "ok"]
            if failed and not any(r["status"] == "ok" for r in mine):
                self.emit(table(["schedule", "result"], [["all", f"error: `{failed[0]['error']}`"]]), "")
                summary.append([title, f"error: `{failed[0]['error']}`", "", "", "", ""])
                continue
            chosen = {}
            for schedule in ("off", "on"):
                ok = sorted((r for r in mine if r["schedule"] == schedule and r["realtime"] == "0" and r["run"]),
                            key=lambda r: r["run"]["fps"])
                if ok:
                    chosen[schedule] = (ok[len(ok) // 2], [r["run"]["fps"] for r in ok])
            realtime = next((r for r in mine if r["realtime"] == "1"), None)
            columns = [("sequential", chosen.get("off")), ("pipelined", chosen.get("on")),
                       ("pipelined, real time", (realtime, None) if realtime and realtime["run"] else None)]
            header = ["ms per frame"] + [c[0] for c in columns]
            rows = []

            def cell(col, fn):
                if not col:
                    return "-"
                try:
                    return fn(col[0]["run"])
                except (KeyError, TypeError):
                    return "-"

            def stage(name):
                return lambda r: f"{r['stage_ms'][name]:.2f}"

            def detect(r):
                per = r["stage_ms"]["detect"] * r["frames"] / r["detected_frames"] if r["detected_frames"] else 0
                return f"{r['stage_ms']['detect']:.2f} ({per:.1f})"

            for label, fn in (("read", stage("read")), ("detect", detect), ("predict", stage("prediction")),
                              ("match", stage("matching")), ("RANSAC", stage("ransac")), ("update", stage("update")),
                              ("map management", stage("map_management")), ("filter (all of the above but read, detect)", stage("filter")),
                              ("detect wait", stage("detect_wait"))):
                rows.append([label] + [cell(c, fn) for _, c in columns])
            rows.append(["**end to end** (wall / frame)"] +
                        [cell(c, lambda r: f"**{1000.0 * r['wall_s'] / r['frames']:.2f}**") for _, c in columns])
            rows.append(["frames per second"] + [cell(c, lambda r: f"{r['fps']:.1f}") for _, c in columns])
            rows.append(["fps of the repeats"] + [", ".join(f"{v:.1f}" for v in c[1]) if c and c[1] else "-"
                                                  for _, c in columns])
            rows.append(["latency median / max [ms]"] +
                        [cell(c, lambda r: f"{r['latency_ms']['median']:.1f} / {r['latency_ms']['max']:.1f}") for _, c in columns])
            rows.append(["frames processed / detected / dropped"] +
                        [cell(c, lambda r: f"{r['frames']} / {r['detected_frames']} / {r['dropped_frames']}") for _, c in columns])
            rows.append(["tracked / degraded / lost"] + [cell(c, lambda r: f"{r['tracked_frames']} / {r['degraded_frames']} / {r['lost_frames']}")
                                                         for _, c in columns])
            rows.append(["load average at start"] + [c[0]["load"] if c else "-" for _, c in columns])
            errors = [r for r in mine if r["status"] != "ok"]
            self.emit(table(header, rows), "")
            if errors:
                self.emit("Failed runs: " + "; ".join(f"{r['schedule']} repeat {r['repeat']}: `{r['error']}`" for r in errors), "")
            seq = chosen.get("off", (None,))[0]
            pipe = chosen.get("on", (None,))[0]
            speedup = (f"{pipe['run']['fps'] / seq['run']['fps']:.2f}x" if seq and pipe else "-")
            rt = realtime["run"] if realtime and realtime["run"] else None
            summary.append([title,
                            f"{seq['run']['fps']:.1f}" if seq else "-",
                            f"{pipe['run']['fps']:.1f}" if pipe else "-",
                            speedup,
                            f"{rt['latency_ms']['median']:.1f} / {rt['latency_ms']['max']:.1f}" if rt else
                            (f"error: `{realtime['error']}`" if realtime else "-"),
                            f"{rt['dropped_frames']} of {rt['frames'] + rt['dropped_frames']}" if rt else "-"])
        self.emit("### Summary", "",
                  table(["detector", "sequential fps", "pipelined fps", "speedup pipelined / sequential",
                         "real time: latency median / max [ms]", "real time: dropped frames"], summary), "")
        loads = []
        for r in runs:
            try:
                loads.append(float(r["load"]))
            except ValueError:
                pass
        try:
            cores = int(m["nproc"])
        except (KeyError, ValueError):
            cores = 0
        if loads and cores:
            # A run of this experiment keeps up to all cores busy itself; one more runnable task than cores
            # means other work.
            limit = cores + 1
            busy = sum(v > limit for v in loads)
            if busy:
                self.emit(f"The 1-minute load average was above {limit} (the machine's {cores} cores plus one) at the "
                          f"start of {busy} of "
                          f"the {len(loads)} timing runs (highest {max(loads):.2f}), a sign that other work shared "
                          f"the machine then: those timings, and the pipelined speedups above all (the pipeline "
                          f"needs the second core), are lower than an idle machine would give.", "")
            else:
                self.emit(f"The 1-minute load average stayed at or below {limit} (the machine's {cores} cores plus "
                          f"one; a run of this experiment itself keeps up to {cores} busy) at the start of all "
                          f"{len(loads)} timing runs (highest {max(loads):.2f}).", "")

    def write(self):
        self.header()
        self.alignment_note()
        self.verdicts()
        self.accuracy_table(1, "fr1_room", ("fast", "akaze", "orb"),
                            "The paper's Table 1 (real fr1_room, EXP A FAST vs EXP B AKAZE): RMSE 0.3207 vs 0.2435 m, "
                            "mean 0.2789 vs 0.2070, median 0.2328 vs 0.1553, std 0.1583 vs 0.1283, min 0.0928 vs "
                            "0.0865, max 0.6195 vs 0.5620 m; alignment not stated.")
        self.accuracy_table(2, "fr1_360", ("orb", "akaze", "fast"),
                            "The paper's Table 2 (real fr1_360, EXP C ORB vs EXP D AKAZE): RMSE 1.2134 vs 1.1501 m, "
                            "mean 1.0733 vs 1.0239, median 1.1605 vs 1.1091, std 0.5660 vs 0.5238, min 0.1719 vs "
                            "0.1034, max 2.3067 vs 2.0850 m; alignment not stated.")
        self.tracking_table()
        self.real_frames()
        self.figures()
        self.timing()
        os.makedirs(os.path.dirname(self.results), exist_ok=True)
        with open(self.results, "w") as f:
            f.write("\n".join(self.lines).rstrip() + "\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    rep = sub.add_parser("report")
    rep.add_argument("--out", required=True)
    rep.add_argument("--results", required=True)
    pick = sub.add_parser("pick-frame")
    pick.add_argument("stats")
    med = sub.add_parser("median-seed")
    for name in ("out", "seq", "exposure", "detector"):
        med.add_argument(name)
    shrink = sub.add_parser("shrink-png")
    shrink.add_argument("src")
    shrink.add_argument("dst")
    args = parser.parse_args()
    try:
        if args.command == "report":
            Report(args.out, args.results).write()
        elif args.command == "pick-frame":
            print(pick_frame(args.stats))
        elif args.command == "median-seed":
            run = median_run([r for r in read_manifest(args.out) if r["kind"] == "accuracy" and
                              (r["seq"], r["exposure"], r["detector"]) == (args.seq, args.exposure, args.detector)])
            print(run["seed"] if run else "")
        else:
            shrink_png(args.src, args.dst)
    except ReportError as e:
        sys.exit(f"experiments_report.py {args.command}: {e}")
    except OSError as e:
        sys.exit(f"experiments_report.py {args.command}: {e.filename}: {e.strerror}")
    except (KeyError, ValueError) as e:
        # A manifest, stats file or JSON of another shape than experiments.sh writes.
        sys.exit(f"experiments_report.py {args.command}: unexpected input ({type(e).__name__}: {e})")


if __name__ == "__main__":
    main()
