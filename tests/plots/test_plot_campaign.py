"""scripts/plot-campaign on real query output (fixtures/make-fixtures): axes named with
units from the schemas, every y axis labelled, error bars that are the rows' ci95 with a
caption that says what they are, and no "= None" curve for a campaign that does not sweep
the group column. Run by ctest (tests/plots/CMakeLists.txt) with Debian's python3."""
import importlib.machinery
import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.realpath(__file__))
SCRIPTS = os.path.join(HERE, "..", "..", "scripts")
sys.path.insert(0, SCRIPTS)
import quantity_labels  # noqa: E402


def load_script(name):
    loader = importlib.machinery.SourceFileLoader(name.replace("-", "_"),
                                                  os.path.join(SCRIPTS, name))
    module = importlib.util.module_from_spec(importlib.util.spec_from_loader(loader.name, loader))
    loader.exec_module(module)
    return module


plot_campaign = load_script("plot-campaign")


def rows(name):
    with open(os.path.join(HERE, "fixtures", f"points-{name}.json")) as f:
        return json.load(f)


def all_text(fig):
    """Every piece of text the figure draws: labels, titles, ticks, legends, captions."""
    return [t.get_text() for t in fig.findobj(lambda a: hasattr(a, "get_text"))]


class Labels(unittest.TestCase):
    def test_parameters_and_statistics_are_named_with_their_units(self):
        self.assertEqual(quantity_labels.label("contact.mu_p"), "interparticle friction $\\mu_{p}$")
        self.assertEqual(quantity_labels.label("/loading/shear_velocity"), "shear velocity (m/s)")
        self.assertEqual(quantity_labels.label("loading.normal_stress_kpa"),
                         "normal stress $\\sigma_{n}$ (kPa)")
        self.assertEqual(quantity_labels.label("mu_s_mean"), "slip friction $\\mu_{s}$")
        self.assertEqual(quantity_labels.label("wall_seconds"), "wall time (s)")
        # No title: the column's own name, still with the unit of its description.
        self.assertEqual(quantity_labels.label("energy.dissipated.normal"),
                         "energy.dissipated.normal (J)")


class GridWithOneRunPerPoint(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.rows = rows("grid")
        cls.fig = plot_campaign.draw(cls.rows, "contact.mu_p", "contact.mu_r")

    def test_every_axis_is_named_not_a_column(self):
        for ax in self.fig.axes:
            self.assertEqual(ax.get_xlabel(), "interparticle friction $\\mu_{p}$")
        self.assertEqual([ax.get_ylabel() for ax in self.fig.axes],
                         ["slip friction $\\mu_{s}$", "energy friction $\\mu_{e}$",
                          "dilatancy $\\mu_{d}$"])

    def test_one_labelled_curve_per_group_value(self):
        legend = [t.get_text() for t in self.fig.axes[0].get_legend().get_texts()]
        self.assertEqual(legend, ["rolling friction $\\mu_{r}$ = 0",
                                  "rolling friction $\\mu_{r}$ = 0.4"])

    def test_error_bars_are_the_rows_ci95_and_the_caption_says_so(self):
        ax = self.fig.axes[0]
        half = sorted(round((seg[1][1] - seg[0][1]) / 2, 12)
                      for bars in ax.containers for seg in bars[2][0].get_segments())
        self.assertEqual(half, sorted(round(r["mu_s_ci95"], 12) for r in self.rows))
        self.assertTrue(all(r["ci_basis"] == "within-run" for r in self.rows))
        caption = self.fig.texts[0].get_text()
        self.assertIn("one run per point: 1.96 x that run's own standard error", caption)
        self.assertNotIn("repeats", caption)


class CampaignThatDoesNotSweepTheGroup(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.rows = rows("repeats")
        cls.fig = plot_campaign.draw(cls.rows, "contact.mu_p", "contact.mu_r")

    def test_fixture_is_the_case(self):
        self.assertTrue(all(r.get("contact.mu_r") is None for r in self.rows))

    def test_one_unlabelled_curve_and_no_none(self):
        for ax in self.fig.axes:
            self.assertEqual(len(ax.containers), 1)
            self.assertIsNone(ax.get_legend())
        self.assertFalse([t for t in all_text(self.fig) if "None" in t])

    def test_caption_names_the_repeats(self):
        caption = self.fig.texts[0].get_text()
        self.assertIn("95 % t interval of the mean over the repeats", caption)
        self.assertIn("n = 2 runs per point", caption)


class CommandLine(unittest.TestCase):
    def test_group_none_writes_a_png(self):
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "f.png")
            subprocess.run([sys.executable, os.path.join(SCRIPTS, "plot-campaign"),
                            os.path.join(HERE, "fixtures", "points-grid.json"), "--group", "none",
                            "--out", out], check=True, capture_output=True)
            with open(out, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")


if __name__ == "__main__":
    unittest.main()
