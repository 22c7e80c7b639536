#!/usr/bin/env python3
"""Tables and figures of docs/results.md for tools/experiments.sh (Python standard library only).

    experiments_report.py report --out OUT --results docs/results.md
    experiments_report.py pick-frame STATS.csv          # the Fig. 3 frame of an AKAZE run
    experiments_report.py shrink-png SRC.png DST.png    # copy, palette-quantised when over 300 KB

The numbers all come from the files that experiments.sh leaves under OUT (manifest.tsv, meta.txt, the
runs' JSON and statistics, the renders' logs); the verdicts are computed from them, not written by hand.
"""

import argparse
import csv
import json
import math
import os
import re
import shutil
import struct
import sys
import zlib

DETECTOR_NAMES = {"fast": "FAST", "orb": "ORB", "akaze": "AKAZE"}
STATS = [("rmse", "RMSE"), ("mean", "Mean"), ("median", "Median"), ("std", "Standard deviation"),
         ("min", "Min. error"), ("max", "Max. error")]
# A difference of ATE RMSE smaller than this (relative) is not called a win: each cell is one run on one
# rendered scene, and docs/slam.md found such differences within what one run's randomness moves.
TIE_PERCENT = 10.0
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
    fields = ["kind", "seq", "exposure", "detector", "backend", "schedule", "realtime", "repeat", "status",
              "prefix", "load", "error"]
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


# ------------------------------------------------------------------ formatting

def ms_label(exposure):
    return f"{float(exposure) * 1000:g} ms"


def metres(value):
    return "-" if value is None else f"{value:.4f}"


def pct_lower(other, akaze):
    """How much lower AKAZE's error is than the other detector's, in percent of the other's (the paper's
    "20-25 % decrease"); negative when AKAZE's is higher."""
    return (other - akaze) / other * 100.0 if other else 0.0


def signed_pct(value):
    text = f"{value:+.0f}%"
    return "0%" if text in ("+0%", "-0%") else text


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

class Report:
    def __init__(self, out, results):
        self.out = out
        self.results = results
        self.meta = read_meta(out)
        self.runs = read_manifest(out)
        self.exposures = self.meta["exposures"].split()
        self.sequences = self.meta["sequences"].split()
        self.figdir = os.path.join(os.path.dirname(results), "figures")
        self.renders = {}
        for seq in self.sequences:
            for e in self.exposures:
                path = self.meta.get(f"render_{seq}_{e}")
                if path and os.path.exists(os.path.join(path, "rgb.txt")):
                    self.renders[(seq, e)] = render_info(path)
        self.lines = []

    def acc(self, seq, exposure, detector):
        for run in self.runs:
            if run["kind"] == "accuracy" and (run["seq"], run["exposure"], run["detector"]) == (seq, exposure, detector):
                return run
        return None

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
            f"- Machine: `nproc` {m['nproc']}, {m['cpu']}; {m['os']}, {m['kernel']}; build `{m['build']}` "
            f"({m['build_type'] or 'unknown build type'}). Load average (1, 5, 15 min) {m['load_start']} at the start "
            f"and {m['load_end']} at the end.",
            f"- Program: `{m['binary']}`, a copy of `{m['binary_source']}` taken at the start (so that a rebuild of the "
            "shared build tree during the run cannot change it half-way).",
            "- **The machine is a shared 2-core VM**: other engineers' builds and runs shared it, so every timing "
            "here is indicative only (the accuracy numbers are not affected: the runs are deterministic).",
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
                         "sub-frames mean / longest blur", "render time"], rows), "")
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
        self.emit("## Does AKAZE beat FAST and ORB?", "")
        self.emit(f"Percentages are how much lower AKAZE's ATE RMSE (Sim(3)) is than the other detector's, "
                  f"relative to the other's (the paper's measure: 24% lower than FAST on fr1_room, 5% lower than "
                  f"ORB on fr1_360). Each cell is one deterministic run on one rendered scene; differences under "
                  f"{TIE_PERCENT:g}% are called a tie, since docs/slam.md saw such differences move with "
                  f"small changes of a run.", "")
        for seq in self.sequences:
            for other in ("fast", "orb"):
                self.emit(self.verdict_line(seq, other))
        self.emit("")
        rows = []
        for seq in self.sequences:
            for e in self.exposures:
                row = [seq, ms_label(e)]
                values = {}
                for det in ("fast", "orb", "akaze"):
                    run = self.acc(seq, e, det)
                    v = rmse(run, "sim3")
                    values[det] = v
                    if v is None:
                        row.append("failed" if run else "-")
                    else:
                        lost = run["run"]["lost_frames"]
                        row.append(metres(v) + (f" (lost {lost})" if lost else ""))
                se3 = {det: rmse(self.acc(seq, e, det), "se3") for det in ("fast", "orb", "akaze")}
                for vals in (values, se3):
                    for other in ("fast", "orb"):
                        if vals[other] is not None and vals["akaze"] is not None:
                            row.append(signed_pct(pct_lower(vals[other], vals['akaze'])))
                        else:
                            row.append("-")
                rows.append(row)
        self.emit(self.ranking_line(), "")
        spread = self.spread_line()
        if spread:
            self.emit(spread, "")
        self.emit("Summary, ATE RMSE after Sim(3) alignment [m], and AKAZE's error relative to the others' after "
                  "Sim(3) and after SE(3) alignment (a positive percentage: AKAZE's error is lower):", "",
                  table(["sequence", "exposure", "FAST", "ORB", "AKAZE", "AKAZE vs FAST", "AKAZE vs ORB",
                         "SE(3): AKAZE vs FAST", "SE(3): AKAZE vs ORB"], rows), "")

    def ranking_line(self):
        """Which detector has the lowest Sim(3) error in how many (sequence, exposure) cells: when the
        winner changes from cell to cell, the differences are of the size of what changes between runs."""
        best, cells = {d: [] for d in ("fast", "orb", "akaze")}, 0
        for seq in self.sequences:
            for e in self.exposures:
                values = {d: rmse(self.acc(seq, e, d), "sim3") for d in best}
                if None in values.values():
                    continue
                cells += 1
                winner = min(values, key=values.get)
                best[winner].append(f"{seq} {ms_label(e)}")
        if not cells:
            return "No complete (sequence, exposure) cell to rank."
        parts = [f"{DETECTOR_NAMES[d]} in {len(v)}" + (f" ({', '.join(v)})" if v else "") for d, v in best.items()]
        return (f"Lowest Sim(3) error of the three, over the {cells} rendered (sequence, exposure) cells: "
                + "; ".join(parts) + ".")

    def spread_line(self):
        """Whether each detector's own error grows with the blur. A series that goes down and up again is
        run-to-run variation (which features happened to be initialised), not the detector, and it sets
        the size of the differences one cell can resolve."""
        series, rough = 0, []
        for seq in self.sequences:
            for det in ("fast", "orb", "akaze"):
                values = [rmse(self.acc(seq, e, det), "sim3") for e in self.exposures]
                if None in values or len(values) < 3 or min(values) <= 0:
                    continue
                series += 1
                steps = [b - a for a, b in zip(values, values[1:])]
                if not (all(x > 0 for x in steps) or all(x < 0 for x in steps)):
                    rough.append((max(values) / min(values), seq, det, values))
        if not series:
            return ""
        text = (f"Each detector's own Sim(3) error against the exposure: {series - len(rough)} of {series} "
                f"(sequence, detector) series change monotonically")
        if rough:
            ratio, seq, det, values = max(rough)
            text += (f", {len(rough)} go down and up (the widest: {DETECTOR_NAMES[det]} on {seq}, "
                     f"{' -> '.join(metres(v) for v in values)} m, a factor {ratio:.1f}). A detector's error "
                     f"that does not simply grow with the blur moves by run-to-run variation (which features "
                     f"happened to be initialised where), and by as much as the gaps between detectors in a "
                     f"cell, so the counts above say more than any single percentage")
        return text + "."

    def verdict_line(self, seq, other):
        name = DETECTOR_NAMES[other]
        parts, values, lost_notes = [], [], []
        for e in self.exposures:
            a, o = self.acc(seq, e, "akaze"), self.acc(seq, e, other)
            ra, ro = rmse(a, "sim3"), rmse(o, "sim3")
            if ra is None or ro is None:
                parts.append(f"no result at {ms_label(e)}")
                continue
            p = pct_lower(ro, ra)
            values.append(p)
            if abs(p) < TIE_PERCENT:
                word = f"tie at {signed_pct(p)}"
            elif p > 0:
                word = f"AKAZE better by {p:.0f}%"
            else:
                word = f"{name} better: AKAZE's error {(ra - ro) / ro * 100:.0f}% higher"
            parts.append(f"{ms_label(e)}: {word} ({metres(ra)} vs {metres(ro)} m)")
            for run, label in ((a, "AKAZE"), (o, name)):
                if run["run"]["lost_frames"]:
                    lost_notes.append(f"{label} lost track in {run['run']['lost_frames']} frames at {ms_label(e)}")
        wins = sum(p >= TIE_PERCENT for p in values)
        losses = sum(p <= -TIE_PERCENT for p in values)
        if not values:
            overall = "no comparison possible"
        elif wins == len(values):
            overall = f"**AKAZE beats {name}** at every exposure"
        elif losses == len(values):
            overall = f"**AKAZE does not beat {name}**: {name} is better at every exposure"
        elif wins and not losses:
            overall = f"**AKAZE beats {name} at {wins} of {len(values)} exposures** and ties at the others"
        elif losses and not wins:
            overall = f"**AKAZE does not beat {name}**: {name} is better at {losses} of {len(values)} exposures, tie at the others"
        elif not wins and not losses:
            overall = f"**AKAZE and {name} tie** (within {TIE_PERCENT:g}%) at every exposure"
        else:
            overall = f"**mixed**: AKAZE is better at {wins} and {name} at {losses} of {len(values)} exposures"
        trend = ""
        if len(values) >= 2:
            steps = [b - a for a, b in zip(values, values[1:])]
            if all(s > 0 for s in steps):
                trend = "; AKAZE's advantage grows with the exposure"
            elif all(s < 0 for s in steps):
                trend = "; AKAZE's advantage shrinks with the exposure"
            else:
                trend = "; no monotonic trend with the exposure"
            trend += f" ({' -> '.join(signed_pct(v) for v in values)})"
        lost = f". Note: {'; '.join(lost_notes)}" if lost_notes else ""
        return f"- {seq}, AKAZE vs {name}: {overall}{trend}. " + "; ".join(parts) + lost

    def accuracy_table(self, number, seq, order, paper):
        names = [DETECTOR_NAMES[d] for d in order]
        self.emit(f"## Table {number}: {seq} ({' vs '.join(names[:2])}, also {names[2]})", "")
        self.emit(paper, "")
        for e in self.exposures:
            runs = [self.acc(seq, e, d) for d in order]
            header = [f"{seq}, {ms_label(e)}"] + [f"{n} SE(3)" for n in names] + [f"{n} Sim(3)" for n in names]
            rows = []
            for key, label in STATS:
                row = [label + " [m]"]
                for alignment in ("se3", "sim3"):
                    for run in runs:
                        ev = run and run.get("eval")
                        row.append(metres(ev[alignment][key]) if ev else "-")
                rows.append(row)
            rows.append(["Scale (metres per estimate unit)"] + ["1"] * len(runs) +
                        [f"{r['eval']['sim3']['scale']:.3f}" if r and r.get("eval") else "-" for r in runs])
            rows.append(["Poses associated"] + [str(r["eval"]["pairs"]) if r and r.get("eval") else "-" for r in runs] * 2)
            rows.append(["Frames tracked / degraded / lost"] +
                        [frames_cell(r) if r and r["run"] else f"failed: {r['error']}" if r else "-" for r in runs] * 2)
            self.emit(table(header, rows), "")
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
                    run = self.acc(seq, e, det)
                    if not run:
                        continue
                    if not run["run"]:
                        rows.append([seq, ms_label(e), DETECTOR_NAMES[det], f"failed: {run['error']}"] + [""] * 6)
                        continue
                    r = run["run"]
                    rows.append([seq, ms_label(e), DETECTOR_NAMES[det], r["frames"], frames_cell(run),
                                 r["detected_frames"], f"{r['fps']:.1f}",
                                 metres(r["ate_se3_rmse"]), metres(r["ate_sim3_rmse"]), rpe_cell(run)])
        self.emit("## Tracking per run", "",
                  "Frames tracked / degraded / lost for every run (a run that loses track shows **LOST**), frames "
                  "on which the detector ran (it runs only when the map needs features), and the speed of the "
                  "accuracy run (pipelined, not a timing run):", "",
                  table(["sequence", "exposure", "detector", "frames", "tracked / degraded / lost", "detected",
                         "frames/s", "ATE SE(3) [m]", "ATE Sim(3) [m]", "RPE over 1 s: translation [m] / rotation [deg]"],
                        rows), "",
                  "The RPE (`kazeslam eval --rpe-sim3-scale`, TUM's `evaluate_rpe.py` over 1 s pairs, the estimate's "
                  "motion scaled by its Sim(3) scale) gives the drift per second, rotation included, which the ATE "
                  "hides.", "")

    def real_frames(self):
        order = ("fast", "orb", "akaze")
        runs = [self.acc("fr1_xyz_real37", "real", d) for d in order]
        names = [DETECTOR_NAMES[d] for d in order]
        self.emit("## The 37 real frames (fr1_xyz)", "",
                  "The first 37 real frames of fr1_xyz (`../shared/data/tum/rgbd_dataset_freiburg1_xyz_first37`, "
                  "fr1 calibration from the folder's name; the camera moves 0.39 m in 1.2 s):", "")
        header = ["fr1_xyz, 37 real frames"] + [f"{n} SE(3)" for n in names] + [f"{n} Sim(3)" for n in names]
        rows = []
        for key, label in STATS:
            row = [label + " [m]"]
            for alignment in ("se3", "sim3"):
                for run in runs:
                    ev = run and run.get("eval")
                    row.append(metres(ev[alignment][key]) if ev else "-")
            rows.append(row)
        rows.append(["Scale (metres per estimate unit)"] + ["1"] * 3 + [f"{r['eval']['sim3']['scale']:.3f}" if r and r.get("eval") else "-" for r in runs])
        rows.append(["Frames tracked / degraded / lost"] +
                    [frames_cell(r) if r and r["run"] else f"failed: {r['error']}" if r else "-" for r in runs] * 2)
        self.emit(table(header, rows), "")
        values = [rmse(r, "sim3") for r in runs]
        if None not in values:
            fast, orb, akaze = values
            self.emit(f"Sim(3) RMSE: AKAZE {metres(akaze)} m against FAST {metres(fast)} m ({signed_pct(pct_lower(fast, akaze))}) "
                      f"and ORB {metres(orb)} m ({signed_pct(pct_lower(orb, akaze))}). 37 frames (1.2 s) are far too few to "
                      "rank the detectors: these differences are a few millimetres.", "")

    def figures(self):
        e = self.meta["figure_exposure"]
        self.emit("## Figures 1-3", "")
        for number, det in ((1, "fast"), (2, "akaze")):
            fig = self.figure(f"fr1_room_{det}_trajectory.png")
            run = self.acc("fr1_room", e, det)
            if fig:
                ev = run["eval"]
                self.emit(f"**Fig. {number}.** Localisation using {DETECTOR_NAMES[det]} on fr1_room ({ms_label(e)} "
                          f"exposure): top view of the ground truth (grey) and the Sim(3)-aligned estimate coloured "
                          f"by its error, and the error over time (`kazeslam eval --plot`). Sim(3) RMSE "
                          f"{metres(ev['sim3']['rmse'])} m.", "", f"![Fig. {number}]({fig})", "")
            else:
                self.emit(f"Fig. {number}: not produced (the {DETECTOR_NAMES[det]} run or its evaluation failed).", "")
        fig = self.figure("fr1_room_akaze_overlay.png")
        frame = self.meta.get("fig3_frame", "")
        if fig and frame:
            run = self.acc("fr1_room", e, "akaze")
            row = next((r for r in read_stats(run["prefix"] + ".stats.csv") if r["frame"] == frame), None)
            counts = ""
            own = read_stats(os.path.join(self.out, "fig3.stats.csv")) if os.path.exists(
                os.path.join(self.out, "fig3.stats.csv")) else []
            keys = ("detections", "predicted", "searched", "matched", "low_innovation_inliers", "rescued")
            same = bool(own and row) and all(own[-1][k] == row[k] for k in keys)
            if row:
                counts = (f" In this frame {row['detections']} AKAZE detections, {row['predicted']} features "
                          f"predicted, {row['matched']} matched, of which {row['low_innovation_inliers']} "
                          f"low-innovation inliers and {row['rescued']} rescued, and {rejected(row)} rejected by "
                          f"1-point RANSAC" + (" (the overlay run's statistics of this frame are those of the "
                                               "table's run)." if same else "; WARNING: the overlay run's statistics "
                                               "of this frame differ from the table's run."))
            self.emit(f"**Fig. 3.** Frame {frame} of the AKAZE run on fr1_room ({ms_label(e)} exposure, `kazeslam run "
                      f"--viz`). Green rings: the features detected by AKAZE; ellipses: the 95% search regions of the "
                      f"predicted features, red: matched and accepted by 1-point RANSAC (low-innovation inliers), "
                      f"orange: matched and accepted by the rescue step (high-innovation inliers; the paper draws "
                      f"both as matched), pink: rejected by 1-point RANSAC, blue: not found in the "
                      f"region.{counts} The frame was chosen from the run's statistics (a tracked frame with "
                      f"detections and some RANSAC rejections); the PNG is stored as a 256-colour palette image.",
                      "", f"![Fig. 3]({fig})", "")
        else:
            self.emit("Fig. 3: not produced (the AKAZE overlay run failed).", "")

    # ---------------------------------------------------------------- combined runtime
    def timing(self):
        m = self.meta
        runs = [r for r in self.runs if r["kind"] == "timing"]
        self.emit("## Combined runtime", "",
                  f"The first {m['timing_frames']} frames of the fr1_room render at {ms_label(m['timing_exposure'])} "
                  f"exposure (640x480), per detector: offline with `--pipeline off` (read, detect and filter one "
                  f"after another on one thread) and `--pipeline on` (a reader thread, and detection of frame k on a "
                  f"worker beside the filter on frame k: docs/design.md), {m['timing_repeats']} runs each, "
                  f"interleaved, the run with the median frame rate shown; then one `--realtime` pipelined run "
                  f"(frames delivered at their stamps, dropped when the tracker is behind). The runs are one at a "
                  f"time, after an untimed warm-up run (page cache, OpenCL kernel cache). AKAZE uses every core "
                  f"(`--threads 0`). **Shared 2-core VM: indicative timings only**; the 1-minute load average at "
                  f"the start of each shown run is given.", "")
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
            key = (r["detector"], r["backend"])
            if key not in configs:
                configs.append(key)
        summary = []
        for det, backend in configs:
            mine = [r for r in runs if (r["detector"], r["backend"]) == (det, backend)]
            title = f"{DETECTOR_NAMES[det]}" + (f" ({backend})" if det == "akaze" else "")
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
    shrink = sub.add_parser("shrink-png")
    shrink.add_argument("src")
    shrink.add_argument("dst")
    args = parser.parse_args()
    if args.command == "report":
        Report(args.out, args.results).write()
    elif args.command == "pick-frame":
        print(pick_frame(args.stats))
    else:
        shrink_png(args.src, args.dst)


if __name__ == "__main__":
    main()
