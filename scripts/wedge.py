"""The water entry of a wedge at constant speed against the similarity solution (scripts/report's
wedge section, and `python3 scripts/wedge.py RUN...` for its table alone).

The flow is self-similar in x / (V t) (Dobrovol'skaya 1969; Zhao & Faltinsen 1993): the pressure
coefficient Cp = p / (0.5 rho V^2) is a function of z / (V t) alone, z the height above the still
water, and the vertical force per unit length is F = Cf rho V^3 t. From a run:
- Cf: the least-squares slope of F against rho V^3 t through the origin over the second half of
  the run (the first half holds the start's transient, the keel only a few l0 deep);
- the distribution: every snapshot of the second half, each wall particle's face pressure at the
  height of its face point (the particle carried l0 / 2 out along its normal) over V t, both
  flanks, averaged in bins of 0.05 in z / (V t); Cp_max and z_max / (V t) are the largest bin's;
- the scatter: the largest face pressure of each snapshot, its mean and standard deviation, the
  step-to-step noise of the peak that one snapshot shows.
The reference values are docs/reference/wedge_similarity.csv's.
"""
import csv
import math
import os
import re
import sys

BIN = 0.05  # in z / (V t)


def reference_rows(name):
    """The rows of docs/reference/NAME (its '#' lines are its header of sources)."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "reference", name)
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def reference():
    """{deadrise in degrees: (Cp_max, z_max / (V t), Cf)} from docs/reference/wedge_similarity.csv."""
    return {round(float(r["deadrise_deg"])): (float(r["cp_max"]), float(r["z_max_over_vt"]), float(r["cf"]))
            for r in reference_rows("wedge_similarity.csv")}


def wagner_cp(zeta, beta):
    """Wagner's outer pressure on the wedge at z / (V t) = zeta (the first-order theory:
    Cp = 2 k^2 / sqrt(k^2 - xi^2), xi = x / (V t), k = c / (V t) = pi / (2 tan beta))."""
    k = math.pi / (2 * math.tan(beta))
    xi = (zeta + 1) / math.tan(beta)
    return 2 * k * k / math.sqrt(k * k - xi * xi) if xi < k else float("nan")


def case_text(run):
    with open(os.path.join(run, "input.case")) as f:
        return "\n".join(line.split("#")[0] for line in f)


def is_wedge(run):
    """A run whose body is a polygon with a keel between two straight flanks, driven at a
    constant speed (structure.rigid.forced_motion)."""
    path = os.path.join(run, "input.case")
    if not os.path.exists(path):
        return False
    text = case_text(run)
    return "polygon" in text and "forced_motion: true" in text


def geometry(run):
    """(deadrise in rad, keel height, still-water level, V, rho, l0) from the run's case."""
    text = case_text(run)
    body = text[text.index("body {"):]
    points = [(float(x), float(y)) for x, y in
              re.findall(r"points\s*\{\s*x:\s*([-\d.e]+)\s+y:\s*([-\d.e]+)\s*\}", body)]
    k = min(range(len(points)), key=lambda i: points[i][1])
    keel = points[k]
    flanks = [points[(k - 1) % len(points)], points[(k + 1) % len(points)]]
    beta = sum(math.atan2(abs(p[1] - keel[1]), abs(p[0] - keel[0])) for p in flanks) / 2
    water = re.findall(r"water\s*\{[^}]*\}\s*upper\s*\{\s*x:\s*[-\d.e]+\s+y:\s*([-\d.e]+)", text)
    level = max(float(y) for y in water)
    v = abs(float(re.search(r"initial_velocity\s*\{\s*y:\s*([-\d.e]+)", body).group(1)))
    rho = float(re.search(r"density:\s*([-\d.e]+)", text[text.index("fluid {"):]).group(1))
    l0 = float(re.search(r"l0:\s*([-\d.e]+)", text).group(1))
    return beta, keel[1], level, v, rho, l0


def force_coefficient(run):
    """Cf: the slope of F against rho V^3 t over the run's second half (through the origin)."""
    _, keel, level, v, rho, _ = geometry(run)
    t0 = (keel - level) / v  # keel contact (0 for a run that starts there)
    with open(os.path.join(run, "fluid_series.csv")) as f:
        rows = list(csv.DictReader(f))
    fy = next(k for k in rows[0] if k.startswith("fy_"))
    end = float(rows[-1]["t"]) - t0
    pts = [(float(r["t"]) - t0, float(r[fy])) for r in rows if float(r["t"]) - t0 >= 0.5 * end]
    return sum(t * f for t, f in pts) / sum(t * t for t, _ in pts) / (rho * v ** 3)


def surface_snapshots(run):
    """(t, x, y, nx, ny, p) of each snapshot of OUTPUT/surface.h5, in time order."""
    import h5py
    out = []
    with h5py.File(os.path.join(run, "surface.h5"), "r") as f:
        for name in sorted(f["snapshots"]):
            g = f["snapshots"][name]
            pts, n = g["points"][()], g["normal"][()]
            out.append((float(g.attrs["time"]), pts[:, 0], pts[:, 1], n[:, 0], n[:, 1], g["p"][()]))
    return out


def samples(run, snap):
    """(z / (V t), Cp) of the wetted flanks' particles in one snapshot."""
    _, keel, level, v, rho, l0 = geometry(run)
    t, x, y, nx, ny, p = snap
    vt = v * t - (keel - level)  # the keel's depth below the still water
    if vt <= 0:
        return []
    out = []
    for k in range(len(p)):
        if ny[k] > -0.1:  # the flanks face down; the sides and the deck are not the wedge's
            continue
        z = y[k] + 0.5 * l0 * ny[k] - level
        out.append((z / vt, p[k] / (0.5 * rho * v * v)))
    return out


def distribution(run, times=None):
    """Binned mean Cp against z / (V t): over the snapshots of the second half of the run, or of
    those nearest `times`. [(zeta, Cp)]."""
    snaps = surface_snapshots(run)
    if not snaps:
        return []
    if times is None:
        end = snaps[-1][0]
        chosen = [s for s in snaps if s[0] >= 0.5 * end]
    else:
        chosen = [min(snaps, key=lambda s: abs(s[0] - t)) for t in times]
    bins = {}
    for snap in chosen:
        for zeta, cp in samples(run, snap):
            b = math.floor(zeta / BIN)
            bins.setdefault(b, []).append(cp)
    return [((b + 0.5) * BIN, sum(v) / len(v)) for b, v in sorted(bins.items())]


def peak(run):
    """(Cp_max, z_max / (V t)) of the averaged distribution, and the mean and standard deviation
    of each second-half snapshot's largest Cp."""
    dist = [d for d in distribution(run) if d[0] > -1.0]
    cp_max, zeta = max((c, z) for z, c in dist)
    snaps = surface_snapshots(run)
    end = snaps[-1][0]
    peaks = [max(cp for _, cp in samples(run, s)) for s in snaps if s[0] >= 0.5 * end]
    mean = sum(peaks) / len(peaks)
    std = math.sqrt(sum((q - mean) ** 2 for q in peaks) / len(peaks))
    return cp_max, zeta, mean, std


def wedge_table(runs):
    """Markdown rows: run, deadrise, l0, Cf, Cp_max, z_max, the snapshot peaks' mean and scatter,
    each with its difference from the similarity solution."""
    ref = reference()
    lines = ["| run | deadrise | l0 (mm) | Cf (ref) | Cp_max (ref) | z_max / Vt (ref) | "
             "snapshot peak Cp, mean +- std |", "|---|---|---|---|---|---|---|"]
    for name, run in runs.items():
        beta, _, _, _, _, l0 = geometry(run)
        deg = round(math.degrees(beta))
        cp_ref, z_ref, cf_ref = ref.get(deg, (float("nan"),) * 3)
        cf = force_coefficient(run)
        cp, zeta, mean, std = peak(run)
        lines.append(f"| {name} | {deg} deg | {1e3 * l0:g} | {cf:.2f} ({cf_ref:g}, {100 * (cf / cf_ref - 1):+.1f}%) | "
                     f"{cp:.2f} ({cp_ref:g}, {100 * (cp / cp_ref - 1):+.1f}%) | "
                     f"{zeta:.3f} ({z_ref:g}, {100 * (zeta / z_ref - 1):+.1f}%) | {mean:.2f} +- {std:.2f} |")
    return lines




def scolan_reference():
    """{series: [(t, value)]} of docs/reference/elastic_wedge_scolan_2004.csv."""
    out = {}
    for row in reference_rows("elastic_wedge_scolan_2004.csv"):
        out.setdefault(row["series"], []).append((float(row["t"]), float(row["value"])))
    return out


def is_elastic_wedge(run):
    """A run of structure_fem frames along a body.strip with a displacement probe B and pressure
    sensors A and C (the hydroelastic benchmark's points)."""
    path = os.path.join(run, "structure_series.csv")
    if not os.path.exists(path) or not os.path.exists(os.path.join(run, "fluid_series.csv")):
        return False
    with open(path) as f:
        header = f.readline()
    return "dn_B" in header


def at(pts, t):
    """A series at time t, linear between its points (None outside them)."""
    for (t0, v0), (t1, v1) in zip(pts, pts[1:]):
        if t0 <= t <= t1 and t1 > t0:
            return v0 + (v1 - v0) * (t - t0) / (t1 - t0)
    return None


def elastic_figures(runs, to, plt, finish):
    """The mid-panel deflection and the pressures at A and C against the published series, and a
    table: the deflection at 1, 1.5 and 2 ms, the keel's mean pressure over 0.25-1.75 ms, the
    spray root's arrival at C and C's peak, each with the analytical solution's."""
    ref = scolan_reference()
    data = {}
    for n, r in runs.items():
        with open(os.path.join(r, "structure_series.csv")) as f:
            s = list(csv.DictReader(f))
        with open(os.path.join(r, "fluid_series.csv")) as f:
            fl = list(csv.DictReader(f))
        data[n] = ([float(x["t"]) for x in s], [float(x["dn_B"]) for x in s],
                   [float(x["t"]) for x in fl], [float(x["ps_A"]) for x in fl], [float(x["ps_C"]) for x in fl])
    lines = []
    panels = [("deflection_B", 1, "mid-panel deflection (mm)", 1e3, "wedge_elastic_deflection.png"),
              ("pressure_A", 3, "keel pressure (MPa)", 1e-6, "wedge_elastic_pressure_A.png"),
              ("pressure_C", 4, "pressure at x = 0.45 m (MPa)", 1e-6, "wedge_elastic_pressure_C.png")]
    for prefix, col, label, scale, name in panels:
        fig, ax = plt.subplots(figsize=(6, 4))
        for n, d in data.items():
            t = d[0] if col == 1 else d[2]
            ax.plot([1e3 * x for x in t], [scale * v for v in d[col]], lw=0.8, label=n)
        marker = {"analytical": "o", "fourey_2010": "x", "li_2015": "+", "khayyer_2018": "^"}
        for series, pts in ref.items():
            if series.startswith(prefix):
                source = series[len(prefix) + 1:]
                ax.plot([1e3 * t for t, _ in pts], [scale * v for _, v in pts], "k" + marker[source],
                        ms=3, lw=0, label=source)
        finish(fig, ax, os.path.join(to, name), "t after keel contact (ms)", label)
        lines += [f"![{prefix}]({name})", ""]
    lines += ["| run | deflection at 1 / 1.5 / 2 ms (mm; analytical) | keel pressure, mean 0.25-1.75 ms (MPa; analytical) | "
              "spray root at C (ms; analytical) | peak at C (MPa; analytical, Khayyer 2018) |", "|---|---|---|---|---|"]
    dref = ref["deflection_B_analytical"]
    pa = ref["pressure_A_analytical"]
    mean_ref = [v for t, v in pa if 0.25e-3 <= t <= 1.75e-3]
    pc = ref["pressure_C_analytical"]
    arrival_ref = next(t for t, v in pc if v > 5e6)
    for n, (ts, dn, tf, a, c) in data.items():
        defl = []
        for when in (1e-3, 1.5e-3, 2e-3):
            k = next((i for i, t in enumerate(ts) if t >= when), len(ts) - 1)
            defl.append(f"{1e3 * dn[k]:.2f} ({1e3 * at(dref, when):.2f})")
        sel = [p for t, p in zip(tf, a) if 0.25e-3 <= t <= 1.75e-3]
        arrival = next((t for t, p in zip(tf, c) if p > 5e6), float("nan"))
        lines.append(f"| {n} | {' / '.join(defl)} | {1e-6 * sum(sel) / len(sel):.2f} ({1e-6 * sum(mean_ref) / len(mean_ref):.2f}) | "
                     f"{1e3 * arrival:.3f} ({1e3 * arrival_ref:.3f}) | {1e-6 * max(c):.1f} "
                     f"({1e-6 * max(v for _, v in pc):.1f}, {1e-6 * max(v for _, v in ref['pressure_C_khayyer_2018']):.1f}) |")
    return lines + [""]


if __name__ == "__main__":
    runs = {os.path.basename(os.path.normpath(r)): r for r in sys.argv[1:]}
    print("\n".join(wedge_table(runs)))
