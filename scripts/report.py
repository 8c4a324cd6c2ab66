"""Figures and a Markdown summary of finished runs (see scripts/report)."""
import bisect
import csv
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from render import draw_frame, snapshot, snapshot_times  # noqa: E402  (scripts/render.py, beside this file)
import wedge  # noqa: E402  (scripts/wedge.py, beside this file)

D = 0.11  # cylinder diameter of the paper's cases
GATE_TIMES = [0.04, 0.08, 0.12, 0.16, 0.20, 0.24]  # s, the snapshots of the gate's figure
# The paper's snapshot times (Figs. 8, 10, 12), counted from the release 0.5 m above the water.
PAPER_TIMES = {"half": [0.305, 0.320, 0.330, 0.385], "neutral": [0.315, 0.390, 0.410, 0.500]}
G = 9.81
SLAM = 0.25  # s/D up to which a force peak counts as the slam's (a ringing shell slaps later)
V0_H05 = math.sqrt(2 * G * (0.5 - 0.055))  # impact speed from the paper's first drop height


def snapshots(path):
    """(time, {field: array}) of each snapshot in a solver's HDF5 file, in time order."""
    return [(t, snapshot(path, name)) for name, t in snapshot_times(path)]


def nearest(snaps, t):
    return min(snaps, key=lambda s: abs(s[0] - t)) if snaps else None


def series(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else {}


def case_value(run, field):
    """A numeric field of the case a run was made from (scripts/run keeps it as input.case)."""
    path = os.path.join(run, "input.case")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        for line in f:
            code = line.split("#")[0]
            if field + ":" in code:
                return float(code.split(field + ":")[1].split()[0].rstrip("}"))
    return None


def finish(fig, ax, path, xlabel, ylabel, legend="best"):
    """Labels, legend (where `legend` says) and a PNG: the same for every figure of the report."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=7, loc=legend)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def campbell_weynberg(s_over_d):
    return 5.15 / (1 + 19 * s_over_d) + 0.55 * s_over_d


def windowed(s, values, window):
    """The moving average of `values` (one per coupling step, each held over the step that ends
    at its t) over the given window: the impulse over [t - window, t] divided by the window, a
    time average that keeps the impulse, with the penetration at t (that of the step holding t).
    It is piecewise linear in t, so it is taken at its corners, the step ends and the step ends
    plus the window: its largest value is the largest mean over any window of that length,
    whatever the phase of the window against the contacts (a tiling from the run's start, the
    definition until 2026-12-22, moved it by up to 6% at 2 mm: docs/validation.md)."""
    t = s["t"]
    if window <= 0.0:
        return {"cs": list(values), "penetration": list(s["penetration"])}
    impulse = [0.0]
    for k in range(1, len(t)):
        impulse.append(impulse[-1] + values[k] * (t[k] - t[k - 1]))

    def step_of(x):  # index of the step that holds x: the first step end at or after it
        return min(bisect.bisect_left(t, x), len(t) - 1)

    def impulse_to(x):
        k = step_of(x)
        return impulse[k - 1] + values[k] * (x - t[k - 1]) if k > 0 else 0.0

    ends = sorted({x for x in t if x - window >= t[0] - 1e-12}
                  | {x + window for x in t if x + window <= t[-1]})
    return {"cs": [(impulse_to(x) - impulse_to(x - window)) / window for x in ends],
            "penetration": [s["penetration"][step_of(x)] for x in ends]}


def impact_speed(s):
    """V0: the initial speed, with which the runs that start at impact (one l0 above the water)
    normalize Cs; for a run released from rest, its speed when its lowest point reaches the still
    water. (Until 2026-12-22 the speed at that point for every run: the surface's particles slow
    the half-buoyant body before it, to 2.645 m/s at 8 mm, so its window was 12% long and its Cs
    with V(t) 20% low.)"""
    v0 = abs(s["vy"][0])
    if v0 > 1e-9:
        return v0
    return abs(next((v for v, p in zip(s["vy"], s["penetration"]) if p >= 0.0), s["vy"][0]))


def contact_window(run, s):
    """l0 / V0: the body's travel of one particle spacing, the finest time on which a particle
    contact can resolve a force."""
    return (case_value(run, "l0") or 0.0) / impact_speed(s)


def cs_current_speed(s):
    """Cs normalized with the body's current speed V(t) rather than V0, so that a decelerating
    body compares with the constant-speed references."""
    v0 = impact_speed(s)
    return [c * (v0 / v) ** 2 if abs(v) > 1e-3 else 0.0 for c, v in zip(s["cd"], s["vy"])]


# The paper's Fig. 12b figure: the E = 0.1 GPa shell's radial displacement at 90 and 270 degrees
# (not a change of diameter), mm, and its time after impact, ms.
PAPER_RADIAL_MM, PAPER_RADIAL_MS = 6.4, 14.0


def largest_radial(run, s):
    """The shell's largest radial displacement (mm) and its time after impact (ms); the runs
    reach the water one contact window, l0 / V0, after their start."""
    k = max(range(len(s["t"])), key=lambda i: s["max_radial_dev"][i])
    return 1e3 * s["max_radial_dev"][k], 1e3 * (s["t"][k] - contact_window(run, s))


def slam_peak(w):
    """Index of the largest windowed value up to s/D = SLAM."""
    return max((i for i in range(len(w["cs"])) if w["penetration"][i] <= SLAM * D),
               key=lambda i: w["cs"][i])


def run_time(paper_t, v0, l0):
    """The paper's time after release (from H = 0.5 m: the fall takes V0(0.5 m) / g) as a time of
    our runs, which start at impact less the one l0 of air between body and water. Runs of other
    drop heights (Fig. 14) are shown at the same times after impact."""
    return paper_t - V0_H05 / G + l0 / v0


def water_entry_section(data, entry, to):
    """Free surface and pressure at the paper's times (Figs. 8, 10) and, for shells, the
    deformed shape (Fig. 12), scaled so that it can be seen."""
    lines = []
    for n, s in entry.items():
        fluid_h5 = os.path.join(data[n], "fluid.h5")
        l0 = case_value(data[n], "l0")
        if not os.path.exists(fluid_h5) or l0 is None:
            continue
        v0 = impact_speed(s)
        times = PAPER_TIMES["neutral" if "neutral" in n else "half"]
        times = [t for t in times if 0 <= run_time(t, v0, l0) <= s["t"][-1] + 1e-9]
        if not times:
            continue
        fluid = snapshots(fluid_h5)
        structure_h5 = os.path.join(data[n], "structure.h5")
        ring = snapshots(structure_h5) if os.path.exists(structure_h5) else []
        fig, axes = plt.subplots(1, len(times), figsize=(3 * len(times), 2.8), squeeze=False)
        for ax, t in zip(axes[0], times):
            tf, f = nearest(fluid, run_time(t, v0, l0))
            sc = draw_frame(ax, f, None, 0, 0.5 * 1000 * v0 * v0)
            ax.set_xlim(-0.2, 0.2)
            # The water's surface and the body: a deep neutral-buoyant cylinder moves the window.
            k = min(range(len(s["t"])), key=lambda i: abs(s["t"][i] - tf))
            bottom = max(0.0, min(0.15, s["y"][k] - 0.1))
            ax.set_ylim(bottom, bottom + 0.3)
            ax.set_title(f"paper t = {t:.3f} s (run {tf:.3f} s)", fontsize=7)
        fig.colorbar(sc, ax=axes, shrink=0.7, label="p (Pa), scale 0.5 rho V0^2")
        path = f"entry_{n}.png"
        fig.savefig(os.path.join(to, path), dpi=90)
        plt.close(fig)
        lines += [f"### {n}: free surface and pressure (Figs. 8, 10)", "", f"![entry]({path})", ""]
        if not ring:
            continue
        fig, ax = plt.subplots(figsize=(4, 4))
        shapes = []
        for t in times:
            _, g = nearest(ring, run_time(t, v0, l0))
            cx, cy = g["x"].mean(), g["y"].mean()
            shapes.append((t, g["x"] - cx, g["y"] - cy))
        _, g0 = ring[0]
        x0, y0 = g0["x"] - g0["x"].mean(), g0["y"] - g0["y"].mean()
        r0 = math.hypot(x0[0], y0[0])
        dev = max(max(abs(math.hypot(a, b) - r0) for a, b in zip(x, y)) for _, x, y in shapes)
        scale = max(1.0, 0.2 * r0 / dev) if dev > 0 else 1.0
        ax.plot(list(x0) + [x0[0]], list(y0) + [y0[0]], "k:", lw=0.8, label="undeformed")
        for t, x, y in shapes:
            # Radial deviation from the undeformed radius, magnified by `scale`.
            xs = [a0 + scale * (a - a0) for a, a0 in zip(x, x0)]
            ys = [b0 + scale * (b - b0) for b, b0 in zip(y, y0)]
            ax.plot(xs + [xs[0]], ys + [ys[0]], lw=1, label=f"paper t = {t:.3f} s")
        ax.set_aspect("equal")
        ax.set_title(f"{n}: displacement x {scale:.1f}", fontsize=8)
        path = f"shell_{n}.png"
        finish(fig, ax, os.path.join(to, path), "x - centroid (m)", "y - centroid (m)")
        lines += [f"### {n}: shell shape (Fig. 12)", "", f"![shell]({path})", ""]
    return lines


def interpolate(xs, ys, x):
    """ys at x, linear between the samples xs (ascending); the first value before them."""
    if x <= xs[0]:
        return ys[0]
    k = next((i for i, v in enumerate(xs) if v >= x), len(xs) - 1)
    a = (x - xs[k - 1]) / (xs[k] - xs[k - 1]) if xs[k] > xs[k - 1] else 0.0
    return ys[k - 1] + a * (ys[k] - ys[k - 1])


def front_statistics(T, Z, pts):
    """The surge front against an experiment's points (T < 3): the raw relative RMS; the front
    speed dZ/dT over 1.5 <= T <= 3.1 (least squares at the experiment's own instants, the run
    interpolated there, so that both slopes weigh the same times); and the RMS after the best
    shift of the experiment's time axis (the run compared at T_exp - shift), with that shift: a
    late release of the experiment's gate shows as a positive shift."""
    def at(t):
        return interpolate(T, Z, t)

    def rms(shift):
        used = [(t, z) for t, z in pts if t < 3.0 and 0.0 <= t - shift <= T[-1]]
        return math.sqrt(sum(((at(t - shift) - z) / z) ** 2 for t, z in used) / len(used))

    def slope(ts, zs):
        mt, mz = sum(ts) / len(ts), sum(zs) / len(zs)
        return sum((t - mt) * (z - mz) for t, z in zip(ts, zs)) / sum((t - mt) ** 2 for t in ts)

    def reached(z):  # the run's first instant at Z = z
        k = next(i for i, x in enumerate(Z) if x >= z)
        return T[k - 1] + (z - Z[k - 1]) / (Z[k] - Z[k - 1]) * (T[k] - T[k - 1])

    # How far the run is ahead in T at each of the experiment's points short of the far wall
    # (Z = 4): one lead throughout is a later start of the experiment, a growing one a slower front.
    leads = [t - reached(z) for t, z in pts if 1.0 < z < 3.85 and z < max(Z)]
    late = [t for t, _ in pts if 1.5 <= t <= 3.1]
    shifts = [k / 1000 for k in range(-500, 501)]
    best = min(shifts, key=rms)
    return {"rms": rms(0.0), "speed": slope(late, [at(t) for t in late]),
            "speed_exp": slope(late, [z for t, z in pts if 1.5 <= t <= 3.1]),
            "shift": best, "rms_shifted": rms(best), "leads": leads}


def common_window_speeds(T, Z, experiments):
    """The late front speed of the run and of Martin & Moyce's two columns over one window, that
    of the larger column's points in 1.5 <= T <= 3.1 (the smaller column read linearly between
    its points there): their two columns disagree by more than the 2% issue 16 asks, so the run
    is compared with both and with their mean. None without both columns."""
    small = experiments.get("Martin & Moyce 1952, a = 1.125 in")
    large = experiments.get("Martin & Moyce 1952, a = 2.25 in")
    if not small or not large:
        return None
    window = [t for t, _ in large if 1.5 <= t <= 3.1]
    a, b = window[0], window[-1]

    def speed(ts, zs):
        return (interpolate(ts, zs, b) - interpolate(ts, zs, a)) / (b - a)

    return {"window": (a, b), "run": speed(T, Z),
            "small": speed([t for t, _ in small], [z for _, z in small]),
            "large": speed([t for t, _ in large], [z for _, z in large])}


def surge_experiments():
    """The dam-break front's experiments in docs/reference: name -> [(T, Z)], T = t sqrt(2 g / a),
    Z = x / a (a the column's width; Martin & Moyce's file holds two widths)."""
    ref = os.path.join(os.path.dirname(__file__), "..", "docs", "reference")
    found = {}
    path = os.path.join(ref, "dam_break_koshizuka_oka_1996.csv")
    if os.path.exists(path):
        with open(path) as f:
            found["Koshizuka & Oka 1996"] = [tuple(map(float, l.split(","))) for l in f if l[0].isdigit()]
    path = os.path.join(ref, "dam_break_martin_moyce_1952.csv")
    if os.path.exists(path):
        with open(path) as f:
            for a, t, z in (l.split(",") for l in f if l[0].isdigit()):
                found.setdefault(f"Martin & Moyce 1952, a = {a} in", []).append((float(t), float(z)))
    return found


def water_height(run):
    """H, the height of the case's (first) water block: the dam break's scale."""
    with open(os.path.join(run, "input.case")) as f:
        text = " ".join(l.split("#")[0] for l in f)
    m = re.search(r"water\s*\{.*?upper\s*\{[^}]*?y:\s*([-+.\deE]+)", text)
    return float(m.group(1)) if m else None


def wall_pressure_experiments():
    """Impact pressure series on the dam break's downstream wall in docs/reference, keyed by the
    probe name a case gives them: name -> (label, [(T, P)]), T = t sqrt(g / H), P = p / (rho g H)."""
    ref = os.path.join(os.path.dirname(__file__), "..", "docs", "reference")
    found = {}
    for file, label, probe_of in (("dam_break_lobovsky_2014_pressure.csv", "Lobovsky et al. 2014",
                                   lambda k: "lobovsky_" + k),
                                  ("dam_break_buchner_2002_pressure.csv", "Buchner 2002",
                                   lambda k: "buchner_P1")):
        path = os.path.join(ref, file)
        if not os.path.exists(path):
            continue
        with open(path) as f:
            for row in csv.DictReader(l for l in f if not l.startswith("#")):
                key = row.get("probe") or row["reading"]
                name = probe_of(key)
                tag = f"{label} {key}" if "probe" in row else f"{label}, {key}'s reading"
                found.setdefault(name, {}).setdefault(tag, []).append((float(row["T"]), float(row["P"])))
    return {n: {tag: sorted(pts) for tag, pts in tags.items()} for n, tags in found.items()}


def impact_statistics(T, P, window=0.0):
    """The first impact at a wall probe: arrival (first P > 0.1 from T = 2 on), its peak and the time to it
    within 0.5 of arrival, the quasi-static load (mean over 3.5 <= T < 5.5) and the second impact's
    peak (5.5 <= T < 6.6); with a window, P is first averaged over that span of T (the noise is
    then the RMS of half the step-to-step change of the raw series over 3.5 <= T < 5.5)."""
    if window > 0.0:
        smooth, k0 = [], 0
        for k, t in enumerate(T):
            while T[k0] < t - window:
                k0 += 1
            smooth.append(sum(P[k0:k + 1]) / (k + 1 - k0))
    else:
        smooth = P
    start = next((t for t, p in zip(T, smooth) if t >= 2.0 and p > 0.1), None)  # no front is there sooner
    if start is None:
        return None
    first = [(p, t) for t, p in zip(T, smooth) if start <= t < start + 0.5]
    peak, at = max(first)
    plateau = [p for t, p in zip(T, smooth) if 3.5 <= t < 5.5]
    second = [p for t, p in zip(T, smooth) if 5.5 <= t < 6.6]
    still = [(b - a) / 2 for (ta, a), (tb, b) in zip(zip(T, P), zip(T[1:], P[1:])) if 3.5 <= ta < 5.5]
    return {"arrival": start, "peak": peak, "rise": at - start,
            "plateau": sum(plateau) / len(plateau) if plateau else float("nan"),
            "second": max(second) if second else float("nan"),
            "noise": math.sqrt(sum(x * x for x in still) / len(still)) if len(still) > 1 else float("nan")}


def wall_pressure_section(data, to):
    """Dam-break impact on the downstream wall: each probe named after an experiment's sensor
    (lobovsky_P1, buchner_P1, ...) against that experiment, in T = t sqrt(g/H), P = p/(rho g H)."""
    experiments = wall_pressure_experiments()
    runs = {}
    for n, r in data.items():
        path = os.path.join(r, "fluid_series.csv")
        if os.path.exists(path) and os.path.exists(os.path.join(r, "input.case")):
            s = series(path)
            if any(k[2:] in experiments for k in s):
                runs[n] = (s, water_height(r))
    if not runs:
        return []
    lines = ["## Dam-break impact pressure on the downstream wall", "",
             "First impact: arrival (first P > 0.1), peak and the time from arrival to it; the "
             "quasi-static load's mean over 3.5 <= T < 5.5, the second impact's peak over 5.5 <= T "
             "< 6.6; the run raw and averaged over 0.01 and 0.05 of T, its noise the RMS of half the "
             "step-to-step change over 3.5 <= T < 5.5.", "",
             "| probe | series | arrival | peak | rise | mean 3.5-5.5 | second peak | noise |",
             "|---|---|---|---|---|---|---|---|"]
    g, rho = 9.81, 1000.0
    figures = []
    for probe, tags in experiments.items():
        present = {n: v for n, v in runs.items() if "p_" + probe in v[0]}
        if not present:
            continue
        fig, ax = plt.subplots(figsize=(6, 4))
        for n, (s, H) in present.items():
            T = [t * math.sqrt(g / H) for t in s["t"]]
            P = [p / (rho * g * H) for p in s["p_" + probe]]
            ax.plot(T, P, lw=0.6, label=n)
            for label, w in (("raw", 0.0), ("0.01 average", 0.01), ("0.05 average", 0.05)):
                st = impact_statistics(T, P, w)
                if st:
                    lines.append(f"| {probe} | {n}, {label} | {st['arrival']:.2f} | {st['peak']:.2f} | "
                                 f"{st['rise']:.3f} | {st['plateau']:.3f} | {st['second']:.2f} | "
                                 f"{st['noise']:.3f} |")
        for (tag, pts), mark in zip(tags.items(), ("ko", "ks")):
            ax.plot([t for t, _ in pts], [p for _, p in pts], mark, ms=3, mfc="none", label=tag)
            st = impact_statistics([t for t, _ in pts], [p for _, p in pts])
            if st:
                lines.append(f"| {probe} | {tag} | {st['arrival']:.2f} | {st['peak']:.2f} | "
                             f"{st['rise']:.3f} | {st['plateau']:.3f} | {st['second']:.2f} | |")
        ax.set_xlim(2, 7.3)
        path = f"wall_pressure_{probe}.png"
        finish(fig, ax, os.path.join(to, path), "T = t sqrt(g / H)", "P = p / (rho g H)")
        figures.append(f"![{probe}]({path})")
    return lines + [""] + figures + [""]


def case_name(run):
    path = os.path.join(run, "input.case")
    if os.path.exists(path):
        with open(path) as f:
            for line in f:
                if line.startswith("name:"):
                    return line.split('"')[1]
    return None


def resolution_section(data, entry, to):
    """Runs of one case at several l0 (the same case name): wall time, penetration at the end
    and windowed peak Cs, with errors against the finest run and against the Richardson
    extrapolation of the three finest (order from their differences), and error against run time."""
    groups = {}
    for n, s in entry.items():
        l0 = case_value(data[n], "l0")
        wall = os.path.join(data[n], "coupler_series.csv")
        if l0 and case_name(data[n]) and os.path.exists(wall):
            key = (case_name(data[n]), case_value(data[n], "max_dt"))  # a step study is not one of l0
            groups.setdefault(key, []).append((l0, n, sum(series(wall)["step_seconds"])))
    lines = []
    for (name, _), runs in groups.items():
        if len({l0 for l0, _, _ in runs}) < 3:
            continue
        runs.sort(reverse=True)
        pen = [entry[n]["penetration"][-1] for _, n, _ in runs]
        a, b, c = pen[-3:]  # coarse to fine, each l0 half the last
        ratio = (b - a) / (c - b) if c != b else float("inf")
        order = math.log2(ratio) if ratio > 1 else float("nan")
        extrapolated = c + (c - b) / (ratio - 1) if ratio > 1 else float("nan")
        t_end = entry[runs[-1][1]]["t"][-1]
        lines += [f"## Resolution study: {name}", "",
                  f"Penetration at t = {t_end:g} s; observed order {order:.2f}, Richardson extrapolation "
                  f"{extrapolated:.4f} m.", "",
                  "| l0 (mm) | coupling steps | wall time (s) | penetration (m) | against the finest | against the extrapolation | windowed slam peak Cs |",
                  "|---|---|---|---|---|---|---|"]
        errors = []
        for (l0, n, wall), p in zip(runs, pen):
            s = entry[n]
            w = windowed(s, s["cd"], contact_window(data[n], s))
            e = (p - extrapolated) / extrapolated
            errors.append((wall, abs(e)))
            lines.append(f"| {1e3 * l0:g} | {len(s['t']) - 1} | {wall:.0f} | {p:.4f} | "
                         f"{100 * (p - pen[-1]) / pen[-1]:+.1f}% | {100 * e:+.1f}% | {w['cs'][slam_peak(w)]:.2f} |")
        lines.append("")
        fig, ax = plt.subplots(figsize=(5, 3.5))
        ax.loglog([w for w, _ in errors], [100 * e for _, e in errors], "o-", label=name)
        for (l0, _, _), (w, e) in zip(runs, errors):
            ax.annotate(f"{1e3 * l0:g} mm", (w, 100 * e), fontsize=7)
        png = f"resolution_{name}.png"
        finish(fig, ax, os.path.join(to, png), "wall time (s)", "penetration error (%, against the extrapolation)")
        lines += [f"![resolution]({png})", ""]
    return lines


def load_flip(run, s):
    """Half the mean step-to-step change of the fluid's own force on the body, over its mean, once
    the body is a tenth of its diameter deep: the projection's flip from step to step."""
    path = os.path.join(run, "fluid_series.csv")
    f = series(path) if os.path.exists(path) else {}
    force = next((f[k] for k in f if k.startswith("fy_")), None)
    if not force:
        return float("nan")
    deep = [interpolate(s["t"], s["penetration"], t) > 0.1 * D for t in f["t"]]
    past = [v for v, d in zip(force, deep) if d]
    if len(past) < 3:
        return float("nan")
    change = sum(abs(b - a) for a, b in zip(past, past[1:])) / (len(past) - 1)
    return 0.5 * change / (sum(abs(v) for v in past) / len(past))


def step_section(data, entry, to):
    """Runs of one case at one l0 and several coupling.max_dt: whether the run has converged in
    time. For each step the windowed slam peak and the penetration at the end, each against the
    run at twice the step, and the load's flip."""
    groups = {}
    for n, s in entry.items():
        dt, l0 = case_value(data[n], "max_dt"), case_value(data[n], "l0")
        if dt and l0 and case_name(data[n]):
            groups.setdefault((case_name(data[n]), l0), []).append((dt, n))
    lines = []
    for (name, l0), runs in groups.items():
        if len({dt for dt, _ in runs}) < 2:
            continue
        runs.sort(reverse=True)
        lines += [f"## Step study: {name}, l0 = {1e3 * l0:g} mm", "",
                  "| max_dt (s) | coupling steps | windowed slam peak Cs | change | penetration at the end (m) | change | load flip past s/D = 0.1 |",
                  "|---|---|---|---|---|---|---|"]
        fig, ax = plt.subplots(figsize=(5, 3.5))
        last = None
        for dt, n in runs:
            s = entry[n]
            w = windowed(s, s["cd"], contact_window(data[n], s))
            peak, depth = w["cs"][slam_peak(w)], s["penetration"][-1]
            change = (f"{100 * (peak / last[0] - 1):+.1f}% | {depth:.4f} | {100 * (depth / last[1] - 1):+.1f}%"
                      if last else f" | {depth:.4f} | ")
            lines.append(f"| {dt:g} | {len(s['t']) - 1} | {peak:.3f} | {change} | {load_flip(data[n], s):.3f} |")
            last = (peak, depth)
            ax.plot([p / D for p in w["penetration"]], w["cs"], label=f"max_dt {dt:g} s")
        ax.set_xlim(0, SLAM)
        png = f"step_{name}_{1e3 * l0:g}mm.png"
        finish(fig, ax, os.path.join(to, png), "s / D", "Cs, windowed over l0 / V0")
        lines += ["", f"![step study]({png})", ""]
    return lines


def entry_all(data):
    return {n: series(os.path.join(r, "structure_series.csv")) for n, r in data.items()
            if os.path.exists(os.path.join(r, "structure_series.csv"))}


def snapshot_grid(run, times, path, vmax=None, xlim=None, ylim=None):
    """Water (by pressure, up to vmax: by default the largest of the run's second half) and
    structure at six instants of a run, as one figure at path; False without snapshots."""
    fluid_h5, structure_h5 = os.path.join(run, "fluid.h5"), os.path.join(run, "structure.h5")
    if not (os.path.exists(fluid_h5) and os.path.exists(structure_h5)):
        return False
    fluid, structure = snapshots(fluid_h5), snapshots(structure_h5)
    if vmax is None:
        vmax = max(max(f["p"]) for _, f in fluid[len(fluid) // 2:])
    fig, axes = plt.subplots(2, 3, figsize=(9, 5.4), sharex=True, sharey=True)
    for ax, t in zip(axes.flat, times):
        tf, f = nearest(fluid, t)
        sc = draw_frame(ax, f, nearest(structure, tf)[1], 0, vmax, size=0.3)
        ax.set_title(f"t = {tf:.3f} s", fontsize=8)
        if xlim:
            ax.set_xlim(*xlim)
        if ylim:
            ax.set_ylim(*ylim)
    fig.colorbar(sc, ax=axes, shrink=0.6, label="p (Pa)")
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return True


def gate_references():
    """The elastic gate's free-end series in docs/reference: (source, quantity) -> [(t, d)], the
    quantity dx or dy; the experiment (Antoci et al. 2007) and published particle solutions. A
    series is named source_quantity."""
    path = os.path.join(os.path.dirname(__file__), "..", "docs", "reference",
                        "elastic_gate_antoci_2007_tip.csv")
    found = {}
    if os.path.exists(path):
        with open(path) as f:
            for row in csv.DictReader(l for l in f if not l.startswith("#")):
                found.setdefault(tuple(row["series"].rsplit("_", 1)), []).append(
                    (float(row["t"]), float(row["displacement"])))
    return {k: sorted(v) for k, v in found.items()}


def rms_against(t, d, pts):
    """RMS of the run's series (t, d) minus a reference's points, over the points within the run,
    and how many there were."""
    inside = [(x, y) for x, y in pts if t[0] <= x <= t[-1]]
    if not inside:
        return float("nan"), 0
    return math.sqrt(sum((interpolate(t, d, x) - y) ** 2 for x, y in inside) / len(inside)), len(inside)


def gate_section(data, gates, to):
    """Elastic gate: tip displacements against time beside the experiment and the published
    solutions, and gate shapes with the free surface."""
    lines = []
    refs = gate_references()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for (src, q), pts in refs.items():
        if src == "experiment":  # measured points: filled circles dx, open squares dy
            style = dict(marker="o" if q == "dx" else "s", ls="none", color="k",
                         mfc="k" if q == "dx" else "none")
        else:  # the published solutions: thin dotted lines
            style = dict(ls=":", lw=1)
        ax.plot([x for x, _ in pts], [y for _, y in pts], label=f"{src} {q}", **style)
    for n, s in gates.items():
        ax.plot(s["t"], s["tip_dx"], label=n + " dx")
        ax.plot(s["t"], s["tip_dy"], "--", label=n + " dy")
    finish(fig, ax, os.path.join(to, "gate_tip.png"), "t (s)", "displacement of the free end (m)")
    lines += ["## Elastic gate: free-end displacement", "", "![gate tip](gate_tip.png)", "",
              "| run | peak dx (m) | at t (s) | dy there (m) | dx at the end (m) | end time (s) |",
              "|---|---|---|---|---|---|"]
    for n, s in gates.items():
        k = max(range(len(s["tip_dx"])), key=lambda i: s["tip_dx"][i])
        lines.append(f"| {n} | {s['tip_dx'][k]:.4f} | {s['t'][k]:.3f} | {s['tip_dy'][k]:.4f} | "
                     f"{s['tip_dx'][-1]:.4f} | {s['t'][-1]:.3f} |")
    lines.append("")
    if refs:
        lines += ["RMS difference from each reference over its points within the run (m; the "
                  "number of points in brackets), and each reference's peak:", "",
                  "| run | " + " | ".join(f"{src} {q}" for src, q in refs) + " |",
                  "|---|" + "---|" * len(refs)]
        for n, s in gates.items():
            cells = []
            for (src, q), pts in refs.items():
                r, k = rms_against(s["t"], s["tip_" + q], pts)
                cells.append(f"{r:.4f} ({k})")
            lines.append(f"| {n} | " + " | ".join(cells) + " |")
        peaks = [max(pts, key=lambda p: p[1]) for pts in refs.values()]
        lines += ["| reference's peak (m, at s) | "
                  + " | ".join(f"{d:.4f} at {t:.3f}" for t, d in peaks) + " |", ""]
    for n in gates:
        path = f"gate_{n}.png"
        if snapshot_grid(data[n], GATE_TIMES, os.path.join(to, path), 1500, (0.0, 0.25), (-0.005, 0.16)):
            lines += [f"### {n}: gate (red: the frames' mid-line and wetted face) and water", "",
                      f"![gate]({path})", ""]
    return lines


def half_cycles(T, E):
    """The experiment's half-cycles between its sign changes: (start, end) spans of T, leaving
    out the digitising's flickers (spans under 0.1 s)."""
    cuts = [T[0]] + [0.5 * (a + b) for a, b, x, y in zip(T, T[1:], E, E[1:]) if (x < 0) != (y < 0)]
    return [(a, b) for a, b in zip(cuts, cuts[1:] + [T[-1]]) if b - a >= 0.1]


def sloshing_section(data, to):
    """A swayed tank's surface elevation at a gauge named after an experiment (level_faltinsen)
    against it: the RMS difference, and each of the experiment's half-cycles' extreme beside the
    run's over the same span."""
    ref = os.path.join(os.path.dirname(__file__), "..", "docs", "reference", "sloshing_faltinsen_2000.csv")
    runs = {n: series(os.path.join(r, "fluid_series.csv")) for n, r in data.items()
            if os.path.exists(os.path.join(r, "fluid_series.csv"))}
    runs = {n: s for n, s in runs.items() if "level_faltinsen" in s}
    if not runs or not os.path.exists(ref):
        return []
    with open(ref) as f:
        exp = sorted(tuple(map(float, l.split(","))) for l in f if l[0].isdigit())
    T, E = [t for t, _ in exp], [e for _, e in exp]
    fig, ax = plt.subplots(figsize=(7, 4))
    lines = ["## Sloshing in a swayed tank against Faltinsen et al. (2000)", "",
             "Elevation 0.05 m from the left wall; each half-cycle of the experiment (between its "
             "sign changes) with its extreme, and the run's over the same span.", "",
             "| run | RMS difference t <= 2.6 s (m) | over the run (m) | extremes: run / experiment (m, at s) |",
             "|---|---|---|---|"]
    for n, s in runs.items():
        depth = water_height(data[n]) if os.path.exists(os.path.join(data[n], "input.case")) else 0.6
        t, h = s["t"], [v - depth for v in s["level_faltinsen"]]  # above the still water
        ax.plot(t, h, lw=0.7, label=n)

        def rms(end):
            d = [interpolate(t, h, x) - e for x, e in exp if x <= min(end, t[-1])]
            return math.sqrt(sum(v * v for v in d) / len(d))

        cells = []
        for lo, hi in half_cycles(T, E):
            if hi > t[-1]:
                break
            e = max(((v, x) for x, v in exp if lo <= x <= hi), key=lambda p: abs(p[0]))
            r = [(v, x) for x, v in zip(t, h) if lo <= x <= hi]
            r = max(r, key=lambda p: p[0]) if e[0] > 0 else min(r, key=lambda p: p[0])
            cells.append(f"{r[0]:+.3f} / {e[0]:+.3f} ({r[1]:.2f} / {e[1]:.2f})")
        lines.append(f"| {n} | {rms(2.6):.4f} | {rms(t[-1]):.4f} | " + "; ".join(cells) + " |")
    ax.plot(T, E, "ko", ms=2.5, mfc="none", label="Faltinsen et al. 2000 (Fig. 7)")
    finish(fig, ax, os.path.join(to, "sloshing_faltinsen.png"), "t (s)", "elevation at 0.05 m from the wall (m)")
    return lines + ["", "![sloshing](sloshing_faltinsen.png)", ""]


def tank_section(data, tanks, to):
    """A structure in a moving tank: its tip against time beside the tank's pose, and snapshots
    of water and structure spread over the run, all in the tank's frame."""
    lines = ["## Structures in a moving tank (results in the tank's frame)", ""]
    fig, ax = plt.subplots(figsize=(6, 4))
    pose = ax.twinx()
    for n, s in tanks.items():
        ax.plot(s["t"], [1e3 * v for v in s["tip_dx"]], label=n + " tip dx")
        ax.plot(s["t"], [1e3 * v for v in s["tip_dy"]], label=n + " tip dy")
        for column, style in (("tank_x", ":"), ("tank_y", "-."), ("tank_angle", "--")):
            if any(s[column]):
                pose.plot(s["t"], s[column], "k" + style, lw=0.8, label=f"{n} {column} (m, rad)")
    pose.set_ylabel("tank pose (m, rad)")
    pose.legend(fontsize=7, loc="lower right")
    finish(fig, ax, os.path.join(to, "tank_tip.png"), "t (s)", "displacement of the free end (mm)")
    lines += ["![tip in a moving tank](tank_tip.png)", "",
              "| run | tip dy mean (mm) | min | max | end time (s) |", "|---|---|---|---|---|"]
    for n, s in tanks.items():
        dy = s["tip_dy"]
        lines.append(f"| {n} | {1e3 * sum(dy) / len(dy):.2f} | {1e3 * min(dy):.2f} | "
                     f"{1e3 * max(dy):.2f} | {s['t'][-1]:.3f} |")
    lines.append("")
    for n in tanks:
        path = f"tank_{n}.png"
        end = tanks[n]["t"][-1]
        if snapshot_grid(data[n], [end * (k + 1) / 6 for k in range(6)], os.path.join(to, path)):
            lines += [f"### {n}: structure (red) and water in the tank's frame", "", f"![tank]({path})", ""]
    return lines


def wedge_section(data, to):
    """Wedges at constant speed against the similarity solution (scripts/wedge.py): the pressure
    along the flanks in similarity coordinates, averaged over each run's second half, and at two
    instants of the finest run; the table of Cf, Cp_max and its height."""
    runs = {n: r for n, r in data.items()
            if wedge.is_wedge(r) and os.path.exists(os.path.join(r, "surface.h5"))}
    if not runs:
        return []
    ref = wedge.reference()
    lines = ["## Wedge entry at constant speed", ""]
    for deg in sorted({round(math.degrees(wedge.geometry(r)[0])) for r in runs.values()}):
        group = {n: r for n, r in runs.items() if round(math.degrees(wedge.geometry(r)[0])) == deg}
        beta = math.radians(deg)
        fig, ax = plt.subplots(figsize=(6, 4))
        for n, r in sorted(group.items(), key=lambda kv: -wedge.geometry(kv[1])[5]):
            d = wedge.distribution(r)
            ax.plot([c for _, c in d], [z for z, _ in d], lw=1.2, label=f"{n}, second half")
        finest = min(group.values(), key=lambda r: wedge.geometry(r)[5])
        end = wedge.surface_snapshots(finest)[-1][0]
        for t in (0.5 * end, end):
            d = wedge.distribution(finest, [t])
            ax.plot([c for _, c in d], [z for z, _ in d], lw=0.6, alpha=0.6,
                    label=f"finest, one snapshot at V t = {1e3 * wedge.geometry(finest)[3] * t:.0f} mm")
        zs = [-1 + i / 100 for i in range(0, 200)]
        wag = [(wedge.wagner_cp(z, beta), z) for z in zs if not math.isnan(wedge.wagner_cp(z, beta))]
        ax.plot([c for c, _ in wag], [z for _, z in wag], "k:", label="Wagner (first order)")
        if deg in ref:
            ax.plot([ref[deg][0]], [ref[deg][1]], "k*", ms=10, label="Zhao & Faltinsen peak")
        ax.set_xlim(0, 1.6 * ref.get(deg, (10,))[0])
        ax.set_ylim(-1, 1)
        name = f"wedge_{deg}deg_pressure.png"
        finish(fig, ax, os.path.join(to, name), "Cp = p / (0.5 rho V^2)", "z / (V t)", "lower right")
        lines += [f"![wedge {deg} deg pressure]({name})", ""]
    lines += wedge.wedge_table(runs) + [""]
    return lines


def elastic_wedge_section(data, to):
    """The hydroelastic wedge after Scolan (2004) against the published series (scripts/wedge.py)."""
    runs = {n: r for n, r in data.items() if wedge.is_elastic_wedge(r)}
    if not runs:
        return []
    return ["## Elastic wedge at 30 m/s (Scolan 2004)", ""] + wedge.elastic_figures(runs, to, plt, finish)


def main(argv):
    to = None
    if "--to" in argv:
        i = argv.index("--to")
        to = argv[i + 1]
        argv = argv[:i] + argv[i + 2:]
    runs = [a for a in argv if os.path.isdir(a)]
    if not runs:
        sys.exit("scripts/report: give one or more output folders of finished runs")
    to = to or runs[0]
    os.makedirs(to, exist_ok=True)
    data = {os.path.basename(os.path.normpath(r)): r for r in runs}
    lines = ["# Report", ""]

    entry = {n: series(os.path.join(r, "structure_series.csv")) for n, r in data.items()
             if os.path.exists(os.path.join(r, "structure_series.csv"))}
    entry = {n: s for n, s in entry.items() if "penetration" in s and not wedge.is_wedge(data[n])}
    if entry:
        fig, ax = plt.subplots(figsize=(6, 4))
        for n, s in entry.items():
            ax.plot(s["t"], s["penetration"], label=n)
        finish(fig, ax, os.path.join(to, "penetration.png"), "t after the start of the run (s)", "penetration (m)")
        lines += ["## Penetration depth", "", "![penetration](penetration.png)", ""]

        fig, ax = plt.subplots(figsize=(6, 4))
        # Faint: each coupling step; solid: the moving average over l0 / V0.
        for n, s in entry.items():
            window = contact_window(data[n], s)
            cs = cs_current_speed(s)
            line, = ax.plot([p / D for p in s["penetration"]], cs, lw=0.4, alpha=0.35)
            w = windowed(s, cs, window)
            ax.plot([p / D for p in w["penetration"]], w["cs"], color=line.get_color(), lw=1.2,
                    label=f"{n} (over {1e3 * window:.2f} ms)")
        x = [i / 200 for i in range(0, 101)]
        ax.plot(x, [math.pi * (1 - 2 * v) for v in x], "k--", label="von Karman")
        ax.plot(x, [campbell_weynberg(v) for v in x], "k:", label="Campbell & Weynberg")
        ax.axhline(2 * math.pi, color="gray", lw=0.8, label="Wagner, s -> 0")
        ax.set_xlim(0, 0.5)
        ax.set_ylim(0, 10)
        finish(fig, ax, os.path.join(to, "force_coefficient.png"), "s / D", "Cs = F / (0.5 rho V(t)^2 D)")
        lines += ["## Slamming force coefficient", "", "![force coefficient](force_coefficient.png)", "",
                  "Peaks with V0 (the paper's Cd); 'windowed': the largest mean over any window of l0 / V0 (the",
                  "moving average's peak); the columns at s/D with the body's current speed V(t).", "",
                  "| run | peak Cs, one step | slam peak Cs, windowed (s/D <= 0.25) | s/D there | windowed Cs with V(t) at s/D = 0.1, 0.2, 0.3 (Campbell & Weynberg 1.83, 1.18, 0.93) | final penetration (m) |",
                  "|---|---|---|---|---|---|"]
        for n, s in entry.items():
            w = windowed(s, s["cd"], contact_window(data[n], s))
            k = slam_peak(w)
            wv = windowed(s, cs_current_speed(s), contact_window(data[n], s))
            at = [next((c for c, p in zip(wv["cs"], wv["penetration"]) if p / D >= q), float("nan"))
                  for q in (0.1, 0.2, 0.3)]
            lines.append(f"| {n} | {max(s['cd']):.2f} | {w['cs'][k]:.2f} | {w['penetration'][k] / D:.3f} | "
                         + ", ".join(f"{c:.2f}" for c in at) + f" | {s['penetration'][-1]:.4f} |")
        lines.append("")

    lines += wedge_section(data, to)
    lines += elastic_wedge_section(data, to)
    lines += water_entry_section(data, entry, to)
    lines += resolution_section(data, entry, to)
    lines += step_section(data, entry, to)

    rings = {n: s for n, s in entry.items() if "d_vertical" in s}
    if rings:
        fig, ax = plt.subplots(figsize=(6, 4))
        for n, s in rings.items():
            ax.plot(s["t"], [1e3 * v for v in s["d_vertical"]], label=n + " vertical")
            ax.plot(s["t"], [1e3 * v for v in s["d_horizontal"]], "--", label=n + " horizontal")
        finish(fig, ax, os.path.join(to, "diameters.png"), "t (s)", "change of diameter (mm)")
        lines += ["## Shell diameters", "", "![diameters](diameters.png)", ""]
        lines += ["| run | E (GPa) | largest radial displacement (mm) | after impact (ms) | "
                  "largest vertical-diameter change (mm) | reverse, taller than wide (mm) |",
                  "|---|---|---|---|---|---|"]
        for n, s in rings.items():
            radial, when = largest_radial(data[n], s)
            e = case_value(data[n], "youngs_modulus")
            lines.append(f"| {n} | {e / 1e9:g} | {radial:.1f} | {when:.1f} | "
                         f"{1e3 * min(s['d_vertical']):.1f} | "
                         f"{1e3 * max(0.0, max(s['d_vertical'])):.1f} |")
        lines += [f"| the paper (Fig. 12b) | 0.1 | {PAPER_RADIAL_MM:g} | {PAPER_RADIAL_MS:g} | | 0.8 |", ""]

    # Peak force coefficient against Young's modulus (Fig. 13) and peak diameter change against
    # impact velocity (Fig. 15), for the runs whose cases say so.
    def peak(n, s):  # windowed over l0 / V0, as in the force-coefficient table
        w = windowed(s, s["cd"], contact_window(data[n], s))
        return w["cs"][slam_peak(w)]

    by_e = [(case_value(data[n], "youngs_modulus"), peak(n, s), n) for n, s in entry.items()]
    by_e = sorted((e, c, n) for e, c, n in by_e if e is not None)
    if len(by_e) > 1:
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.plot([e / 1e9 for e, _, _ in by_e], [c for _, c, _ in by_e], "o-", label="elastic shells")
        rigid = [peak(n, s) for n, s in entry.items() if case_value(data[n], "youngs_modulus") is None
                 and "half_buoyant" in n and "fall" not in n]
        if rigid:
            ax.axhline(rigid[0], color="k", ls="--", label="rigid")
        finish(fig, ax, os.path.join(to, "peak_force_vs_modulus.png"), "E (GPa)", "peak Cs (windowed over l0 / V0)")
        lines += ["## Peak force coefficient against Young's modulus", "",
                  "![peak force](peak_force_vs_modulus.png)", ""]
        # Largest radial displacement and its time after impact against E, with the paper's
        # E = 0.1 GPa point; for a slam short against the ring's n = 2 period both go like E^-1/2.
        same_v0 = [(e, n) for e, _, n in by_e if abs(abs(entry[n]["vy"][0]) - V0_H05) < 1e-3]
        if len(same_v0) > 1:
            fig, axes = plt.subplots(1, 2, figsize=(9, 4))
            es = [e / 1e9 for e, _ in same_v0]
            radial, when = zip(*(largest_radial(data[n], entry[n]) for _, n in same_v0))
            for a, ys, paper, label in ((axes[0], radial, PAPER_RADIAL_MM, "largest radial displacement (mm)"),
                                        (axes[1], when, PAPER_RADIAL_MS, "its time after impact (ms)")):
                a.loglog(es, ys, "o-", label="this code")
                a.loglog(es, [ys[0] * (es[0] / e) ** 0.5 for e in es], "k:", label="E^-1/2")
                a.plot([0.1], [paper], "rs", label="the paper, E = 0.1 GPa")
                a.set_xlabel("E (GPa)")
                a.set_ylabel(label)
                a.grid(True, which="both", alpha=0.3)
                a.legend(fontsize=8)
            fig.tight_layout()
            fig.savefig(os.path.join(to, "radial_vs_modulus.png"), dpi=80)
            plt.close(fig)
            lines += ["## Largest radial displacement against Young's modulus", "",
                      "![radial displacement](radial_vs_modulus.png)", ""]
    speeds = []
    for n, s in rings.items():
        v0 = abs(s["vy"][0])
        speeds.append((v0, min(s["d_vertical"]), n))
    speeds.sort()
    if len(speeds) > 1:
        lines += ["| run | V0 (m/s) | largest vertical-diameter change (mm) |", "|---|---|---|"]
        lines += [f"| {n} | {v:.3f} | {1e3 * d:.2f} |" for v, d, n in speeds]
        lines.append("")

    fronts = {n: series(os.path.join(r, "fluid_series.csv")) for n, r in data.items()
              if os.path.exists(os.path.join(r, "fluid_series.csv"))}
    fronts = {n: s for n, s in fronts.items() if "front_x" in s}
    if fronts:
        experiments = surge_experiments()
        fig, ax = plt.subplots(figsize=(6, 4))
        L = 0.146
        for n, s in fronts.items():
            ax.plot([t * math.sqrt(2 * 9.81 / L) for t in s["t"]], [x / L for x in s["front_x"]], label=n)
        for (name, pts), mark in zip(experiments.items(), ("ko", "ks", "k^")):
            ax.plot([p[0] for p in pts], [p[1] for p in pts], mark, mfc="none", label=name)
        ax.set_xlim(0, 3.2)
        ax.set_ylim(1, 4.2)
        finish(fig, ax, os.path.join(to, "surge_front.png"), "T = t sqrt(2 g / L)", "Z = x / L")
        lines += ["## Dam-break surge front", "", "![surge front](surge_front.png)", ""]
        if experiments:
            lines += ["| run | experiment | RMS (T < 3) | dZ/dT over 1.5 <= T <= 3.1, run | experiment's "
                      "| best shift of the experiment's T | RMS after it | run's lead in T at its points (Z < 3.85) |",
                      "|---|---|---|---|---|---|---|---|"]
            for n, s in fronts.items():
                T = [t * math.sqrt(2 * 9.81 / L) for t in s["t"]]
                if T[-1] < 2.99:  # not run to T = 3
                    continue
                for name, pts in experiments.items():
                    st = front_statistics(T, [x / L for x in s["front_x"]], pts)
                    lines.append(f"| {n} | {name} | {100 * st['rms']:.2f}% | {st['speed']:.3f} | "
                                 f"{st['speed_exp']:.3f} | {st['shift']:+.3f} | {100 * st['rms_shifted']:.2f}% | "
                                 + " ".join(f"{x:+.2f}" for x in st["leads"]) + " |")
            lines.append("")
            rows = []
            for n, s in fronts.items():
                T = [t * math.sqrt(2 * 9.81 / L) for t in s["t"]]
                w = common_window_speeds(T, [x / L for x in s["front_x"]], experiments) if T[-1] >= 2.99 else None
                if w:
                    mean = 0.5 * (w["small"] + w["large"])
                    rows.append(f"| {n} | {w['run']:.3f} | {w['small']:.3f} | {w['large']:.3f} | "
                                f"{100 * (w['run'] / mean - 1):+.1f}% |")
            if rows:
                lines += [f"Late front speed over one window, {w['window'][0]:.3f} <= T <= {w['window'][1]:.3f} "
                          "(Martin & Moyce's larger column's points; the smaller column read linearly between its own):", "",
                          "| run | dZ/dT, run | a = 1.125 in | a = 2.25 in | run against the columns' mean |",
                          "|---|---|---|---|---|"] + rows + [""]

    lines += wall_pressure_section(data, to)
    lines += sloshing_section(data, to)

    beams = {n: s for n, s in entry_all(data).items() if "tip_dx" in s}
    gates = {n: s for n, s in beams.items() if "tank_y" not in s}
    if gates:
        lines += gate_section(data, gates, to)
    tanks = {n: s for n, s in beams.items() if "tank_y" in s}
    if tanks:
        lines += tank_section(data, tanks, to)

    with open(os.path.join(to, "report.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"scripts/report: wrote {os.path.join(to, 'report.md')}")


if __name__ == "__main__":
    main(sys.argv[1:])
