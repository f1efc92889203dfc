"""The figures of the accuracy-cost report (scripts/report-accuracy), one per question, each
drawn from the points the report's tables print. Axis names and units come from the
schemas (quantity_labels); CAPTIONS says what every figure's error bars are, and the report
prints it under the figure."""
import math
import os
import sys

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

plt.rcParams["figure.dpi"] = 110

from quantity_labels import describe, label  # noqa: E402

MEASURES = ("mu_s", "mu_e", "mu_d")
COLORS = {"mu_s": "C0", "mu_e": "C3", "mu_d": "C2"}


def change_label(m):
    """'change in slip friction $\\mu_{s}$'"""
    return "change in " + describe(m + "_mean")[0]


def setting_label(pointer):
    """Axis name of a swept scene setting; the skin is in units of the smallest radius."""
    return label(pointer, "in units of $r_{min}$" if pointer == "/numerics/skin" else None)


COST_LABEL = "cost of the shear run:\nparticles x time steps"

# One entry per figure: file name, the question it answers, and what its error bars are.
CAPTIONS = {
    "numerics": (
        "accuracy-numerics.png",
        "On one specimen, how much does each numerical setting move the friction, and what "
        "does it save?",
        "Every run shears the same reference specimen (`sweeps/accuracy-shared-specimen.json`), "
        "so only the shear phase differs. Top three rows: deviation of the steady-window mean "
        "from the most accurate setting of the column (the point at zero); the bars are 2 sigma "
        "of the *paired* noise, the standard error of the mean difference of the two runs on "
        "this one specimen. They hold no specimen-to-specimen scatter, which is the same for "
        "every setting here; 2 sigma of the runs' combined sems, sqrt(sem_a^2 + sem_b^2), would "
        "be about {sem2:.3f} in mu_s and is not drawn. Bottom row: the cost. The dotted line is the default of the ready scenes."),
    "preparation": (
        "accuracy-preparation.png",
        "Does a setting compared on a specimen of its own preparation show a bias that is not "
        "there?",
        "Open squares: each setting prepared its own specimen (the dem-sweep default; the "
        "numerics and contact stiffness are part of a preparation's identity); filled circles: "
        "the same settings on one shared specimen. Deviation from the most accurate setting of "
        "the column. Capped bars: 2 sigma of the sems, sqrt(sem_a^2 + sem_b^2); light bars "
        "(own preparations only): 2 sigma with the specimen-to-specimen scatter of both "
        "specimens added (from the seed checks)."),
    "velocity": (
        "accuracy-velocity.png",
        "How fast can a run shear, and with which servo gain?",
        "All runs shear the reference specimen; colours are the (time-step safety factor, servo "
        "gain) pairs. Top row: deviation from the slowest run of the velocity axis (servo gain "
        "1.5); bars are 2 sigma of the paired noise (same specimen, no specimen scatter). A "
        "point beyond the plotted range is drawn as a triangle at the edge with its value. "
        "Bottom row: the window-mean normal stress against its target, the energy balance "
        "error, and the cost."),
    "size": (
        "accuracy-size.png",
        "How large are the finite-size bias and the specimen-to-specimen scatter?",
        "Window means against the number of spheres, at a constant inertial number. Squares: "
        "one specimen per size (`sweeps/accuracy-scale.json`), capped bars 2 sigma of its sem, "
        "light bars 2 sigma with the specimen-to-specimen scatter added; dots: the specimens of "
        "the seed checks, with their mean (diamond, bars 2 standard errors of the mean over the "
        "seeds, which include the specimen scatter). Last panel: the sample standard "
        "deviation of the window means over the seeds against the rms of their sems, with a "
        "1/sqrt(N) guide through the larger size."),
    "balance": (
        "accuracy-balance.png",
        "Is the energy balance second order in the time step?",
        "Energy balance error (the largest residual of the ledger, relative) of single runs "
        "against the time-step safety factor; no error bars (one run per point). The dashed "
        "line has slope 2 through the damped runs on the shared specimen. The rolling friction 0 "
        "runs keep the twisting friction 0.4 (`sweeps/accuracy-balance.json` varies mu_r only)."),
}


def caption(name, **numbers):
    path, question, text = CAPTIONS[name]
    return path, question, text.format(**numbers)


def drawn_texts(fig):
    """The texts the figure shows: titles, axis labels, the tick labels inside the view
    limits (matplotlib keeps labels of ticks outside them, undrawn), legends, annotations."""
    out = list(fig.texts)
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        out += [ax.title, ax._left_title, ax._right_title, ax.xaxis.label, ax.yaxis.label]
        out += ax.texts
        if ax.get_legend():
            out += ax.get_legend().get_texts() + [ax.get_legend().get_title()]
        for axis in (ax.xaxis, ax.yaxis):
            lo, hi = sorted(axis.get_view_interval())
            span = (hi - lo) * 1e-9
            for tick in axis.get_major_ticks() + axis.get_minor_ticks():
                if lo - span <= tick.get_loc() <= hi + span:
                    out += [tick.label1, tick.label2]
    return [t for t in out if t.get_visible() and t.get_text().strip()]


def overlapping_texts(fig, draw=True):
    """Pairs of texts of the figure whose boxes overlap; draw=False when the figure was
    just saved (savefig at the figure's dpi laid out every text)."""
    if draw:
        fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    boxes = [(t, t.get_window_extent(renderer)) for t in drawn_texts(fig)]
    out = []
    for i, (a, ba) in enumerate(boxes):
        for b, bb in boxes[i + 1:]:
            if ba.overlaps(bb) and ba.width > 0 and bb.width > 0:
                out.append((a.get_text(), b.get_text()))
    return out


def save(fig, path):
    """Writes the figure, and names on stderr any texts of it that collide."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi="figure")
    for a, b in overlapping_texts(fig, draw=False):
        print(f"{os.path.basename(path)}: texts overlap: {a!r} and {b!r}", file=sys.stderr)
    plt.close(fig)


def mark_reference(ax, value):
    ax.axvline(value, color="0.5", ls=":", lw=1)


def offsets(xs, k, n, log=True, spread=0.03):
    """x positions of series k of n, spread a little so their bars do not hide each other."""
    shift = (k - (n - 1) / 2) * spread
    xs = np.asarray(xs, dtype=float)
    return xs * 10 ** shift if log else xs + shift


def settings_ticks(ax, values):
    ax.set_xscale("log")
    ax.set_xticks(values, [f"{v:g}" for v in values])
    ax.minorticks_off()
    lo, hi = min(values), max(values)
    ax.set_xlim(lo / 1.6, hi * 1.6)


def numerics_figure(columns, reference, path):
    """columns: [(pointer, title, [(series label, pts)])], pts from the shared-specimen axes
    (x, d_<m>, p_<m>, psteps, is_best)."""
    n = len(columns)
    fig, axs = plt.subplots(4, n, figsize=(3.4 * n + 0.8, 10.5), sharex="col", squeeze=False)
    markers = ("o", "s")
    for c, (pointer, title, series) in enumerate(columns):
        values = sorted({r["x"] for _, pts in series for r in pts})
        for k, (name, pts) in enumerate(series):
            xs = offsets([r["x"] for r in pts], k, len(series))
            color = "k" if len(series) == 1 else f"C{k + 4}"
            for i, m in enumerate(MEASURES):
                ax = axs[i][c]
                ys = [r["d_" + m] for r in pts]
                err = [2 * (r["p_" + m] or 0.0) for r in pts]
                ax.errorbar(xs, ys, yerr=err, fmt=markers[k], ms=5, capsize=3, color=color,
                            label=name if len(series) > 1 else None)
            axs[3][c].plot(xs, [r["psteps"] for r in pts], markers[k] + "-", color=color, ms=5,
                           label=name if len(series) > 1 else None)
        for i in range(4):
            ax = axs[i][c]
            mark_reference(ax, reference[pointer])
            ax.grid(alpha=0.3)
            if i < 3:
                ax.axhline(0, color="k", lw=0.6)
        settings_ticks(axs[3][c], values)
        axs[3][c].set_yscale("log")
        axs[3][c].set_xlabel(setting_label(pointer))
        axs[0][c].set_title(title, fontsize=10)
        if len(series) > 1:
            axs[0][c].legend(fontsize=8, loc="best")
    for i, m in enumerate(MEASURES):
        axs[i][0].set_ylabel(change_label(m))
        lim = 1.15 * max(abs(r["d_" + m]) + 2 * (r["p_" + m] or 0.0)
                         for _, _, series in columns for _, pts in series for r in pts) or 1e-3
        for ax in axs[i]:
            ax.set_ylim(-lim, lim)
    axs[3][0].set_ylabel(COST_LABEL)
    fig.align_ylabels(axs[:, 0])
    fig.tight_layout()
    save(fig, path)
    return fig


def preparation_figure(columns, reference, path):
    """columns: [(pointer, title, own pts, shared pts)] (x, d_<m>, s_<m>, t_<m>)."""
    n = len(columns)
    fig, axs = plt.subplots(3, n, figsize=(2.9 * n + 0.8, 8.2), sharex="col", sharey="row",
                            squeeze=False)
    for c, (pointer, title, own, shared) in enumerate(columns):
        values = sorted({r["x"] for r in own + shared})
        for i, m in enumerate(MEASURES):
            ax = axs[i][c]
            for k, (pts, filled) in enumerate(((own, False), (shared, True))):
                if not pts:
                    continue
                xs = offsets([r["x"] for r in pts], k, 2, spread=0.06)
                ys = [r["d_" + m] for r in pts]
                if not filled:
                    tot = [2 * (r["t_" + m] if r["t_" + m] is not None else r["s_" + m]) for r in pts]
                    ax.errorbar(xs, ys, yerr=tot, fmt="none", ecolor=COLORS[m], alpha=0.3, lw=5)
                ax.errorbar(xs, ys, yerr=[2 * r["s_" + m] for r in pts], fmt="o" if filled else "s",
                            ms=5, capsize=3, color=COLORS[m], mfc=COLORS[m] if filled else "white",
                            label=("one shared specimen" if filled else "own preparation")
                            if i == 0 and c == 0 else None)
            ax.axhline(0, color="k", lw=0.6)
            mark_reference(ax, reference[pointer])
            ax.grid(alpha=0.3)
        settings_ticks(axs[2][c], values)
        axs[2][c].set_xlabel(setting_label(pointer))
        axs[0][c].set_title(title, fontsize=10)
    for i, m in enumerate(MEASURES):
        axs[i][0].set_ylabel(change_label(m))
    axs[0][0].legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    save(fig, path)
    return fig


def plotted_range(points):
    """(lo, hi) of the deviations (d, sigma) to draw, leaving out the one point far beyond
    all others (|d| more than 4x the largest |d| + 2 sigma of the rest), which is marked at
    the edge instead."""
    kept = sorted(points, key=lambda p: abs(p[0]))
    if len(kept) > 2 and abs(kept[-1][0]) > 4 * max(abs(a) + 2 * b for a, b in kept[:-1]):
        kept.pop()
    lo = min(a - 2 * b for a, b in kept)
    hi = max(a + 2 * b for a, b in kept)
    pad = 0.1 * (hi - lo) or 1e-3
    return lo - pad, hi + pad


def velocity_figure(series, path):
    """series: [(label, pts)], pts with inertial_number, d_<m>, p_<m>, sigma_n_rel_error,
    energy_balance_error, psteps."""
    fig, axs = plt.subplots(2, 3, figsize=(14, 8.4), sharex=True)
    for k, (name, pts) in enumerate(series):
        pts = sorted(pts, key=lambda r: r["inertial_number"])
        xs = offsets([r["inertial_number"] for r in pts], k, len(series), spread=0.02)
        style = dict(color=f"C{k}", marker="osD^v"[k % 5], ms=5)
        for i, m in enumerate(MEASURES):
            ys = [r["d_" + m] for r in pts]
            err = [2 * (r["p_" + m] or 0.0) for r in pts]
            axs[0][i].errorbar(xs, ys, yerr=err, capsize=3, lw=1, label=name, **style)
        axs[1][0].plot(xs, [100 * r["sigma_n_rel_error"] for r in pts], **style)
        axs[1][1].plot(xs, [r["energy_balance_error"] for r in pts], **style)
        axs[1][2].plot(xs, [r["psteps"] for r in pts], **style)
    for i, m in enumerate(MEASURES):
        ax = axs[0][i]
        pts = [(r["d_" + m], r["p_" + m] or 0.0) for _, s in series for r in s]
        lo, hi = plotted_range(pts)
        ax.set_ylim(lo, hi)
        for name, s in series:
            for r in s:
                d = r["d_" + m]
                if d > hi or d < lo:
                    edge = hi if d > hi else lo
                    ax.plot([r["inertial_number"]], [edge], "^" if d > hi else "v", color="k", ms=8,
                            clip_on=False)
                    ax.annotate(f"{d:+.2f}", (r["inertial_number"], edge), textcoords="offset points",
                                xytext=(-28, -12 if d > hi else 6), fontsize=8)
        ax.axhline(0, color="k", lw=0.6)
        ax.set_ylabel(change_label(m))
    handles, labels = axs[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=9,
               title=f"{describe('/numerics/dt_safety')[0]}, {describe('/numerics/servo_gain')[0]}",
               title_fontsize=9)
    axs[1][0].axhline(0, color="k", lw=0.6)
    axs[1][0].set_ylabel("normal stress against its target (%)")
    axs[1][1].set_yscale("log")
    axs[1][1].set_ylabel(label("energy_balance_error"))
    axs[1][2].set_yscale("log")
    axs[1][2].set_ylabel(COST_LABEL)
    for ax in axs.flat:
        ax.set_xscale("log")
        ax.grid(alpha=0.3)
    for ax in axs[1]:
        ax.set_xlabel(label("inertial_number"))
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    save(fig, path)
    return fig


def size_figure(scale_pts, seed_groups, scatter_at, path):
    """scale_pts: the specimen-size axis (particles, <m>_mean, <m>_sem); seed_groups:
    [(particles, pts)] of the seed checks; scatter_at(particles, m): specimen scatter."""
    fig, axs = plt.subplots(1, 4, figsize=(16, 4.6))
    for i, m in enumerate(MEASURES):
        ax = axs[i]
        n = np.array([r["particles"] for r in scale_pts], dtype=float)
        y = np.array([r[m + "_mean"] for r in scale_pts])
        sem = np.array([r[m + "_sem"] for r in scale_pts])
        tot = np.array([math.hypot(s, scatter_at(p, m) or 0.0) for s, p in zip(sem, n)])
        ax.errorbar(n, y, yerr=2 * tot, fmt="none", ecolor=COLORS[m], alpha=0.3, lw=6)
        ax.errorbar(n, y, yerr=2 * sem, fmt="s", ms=6, capsize=3, color=COLORS[m], mfc="white",
                    label="one specimen per size")
        for j, (particles, pts) in enumerate(seed_groups):
            vals = np.array([r[m + "_mean"] for r in pts])
            jitter = particles * 10 ** (0.025 * (np.arange(len(vals)) - (len(vals) - 1) / 2))
            ax.plot(jitter * 1.25, vals, ".", color="0.45", ms=7,
                    label="specimens of the seed checks" if j == 0 else None)
            err = vals.std(ddof=1) / math.sqrt(len(vals))
            ax.errorbar([particles * 1.25], [vals.mean()], yerr=[2 * err], fmt="D", ms=6, capsize=3,
                        color="k", label="mean over the seeds" if j == 0 else None)
        ax.set_xscale("log")
        ax.set_xlabel("spheres in the specimen")
        ax.set_ylabel(describe(m + "_mean")[0])
        ax.grid(alpha=0.3)
    axs[0].legend(fontsize=8, loc="upper right")
    sizes = sorted({int(r["particles"]) for r in scale_pts} | {int(p) for p, _ in seed_groups})
    for ax in axs[:3]:
        ax.set_xticks(sizes, [str(n) for n in sizes], fontsize=8)
        ax.minorticks_off()
    ax = axs[3]
    ns = np.array([p for p, _ in seed_groups], dtype=float)
    big = int(np.argmax(ns))
    guide = np.geomspace(ns.min() / 1.4, ns.max() * 1.4, 10)
    for k, m in enumerate(MEASURES):
        std = [np.std([r[m + "_mean"] for r in pts], ddof=1) for _, pts in seed_groups]
        sem = [math.sqrt(np.mean([r[m + "_sem"] ** 2 for r in pts])) for _, pts in seed_groups]
        xs = offsets(ns, k, 3, spread=0.03)
        ax.plot(xs, std, "o", color=COLORS[m], ms=7, label=describe(m + "_mean")[0])
        ax.plot(xs, sem, "o", color=COLORS[m], mfc="white", ms=7)
        ax.plot(guide, std[big] * np.sqrt(ns[big] / guide), "--", color=COLORS[m], lw=0.8)
    ax.plot([], [], "o", color="0.3", label="filled: sd over the seeds")
    ax.plot([], [], "o", color="0.3", mfc="white", label="open: rms of their sems")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xticks(ns, [str(int(n)) for n in ns])
    ax.minorticks_off()
    ax.set_xlim(guide[0], guide[-1])
    ax.set_xlabel("spheres in the specimen")
    ax.set_ylabel("standard deviation")
    ax.legend(fontsize=7, loc="best")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save(fig, path)
    return fig


def balance_figure(series, path):
    """series: [(label, {dt_safety: energy_balance_error})]; the first is the reference."""
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for k, (name, d) in enumerate(series):
        xs = sorted(d)
        ax.plot(xs, [d[x] for x in xs], "osD^"[k % 4] + "-", color=f"C{k}", ms=6, label=name)
    xs = np.array(sorted(series[0][1]))
    ys = np.array([series[0][1][x] for x in xs])
    c = math.exp(np.mean(np.log(ys) - 2 * np.log(xs)))
    ax.plot(xs, c * xs ** 2, "--", color="k", lw=1, label="slope 2")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xticks(xs, [f"{x:g}" for x in xs])
    ax.minorticks_off()
    ax.set_xlabel(label("/numerics/dt_safety"))
    ax.set_ylabel(label("energy_balance_error"))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    save(fig, path)
    return fig
