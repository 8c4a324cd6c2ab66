"""Stability sweep behind scripts/stress; the classification is documented in docs/stability.md."""
import csv
import math
import os
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ENTRY = os.path.join(ROOT, "cases", "water_entry_elastic_e1_frame_coarse.case")
DAM = os.path.join(ROOT, "cases", "dam_break_coarse.case")
NOISY = 1.0  # RMS step-to-step change of the fluid force over its RMS, after the slam (t > 0.02 s)


def with_fluid(text, line):
    return text.replace("fluid {\n", "fluid {\n  " + line + "\n", 1)


def variant(base, cfl=None, fixed_dt=None, gamma=None, modulus=None, speed=None, rule=None, transfer=None,
            max_dt=None, alpha=None, scheme=None):
    with open(base) as f:
        text = f.read()
    if cfl is not None:
        text = with_fluid(text, f"cfl: {cfl}")
    if fixed_dt is not None:
        text = with_fluid(text, f"fixed_dt: {fixed_dt}")
    if gamma is not None:
        text = with_fluid(text, f"gamma: {gamma}")
    if alpha is not None:
        text = with_fluid(text, f"divergence_relaxation: {alpha}")
    if gamma is not None or alpha is not None:
        # the paper's source, both weights per step, the one swept and the other at its default
        text = with_fluid(text, "divergence_relaxation_time: 0 density_relaxation_time: 0")
    if modulus is not None:
        text = re.sub(r"youngs_modulus: \S+", f"youngs_modulus: {modulus}", text)
    if speed is not None:
        text = re.sub(r"initial_velocity \{ y: \S+ \}", f"initial_velocity {{ y: -{speed} }}", text)
    if max_dt is not None:
        text = re.sub(r"max_dt: \S+", f"max_dt: {max_dt}", text)
    options = []
    if rule:
        options.append(f"time_step_rule: {rule}")
    if transfer:
        options.append(f"force_transfer: {transfer}")
    if scheme:
        options.append(f"scheme: {scheme}")
    if options:
        text = text.replace("coupling { ", "coupling { " + " ".join(options) + " ", 1)
    return text


def runs():
    out = []
    for scheme, prefix in (("EXPLICIT", "map"), ("IMPLICIT", "implicit_map")):
        for cfl in (0.1, 0.2, 0.4, 0.6, 0.8, 0.95):
            for e in (5e7, 1e8, 5e8, 1e9, 1e10):
                # max_dt lifted so that Eq. 20 alone sets the step
                out.append((f"{prefix}_c{cfl}_e{e:g}", ENTRY, dict(cfl=cfl, modulus=e, max_dt=0.01, scheme=scheme),
                            {"C": cfl, "E": e, "scheme": scheme}))
    for g in (0.0, 0.01, 0.05, 0.2):
        out.append((f"gamma{g}_entry", ENTRY, dict(gamma=g), {"gamma": g}))
        out.append((f"gamma{g}_dam", DAM, dict(gamma=g), {"gamma": g}))
    for a in (0.25, 0.5, 1.0):
        out.append((f"alpha{a}_entry", ENTRY, dict(alpha=a), {"alpha": a}))
        out.append((f"alpha{a}_dam", DAM, dict(alpha=a), {"alpha": a}))
    for v in (2, 4, 6, 8, 10):
        out.append((f"speed{v}", ENTRY, dict(speed=v), {"V0": v}))
    for k in (1, 2, 4, 8):
        out.append((f"dt{k}x_dam", DAM, dict(fixed_dt=k * 2.5e-4), {"dt": k * 2.5e-4}))
    for rule in ("SUBCYCLE", "MINIMUM"):
        for transfer in ("CONSISTENT", "CONSERVATIVE"):
            out.append((f"coupling_{rule}_{transfer}", ENTRY, dict(rule=rule, transfer=transfer),
                        {"rule": rule, "transfer": transfer}))
    return out


def column(path, name):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return [float(r[name]) for r in rows if name in r]


def classify(folder, code, log):
    """stable, noisy or failed (with the time of failure and the reason)."""
    series = os.path.join(folder, "fluid_series.csv")
    t = column(series, "t") if os.path.exists(series) else []
    if code != 0:
        reason = next((l for l in reversed(log.splitlines()) if "error" in l), "exit %d" % code)
        return "failed", (t[-1] if t else 0.0), reason.split("error:")[-1].strip()[:160], float("nan")
    coupler = os.path.join(folder, "coupler_series.csv")
    if not os.path.exists(coupler):
        return "stable", t[-1] if t else 0.0, "", 0.0
    times, force = column(coupler, "t"), column(coupler, "fy_fluid")
    after = [f for tt, f in zip(times, force) if tt > 0.02]
    diffs = [b - a for a, b in zip(after, after[1:])]
    level = math.sqrt(sum(f * f for f in after) / max(len(after), 1)) or 1.0
    noise = math.sqrt(sum(d * d for d in diffs) / max(len(diffs), 1)) / level
    return ("noisy" if noise > NOISY else "stable"), times[-1], "", noise


def one(out, item):
    name, base, overrides, params = item
    folder = os.path.join(out, name)
    done = os.path.join(folder, "class.txt")
    if os.path.exists(done):  # resumable: finished runs are not redone, only reclassified
        with open(done) as f:
            verdict, t_end, noise, reason = (f.read().split("\t") + [""] * 4)[:4]
        if verdict != "failed":
            verdict = "noisy" if float(noise) > NOISY else "stable"
        return name, params, verdict, t_end, noise, reason
    os.makedirs(folder, exist_ok=True)
    case = os.path.join(folder, name + ".case")
    with open(case, "w") as f:
        f.write(variant(base, **overrides))
    env = dict(os.environ, OMP_NUM_THREADS="1")
    proc = subprocess.run([os.path.join(ROOT, "scripts", "run"), case, "--output", folder, "--no-build"],
                          capture_output=True, text=True, env=env, timeout=1800)
    verdict, t_end, reason, noise = classify(folder, proc.returncode, proc.stderr + proc.stdout)
    fields = [verdict, f"{t_end:.5f}", f"{noise:.3f}", reason]
    with open(done, "w") as f:
        f.write("\t".join(fields))
    return name, params, *fields


def main(out):
    os.makedirs(out, exist_ok=True)
    items = runs()
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        results = list(pool.map(lambda it: one(out, it), items))
    with open(os.path.join(out, "stress.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["run", "parameters", "class", "t_end", "force_noise", "reason"])
        for name, params, verdict, t_end, noise, reason in results:
            w.writerow([name, " ".join(f"{k}={v}" for k, v in params.items()), verdict, t_end, noise, reason])
    colours = {"stable": "tab:green", "noisy": "tab:orange", "failed": "tab:red"}
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    for ax, scheme in zip(axes, ("EXPLICIT", "IMPLICIT")):
        for name, params, verdict, *_ in results:
            if params.get("scheme") == scheme:
                ax.scatter(params["E"] / 1e9, params["C"], c=colours[verdict], s=80)
        for k, c in colours.items():
            ax.scatter([], [], c=c, label=k)
        ax.axhline(0.2, color="k", ls=":", lw=0.8)
        ax.set_xscale("log")
        ax.set_xlabel("E (GPa)")
        ax.set_title(f"coupling.scheme: {scheme}", fontsize=9)
    axes[0].set_ylabel("CFL number C (Eq. 20)")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "stability_c_e.png"), dpi=90)
    for name, params, verdict, t_end, noise, reason in results:
        print(f"{name:34s} {verdict:7s} t={t_end} noise={noise} {reason}")


if __name__ == "__main__":
    main(sys.argv[1])
