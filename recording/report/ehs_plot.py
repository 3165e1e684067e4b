#!/usr/bin/python3
"""Plots for ehs-report, from the CSV files it exports (so no protobuf here).

Uses Debian's python3-matplotlib (scripts/setup.sh installs it); run it with
/usr/bin/python3, which is what ehs-report does.

  ehs_plot.py plot --series S.csv [--params P.csv] [--latency L.csv]
                   --out-dir DIR --width PX --height PX [--title T]
  ehs_plot.py compare --out F.png --width PX --height PX
                   --series A.csv --label A [--series B.csv --label B ...]

Every figure is exactly width x height pixels. Prints each file it writes.
"""

import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402

DPI = 100  # pixel size = figsize * DPI exactly, with no tight bounding box
THETA_NAMES = ["a1", "a2", "1", "a3", "a4", "a5", "a6", "a7", "a8"]  # model doc eq. 4
HISTOGRAM_BINS = 100
ENVELOPE_S = 0.05  # compare: |e| is drawn as its maximum over windows this long


def read_columns(path):
    """CSV with a header row -> {column: [float or None]}."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise SystemExit(f"ehs_plot: {path}: empty CSV (no header row)")
    header, body = rows[0], rows[1:]
    cols = {name: [] for name in header}
    for line_no, row in enumerate(body, start=2):
        if len(row) != len(header):
            raise SystemExit(f"ehs_plot: {path}:{line_no}: {len(row)} cells, expected {len(header)}")
        for name, cell in zip(header, row):
            cols[name].append(float(cell) if cell != "" else None)
    return cols


def figure(width, height):
    return plt.figure(figsize=(width / DPI, height / DPI), dpi=DPI)


def save(fig, path):
    fig.savefig(path, dpi=DPI, format="png")
    plt.close(fig)
    print(path)


def present(values):
    return any(v is not None for v in values)


def pairs(xs, ys):
    kept = [(x, y) for x, y in zip(xs, ys) if x is not None and y is not None]
    return [p[0] for p in kept], [p[1] for p in kept]


def envelope(t, e):
    """Maximum of |e| over consecutive ENVELOPE_S windows (window start times)."""
    out_t, out_e = [], []
    start, peak = None, 0.0
    for ti, ei in zip(t, e):
        if start is None or ti - start >= ENVELOPE_S:
            if start is not None and peak > 0:
                out_t.append(start)
                out_e.append(peak)
            start, peak = ti, 0.0
        peak = max(peak, abs(ei))
    if start is not None and peak > 0:
        out_t.append(start)
        out_e.append(peak)
    return out_t, out_e


def plot_tracking(s, out, width, height, title):
    fig = figure(width, height)
    ax1, ax2, ax3 = fig.subplots(3, 1, sharex=True)
    t = s["t"]
    ax1.plot(*pairs(t, [v * 1e3 if v is not None else None for v in s["xd"]]), label="xd")
    ax1.plot(*pairs(t, [v * 1e3 if v is not None else None for v in s["x1"]]), "--", label="x1")
    ax1.set_ylabel("position (mm)")
    ax1.legend(loc="upper right")
    ax1.set_title(title)
    ax2.plot(*pairs(t, s["e_mm"]), color="tab:red")
    ax2.set_ylabel("error xd - x1 (mm)")
    ax3.plot(*pairs(t, s["u_ma"]), color="tab:green")
    ax3.set_ylabel("u (mA)")
    ax3.set_xlabel("t (s)")
    for ax in (ax1, ax2, ax3):
        ax.grid(True, alpha=0.3)
    save(fig, os.path.join(out, "tracking.png"))


def plot_estimates(s, params, out, width, height, title):
    fig = figure(width, height)
    axes = fig.subplots(3, 3, sharex=True).flatten()
    t = s["t"]
    for i, ax in enumerate(axes):
        ax.plot(*pairs(t, s[f"theta_{i}"]), label="estimate")
        if params is not None:
            for key, style in (("min", ":"), ("max", ":"), ("nominal", "--"), ("truth", "-.")):
                value = params[key][i] if i < len(params[key]) else None
                if value is not None:
                    ax.axhline(value, linestyle=style, color="gray" if key != "truth" else "black",
                               linewidth=0.8, label=key)
        ax.set_title(THETA_NAMES[i], fontsize=9)
        ax.tick_params(labelsize=7)
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=6, loc="best")
    fig.suptitle(f"{title}: parameter estimates and projection bounds")
    fig.supxlabel("t (s)")
    save(fig, os.path.join(out, "estimates.png"))


def plot_disturbance(s, out, width, height, title):
    fig = figure(width, height)
    ax = fig.subplots()
    t = s["t"]
    ax.plot(*pairs(t, s["dhat"]), label="dhat (estimate)")
    if present(s["d_true"]):
        ax.plot(*pairs(t, s["d_true"]), "--", label="d = -fL/m (true load)")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("disturbance (m/s^2)")
    ax.set_title(f"{title}: disturbance estimate against the true load")
    ax.legend(loc="best")
    ax.grid(True, alpha=0.3)
    save(fig, os.path.join(out, "disturbance.png"))


def plot_latency(lat, out, width, height, title):
    fig = figure(width, height)
    ax = fig.subplots()
    values = [v for v in lat["latency_us"] if v is not None]
    ax.hist(values, bins=HISTOGRAM_BINS)
    ordered = sorted(values)
    for q in (0.5, 0.99):
        v = ordered[min(len(ordered) - 1, max(0, math.ceil(q * len(ordered)) - 1))]
        ax.axvline(v, color="black", linestyle="--", linewidth=0.8)
        ax.annotate(f"p{round(q * 100)} {v:.0f} us", xy=(v, 1), xycoords=("data", "axes fraction"),
                    xytext=(3, -12), textcoords="offset points", fontsize=8)
    ax.set_yscale("log")
    ax.set_xlabel("loop latency, sensor sample to valve command (us)")
    ax.set_ylabel("samples")
    ax.set_title(f"{title}: loop latency ({len(values)} samples)")
    save(fig, os.path.join(out, "latency.png"))


def cmd_plot(a):
    s = read_columns(a.series)
    for needed in ("t", "xd", "x1", "e_mm", "u_ma", "dhat", "d_true"):
        if needed not in s:
            raise SystemExit(f"ehs_plot: {a.series}: no column '{needed}'")
    os.makedirs(a.out_dir, exist_ok=True)
    plot_tracking(s, a.out_dir, a.width, a.height, a.title)
    params = read_columns(a.params) if a.params else None
    if present(s.get("theta_0", [])):
        plot_estimates(s, params, a.out_dir, a.width, a.height, a.title)
    else:
        print("skipped estimates.png: the law reported no parameter estimates", file=sys.stderr)
    if present(s["dhat"]) or present(s["d_true"]):
        plot_disturbance(s, a.out_dir, a.width, a.height, a.title)
    lat = read_columns(a.latency) if a.latency else None
    if lat is not None and present(lat.get("latency_us", [])):
        plot_latency(lat, a.out_dir, a.width, a.height, a.title)
    else:
        print("skipped latency.png: no latency stamps (an ehs-sim recording)", file=sys.stderr)


def cmd_compare(a):
    if len(a.series) != len(a.label):
        raise SystemExit("ehs_plot: compare needs one --label per --series")
    fig = figure(a.width, a.height)
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    for path, label in zip(a.series, a.label):
        s = read_columns(path)
        x1 = [v * 1e3 if v is not None else None for v in s["x1"]]
        ax1.plot(*pairs(s["t"], x1), label=label)
        # |e| on a log axis, so PID's millimetres and NARC's micrometres share
        # one plot; the window maximum keeps sensor noise from hiding the curves.
        ax2.plot(*envelope(*pairs(s["t"], s["e_mm"])), label=label)
    first = read_columns(a.series[0])
    ax1.plot(*pairs(first["t"], [v * 1e3 if v is not None else None for v in first["xd"]]),
             "k:", label="xd")
    ax1.set_ylabel("position (mm)")
    ax1.legend(loc="upper right", fontsize=8)
    ax2.set_yscale("log")
    ax2.set_ylabel(f"|xd - x1| (mm), max over {ENVELOPE_S * 1e3:.0f} ms")
    ax2.set_xlabel("t (s)")
    ax2.legend(loc="lower right", fontsize=8)
    for ax in (ax1, ax2):
        ax.grid(True, alpha=0.3)
    ax1.set_title(a.title)
    save(fig, a.out)


def main(argv):
    p = argparse.ArgumentParser(prog="ehs_plot.py")
    sub = p.add_subparsers(dest="cmd", required=True)
    pl = sub.add_parser("plot")
    pl.add_argument("--series", required=True)
    pl.add_argument("--params")
    pl.add_argument("--latency")
    pl.add_argument("--out-dir", required=True)
    pl.add_argument("--title", default="")
    cp = sub.add_parser("compare")
    cp.add_argument("--series", action="append", required=True)
    cp.add_argument("--label", action="append", required=True)
    cp.add_argument("--out", required=True)
    cp.add_argument("--title", default="tracking compared")
    for q in (pl, cp):
        q.add_argument("--width", type=int, required=True)
        q.add_argument("--height", type=int, required=True)
    a = p.parse_args(argv)
    {"plot": cmd_plot, "compare": cmd_compare}[a.cmd](a)


if __name__ == "__main__":
    main(sys.argv[1:])
