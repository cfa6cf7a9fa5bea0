#!/usr/bin/env python3
"""ROTA 0.3.0's tacholess tracker on the records `validate_speed` scores.

    python3 docs/validation_speed/rota_speed.py

Reads `target/validate_speed/records.csv` (written by
`cargo run --release --example validate_speed`, with the simulated records
beside it and paths to the real ones), runs `rota.speed.rpm_from_ridge` on
each record, scores it by the example's rule (`examples/validate_speed/
score.rs`, implemented identically in `score_track` below), prints a
markdown table with the example's columns and writes
`docs/validation_speed/rota.csv`, whose `#` lines state the versions and
the machine. Only for this comparison: nothing in the build or the tests
runs Python.

How ROTA is run (its API: a comb of orders scored on a whitened STFT of
the signal, a Viterbi ridge; no envelope, no band selection):

- fault given "none": the raw record, ROTA's default comb (orders 1-4 of
  the shaft, weights order**-0.5), range 60-6000 rpm (the axlebox
  tracker's default range), every other parameter at its default;
- fault given (outer, inner, roller, roller-spin): the squared envelope of
  the band the example lists for the record (the fast kurtogram of
  `axlebox::signal`, narrowest band 1.5 kHz), orders 1x, 2x, 3x the
  family's order (BPFO, BPFI, 2xBSF or BSF), same range. ROTA has no band
  selection of its own; this is the usual envelope analysis a user would
  put in front of it.

A frame counts as confident when ROTA does not flag it `at_bound` (its
"must not be trusted") and its `confidence` is above 0 (no candidate more
than 5 % away scores as well as the choice). ROTA's confidence is graded,
not a flag, and has no stated threshold: on CWRU records it tracks within
0.15 %, its median confidence is 0.05-0.23, so the axlebox tracker's 0.5
would call ROTA confident almost nowhere. Wall time: the envelope (when used) and
`rpm_from_ridge`, one thread (BLAS/FFT thread pools limited to 1 below).
"""

import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import csv  # noqa: E402
import math  # noqa: E402
import platform  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
import warnings  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import scipy  # noqa: E402
from scipy.io import wavfile  # noqa: E402

import rota  # noqa: E402
from rota.speed import rpm_from_ridge  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
RECORDS = REPO / "target" / "validate_speed" / "records.csv"
AXLEBOX = REPO / "target" / "validate_speed" / "axlebox.csv"
OUT = REPO / "docs" / "validation_speed" / "rota.csv"

# Search range, rpm: the axlebox tracker's default (TrackerOptions).
RPM_RANGE = (60.0, 6000.0)
# Harmonics of the fault family's order in the envelope comb.
FAULT_HARMONICS = (1, 2, 3)
# A frame is confident above this ROTA confidence, when not at_bound (see
# the module docs for why not the axlebox tracker's 0.5).
MIN_CONFIDENCE = 0.0

# The scoring rule of examples/validate_speed/score.rs, constant for constant.
SCORED_MIN_SPEED_FRACTION = 0.2
SCORED_EDGE_FRACTION = 0.05
JUMP_EXCLUSION_S = 0.025
JUMP_MIN_STEP_FRACTION = 0.01


class Truth:
    """The true speed: float32 samples at fs, or a constant."""

    def __init__(self, samples=None, fs_hz=None, constant=None):
        self.samples = None if samples is None else np.asarray(samples, dtype=np.float32)
        self.fs_hz = fs_hz
        self.constant = constant

    def at(self, t_s):
        if self.samples is None:
            return np.full(np.shape(t_s), self.constant, dtype=float)
        i = np.floor(np.asarray(t_s) * self.fs_hz + 0.5)
        i = np.clip(i, 0, None).astype(np.int64)
        i = np.minimum(i, self.samples.size - 1)
        return self.samples[i].astype(float)

    def top_rpm(self):
        if self.samples is None:
            return self.constant
        return max(0.0, float(self.samples.astype(float).max()))

    def jumps_s(self):
        if self.samples is None:
            return np.empty(0)
        step = JUMP_MIN_STEP_FRACTION * self.top_rpm()
        d = np.abs(np.diff(self.samples.astype(float)))
        return (np.flatnonzero(d > step) + 0.5) / self.fs_hz


def score_track(time_s, speed_rpm, confident, truth, duration_s):
    """(rows, rel_rms, confident_share, rel_rms_confident): score.rs's rule."""
    time_s = np.asarray(time_s, dtype=float)
    x = np.asarray(speed_rpm, dtype=float)
    c = np.asarray(confident, dtype=bool)
    top = truth.top_rpm()
    y = truth.at(time_s)
    lo, hi = SCORED_EDGE_FRACTION * duration_s, (1.0 - SCORED_EDGE_FRACTION) * duration_s
    keep = (time_s >= lo) & (time_s <= hi) & (y > SCORED_MIN_SPEED_FRACTION * top)
    for j in truth.jumps_s():
        keep &= np.abs(time_s - j) > JUMP_EXCLUSION_S
    rows = int(keep.sum())
    est = keep & np.isfinite(x)
    conf = est & c

    def ratio(m):
        den = float(np.sum(y[m] ** 2))
        return math.sqrt(float(np.sum((x[m] - y[m]) ** 2)) / den) if den > 0 else math.nan

    share = int(conf.sum()) / rows if rows else math.nan
    return rows, ratio(est), share, ratio(conf)


def squared_envelope(x, fs_hz, lo_hz, hi_hz):
    """|analytic signal of the band [lo, hi]|^2, mean removed (ideal band-pass)."""
    n = x.size
    spec = np.fft.rfft(x - x.mean())
    f = np.fft.rfftfreq(n, 1.0 / fs_hz)
    spec[(f < lo_hz) | (f > hi_hz)] = 0.0
    full = np.zeros(n, dtype=complex)
    full[: spec.size] = 2.0 * spec
    full[0] *= 0.5
    env = np.abs(np.fft.ifft(full)) ** 2
    return env - env.mean()


def run_rota(x, fs_hz, orders):
    """ROTA's estimate: (t, rpm, confident, warnings text)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        if orders is None:
            res = rpm_from_ridge(x, fs_hz, RPM_RANGE)
        else:
            res = rpm_from_ridge(x, fs_hz, RPM_RANGE, orders=orders)
    kinds = sorted({"whitening" if "whitening width" in str(w.message) else "range" for w in caught})
    confident = (res.confidence > MIN_CONFIDENCE) & ~res.at_bound
    return res.t, res.rpm, confident, "+".join(kinds), res.bound_fraction


def load(rec):
    """(x, fs, truth) of a records.csv row."""
    path = (REPO / rec["wav"]).resolve()
    fs, data = wavfile.read(path, mmap=True)
    data = np.asarray(data)
    if data.ndim == 1:
        data = data[:, None]
    x = data[:, int(rec["channel"])].astype(float)
    if rec["truth_channel"]:
        truth = Truth(samples=data[:, int(rec["truth_channel"])], fs_hz=float(fs))
    else:
        truth = Truth(constant=float(rec["reference_rpm"]))
    return x, float(fs), truth


# The two implementations of the rule must agree to this relative
# difference (the sums run in another order; both are float64).
CROSS_CHECK_REL_TOL = 1e-9


def cross_check(records):
    """Scores every axlebox track with `score_track` and compares the result
    with the example's own scores (axlebox.csv). Returns the number of
    tracks checked; exits naming the first disagreement."""
    if not AXLEBOX.exists():
        return 0
    truth = {}
    for rec in records:
        truth[rec["record"]] = rec
    n = 0
    with AXLEBOX.open(newline="") as f:
        for row in csv.DictReader(f):
            rec = truth[row["record"]]
            _, _, tr = load(rec)
            track = np.genfromtxt(REPO / row["track"], delimiter=",", names=True)
            mine = score_track(track["time_s"], track["speed_rpm"], track["confident"] > 0.5,
                               tr, float(rec["duration_s"]))
            theirs = (int(row["rows"]), float(row["rel_rms"]), float(row["confident_share"]),
                      float(row["rel_rms_confident"]))
            for name, a, b in zip(("rows", "rel_rms", "confident_share", "rel_rms_confident"),
                                  mine, theirs):
                same = (math.isnan(a) and math.isnan(b)) or abs(a - b) <= CROSS_CHECK_REL_TOL * abs(b)
                if not same:
                    sys.exit(f"rota_speed.py: scoring rule disagrees with the example's on "
                             f"{row['record']} [{row['fault_given']}]: {name} {a!r} here, "
                             f"{b!r} there")
            n += 1
    return n


def pct(v):
    if not math.isfinite(v):
        return "–"
    if v >= 0.1:
        return f"{100 * v:.1f} %"
    if v >= 0.01:
        return f"{100 * v:.2f} %"
    return f"{100 * v:.3f} %"


def share(v):
    if not math.isfinite(v):
        return "–"
    return f"{100 * v:.1f} %" if v < 0.1 else f"{100 * v:.0f} %"


LABELS = {
    "none": "–",
    "outer": "outer (BPFO)",
    "inner": "inner (BPFI)",
    "roller": "roller (2×BSF)",
    "roller-spin": "roller (BSF)",
}


def loadavg():
    try:
        return Path("/proc/loadavg").read_text().split()[0]
    except OSError:
        return "unknown"


def machine():
    model = "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{model}, {os.cpu_count()} cores"


def main():
    global RECORDS, OUT
    if len(sys.argv) == 3:  # records.csv and output, for trying a subset
        RECORDS, OUT = Path(sys.argv[1]), Path(sys.argv[2])
    if not RECORDS.exists():
        sys.exit(f"rota_speed.py: {RECORDS} not found: run "
                 "`cargo run --release --example validate_speed` first")
    with RECORDS.open(newline="") as f:
        records = list(csv.DictReader(f))
    checked = cross_check(records)
    print(f"scoring rule: same scores as the example on {checked} axlebox tracks",
          file=sys.stderr)
    load_before = loadavg()
    out_rows = []
    table = [
        "| record | fault given | duration s | rate kHz | truth | rows | speed RMS error "
        "| confident | RMS error, confident rows | wall s |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for rec in records:
        x, fs, truth = load(rec)
        duration_s = x.size / fs
        truth_text = ("truth channel" if truth.samples is not None
                      else f"{float(rec['reference_rpm']):.1f} rpm")
        runs = [("none", None)]
        if rec["family"] != "none":
            order = float(rec["family_order"])
            runs.append((rec["family"], tuple(k * order for k in FAULT_HARMONICS)))
        for key, orders in runs:
            started = time.perf_counter()
            try:
                if orders is None:
                    t, rpm, conf, warn, bound = run_rota(x, fs, None)
                else:
                    env = squared_envelope(x, fs, float(rec["band_lo_hz"]),
                                           float(rec["band_hi_hz"]))
                    t, rpm, conf, warn, bound = run_rota(env, fs, orders)
                wall = time.perf_counter() - started
                rows, rms, sh, rmsc = score_track(t, rpm, conf, truth, duration_s)
                err = ""
            except Exception as e:  # noqa: BLE001 (a failure is a result here)
                wall = time.perf_counter() - started
                rows, rms, sh, rmsc, warn, bound = 0, math.nan, math.nan, math.nan, "", math.nan
                err = f"{type(e).__name__}: {e}".replace(",", ";").replace("\n", " ")
            out_rows.append({
                "record": rec["record"],
                "fault_given": key,
                "duration_s": f"{duration_s:.6g}",
                "fs_hz": f"{fs:.8g}",
                "rows": rows,
                "rel_rms": f"{rms:.6g}",
                "confident_share": f"{sh:.6g}",
                "rel_rms_confident": f"{rmsc:.6g}",
                "at_bound_share": f"{bound:.6g}",
                "warnings": warn,
                "wall_s": f"{wall:.4g}",
                "error": err,
            })
            cells = ([f"error: {err}", "–", "–"] if err
                     else [pct(rms), share(sh), pct(rmsc)])
            table.append(
                f"| {rec['record']} | {LABELS.get(key, key)} | {duration_s:.2f} | "
                f"{fs / 1000:g} | {truth_text} | {rows} | {cells[0]} | {cells[1]} | "
                f"{cells[2]} | {wall:.2f} |")
            print(f"{rec['record']} [{key}]: {cells[0]}, {cells[1]} confident, "
                  f"{wall:.2f} s {warn}", file=sys.stderr)
    load_after = loadavg()
    header = [
        f"ROTA {rota.__version__} (rota-order), Python {platform.python_version()}, "
        f"NumPy {np.__version__}, SciPy {scipy.__version__}",
        f"{machine()}, load average {load_before} before, {load_after} after",
        "generated by python3 docs/validation_speed/rota_speed.py",
        f"its scoring rule gave the example's scores on all {checked} axlebox tracks",
    ]
    tmp = OUT.with_suffix(".csv.tmp")
    with tmp.open("w", newline="") as f:
        for h in header:
            f.write(f"# {h}\n")
        w = csv.DictWriter(f, fieldnames=list(out_rows[0]) if out_rows else ["record"])
        w.writeheader()
        w.writerows(out_rows)
    tmp.replace(OUT)
    print("\n".join(f"*{h}*" for h in header[:2]))
    print()
    print("\n".join(table))


if __name__ == "__main__":
    main()
