"""The figures of scripts/report-accuracy (scripts/accuracy_figures.py) on points shaped like
the accuracy campaigns': no two texts collide, the axes are named from the schemas (no JSON
pointer, no column name), the bars are what the captions say (2 sigma of the paired noise,
of the sems, with specimen scatter), and a point far off the others' range is marked at the
edge with its value. Run by ctest (tests/plots/CMakeLists.txt) with Debian's python3."""
import math
import os
import re
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "scripts"))
import accuracy_figures as figures  # noqa: E402

MEASURES = figures.MEASURES
REFERENCE = {"/numerics/dt_safety": 0.15, "/numerics/rotational_inertia_scale": 100,
             "/numerics/skin": 0.4, "/contact/kr": 0.01, "/numerics/servo_gain": 1.5}
RAW = re.compile(r"/[a-z_]+/[a-z_]+|\b[a-z]+_(?:mean|sem|safety|scale|gain|error|number)\b")


def point(x, d, noise, psteps=6e7, best=False):
    r = {"x": x, "psteps": psteps, "is_best": best, "particles": 1750}
    for k, m in enumerate(MEASURES):
        r["d_" + m] = 0.0 if best else d * (k + 1)
        r["p_" + m] = None if best else noise
        r["s_" + m] = 0.006
        r["t_" + m] = 0.02
    return r


def axis(values, best, noise=0.0005):
    return [point(v, 0.0 if v == best else 0.001 * i, noise, 6e7 / v, v == best)
            for i, v in enumerate(values)]


def texts(fig):
    return [t.get_text() for t in fig.findobj(lambda a: hasattr(a, "get_text")) if t.get_text()]


def bar_half_lengths(ax):
    """Half-lengths of the vertical error bars drawn in an axes."""
    out = []
    for c in ax.containers:
        if hasattr(c, "lines") and len(c.lines) == 3 and c.lines[2]:
            for seg in c.lines[2][0].get_segments():
                out.append((seg[1][1] - seg[0][1]) / 2)
    return out


class AccuracyFigures(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.addCleanup(self.dir.cleanup)

    def path(self, name):
        return os.path.join(self.dir.name, name)

    def check_readable(self, fig):
        self.assertEqual(figures.overlapping_texts(fig, draw=False), [])
        for t in texts(fig):
            self.assertIsNone(RAW.search(t), f"raw name in {t!r}")
        for ax in fig.axes:
            if ax.get_visible() and ax.has_data() and ax.get_subplotspec().is_first_col():
                self.assertTrue(ax.get_ylabel(), "unlabelled y axis")
            if ax.has_data() and ax.get_subplotspec().is_last_row():
                self.assertTrue(ax.get_xlabel(), "unlabelled x axis")

    def test_numerics_bars_are_two_paired_sigma(self):
        cols = [("/numerics/dt_safety", "", [("", axis([0.05, 0.1, 0.15, 0.3], 0.05, 0.0004))]),
                ("/numerics/rotational_inertia_scale", "", [("", axis([1, 10, 100], 1))]),
                ("/numerics/skin", "", [("", axis([0.2, 0.4, 0.8], 0.8))]),
                ("/contact/kr", "", [("at rotational inertia scale 100", axis([0.001, 0.01], 0.01)),
                                     ("at rotational inertia scale 1", axis([0.001, 0.01], 0.01))])]
        fig = figures.numerics_figure(cols, REFERENCE, self.path("n.png"))
        self.check_readable(fig)
        halves = bar_half_lengths(fig.axes[0])  # dt_safety, mu_s
        self.assertEqual(len(halves), 4)
        self.assertTrue(all(math.isclose(h, 0.0008) or h == 0 for h in halves), halves)
        self.assertIn("rotational inertia scale", fig.axes[3 * 4 + 1].get_xlabel() +
                      " ".join(fig.axes[i].get_xlabel() for i in range(len(fig.axes))))

    def test_preparation_bars_with_and_without_scatter(self):
        cols = [(k, "", axis(v, b), axis(v, b)) for k, v, b in
                (("/numerics/dt_safety", [0.05, 0.15, 0.3], 0.05),
                 ("/numerics/skin", [0.2, 0.4, 0.8], 0.8),
                 ("/numerics/servo_gain", [0.5, 1.5, 4.5], 4.5))]
        fig = figures.preparation_figure(cols, REFERENCE, self.path("p.png"))
        self.check_readable(fig)
        halves = sorted(set(round(h, 6) for h in bar_half_lengths(fig.axes[0])))
        self.assertEqual(halves, [0.012, 0.04])  # 2 sem, 2 sqrt(sem^2 + scatter^2) as given

    def test_velocity_marks_a_far_point_at_the_edge(self):
        pts = []
        for i, (inertial, d) in enumerate(((9e-5, 0), (1.1e-3, 0.003), (4e-3, -0.006),
                                           (1.6e-2, -0.018), (6.4e-2, 0.23))):
            r = point(inertial, d, 0.002, 1e9 / (i + 1))
            r.update(inertial_number=inertial, sigma_n_rel_error=0.01 * i,
                     energy_balance_error=1e-6 * (i + 1))
            for m in MEASURES:
                r["d_" + m] = d
            pts.append(r)
        fig = figures.velocity_figure([("0.15, 1.5", pts), ("0.15, 4.5", pts[1:3])], self.path("v.png"))
        self.check_readable(fig)
        ax = fig.axes[0]
        self.assertLess(ax.get_ylim()[1], 0.23)
        self.assertIn("+0.23", texts(fig))

    def test_size_and_balance(self):
        scale = [{"particles": n, **{m + "_mean": 0.70 + 0.5 / math.sqrt(n) for m in MEASURES},
                  **{m + "_sem": 0.004 for m in MEASURES}} for n in (525, 1750, 4375, 8750, 17500)]
        rng = np.random.default_rng(1)
        seeds = [(n, [{"particles": n, **{m + "_mean": 0.7 + rng.normal(0, 1 / math.sqrt(n))
                                          for m in MEASURES},
                       **{m + "_sem": 0.006 for m in MEASURES}} for _ in range(4)])
                 for n in (525, 1750)]
        fig = figures.size_figure(scale, seeds, lambda n, m: 0.6 / math.sqrt(n), self.path("s.png"))
        self.check_readable(fig)
        fig = figures.balance_figure([("viscous damping ratio 0.1", {0.05: 4e-8, 0.15: 3e-7, 0.3: 1.3e-6}),
                                      ("viscous damping ratio 0", {0.05: 5e-8, 0.15: 5e-7, 0.3: 1.7e-6})],
                                     self.path("b.png"))
        self.check_readable(fig)

    def test_collision_check_sees_colliding_tick_labels(self):
        fig, ax = figures.plt.subplots(figsize=(1.2, 1))
        ax.set_xticks([1, 1.01], ["first label", "second label"])
        ax.set_xlim(0, 2)
        fig.canvas.draw()
        self.assertEqual(figures.overlapping_texts(fig), [("first label", "second label")])

    def test_every_caption_says_what_its_bars_are(self):
        for name in figures.CAPTIONS:
            _, _, text = figures.caption(name, sem2=0.01)
            self.assertRegex(text, r"2 sigma|no error bars")


if __name__ == "__main__":
    unittest.main()
