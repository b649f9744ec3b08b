"""The figure scripts end to end on fixture stores: every figure and table of `make paper`, what a store lacks
said rather than failed, tracked files never overwritten without --force, exit 2 for a file they cannot read, and
the speed-accuracy chart's Pareto panel (cheapest inside the scatter; no label over another)."""
import csv
import io
import os
import subprocess
import unittest

import h5py

import helpers

PAPER_FIGURES = ["fig3_front", "fig4_runout_vs_a", "fig5_fines", "fig6_deposits_height", "fig7_deposits_fragments",
                 "fig8_grain_size", "fig9_runout_vs_phi", "phi_vs_bo", "bo_c"]
PAPER_TABLES = ["table2", "table4", "fits", "fines_exponents", "bo_c"]


def read(path):
    with open(path, "rb") as f:
        return f.read()


class Paper(helpers.TempDir, unittest.TestCase):
    def test_every_figure_and_table_from_the_store_alone(self):
        store = helpers.small_store(self.tmp, a_values=(0.61, 2.74, 8.0, 16.1), bo_values=(0, 10, 30, 80))
        out = os.path.join(self.tmp, "paper")
        p = helpers.run_script("paper.py", store, "--out", out, "--boot", "30")
        self.assertEqual(p.returncode, 0, p.stderr)
        for stem in PAPER_FIGURES:
            for ext in ("png", "pdf"):
                path = os.path.join(out, f"{stem}.{ext}")
                self.assertTrue(os.path.getsize(path) > 1000, path)
        with open(os.path.join(out, "fig4_runout_vs_a.pdf"), "rb") as f:
            self.assertEqual(f.read(5), b"%PDF-")
        for t in PAPER_TABLES:
            self.assertTrue(os.path.exists(os.path.join(out, f"{t}.csv")), t)
        with open(os.path.join(out, "tables.md")) as f:
            md = f.read()
        self.assertIn("sigma_T", md)
        self.assertIn("| 16.1 |", md)            # Table 2 has a row for a = 16.1, with the paper's 25 m beside it
        with open(os.path.join(out, "fits.csv")) as f:
            fits_csv = f.read().splitlines()
        self.assertEqual(fits_csv[0].split(",")[:3], ["law", "parameter", "value"])
        self.assertTrue(any(",gamma," in line for line in fits_csv))
        self.assertIn("Fig. 5", md)
        with open(os.path.join(out, "bo_c.csv")) as f:
            bo_c = f.read()
        self.assertIn("0.61,150,30,80", bo_c)   # the fixture's a = 0.61 columns stand above Bo 43: collapsed at 30, stood at 80

    def test_a_store_lacking_points_says_so_and_still_draws(self):
        store = helpers.small_store(self.tmp, a_values=(0.61, 8.0), bo_values=(0, 10, 30))
        out = os.path.join(self.tmp, "paper")
        p = helpers.run_script("paper.py", store, "--out", out, "--boot", "20", "--formats", "png")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("fig3: no run at a = 16.1", p.stdout)
        self.assertIn("fig5: no collapsed brittle run at a = 16.1", p.stdout)
        self.assertIn("fig7_deposits_fragments: ", p.stdout)
        self.assertIn("fig4: no fit for a <= 3", p.stdout)     # one a on that side
        for stem in PAPER_FIGURES:
            self.assertTrue(os.path.exists(os.path.join(out, f"{stem}.png")), stem)

    def test_a_store_of_standing_columns_only_still_draws(self):
        # as a real store early in a campaign: every finished run stood (eta ~ 0.004, no Phi), nothing on a log axis
        store = helpers.small_store(self.tmp, a_values=(0.61,), bo_values=(80, 100), extra_seeds=())
        out = os.path.join(self.tmp, "paper")
        p = helpers.run_script("paper.py", store, "--out", out, "--boot", "10", "--formats", "png")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertNotIn("Traceback", p.stderr)
        self.assertIn("fig4: no fit for a <= 3", p.stdout)
        self.assertIn("fig9: no fit", p.stdout)
        for stem in PAPER_FIGURES:
            self.assertTrue(os.path.exists(os.path.join(out, f"{stem}.png")), stem)
        with open(os.path.join(out, "bo_c.csv")) as f:
            self.assertIn("0.61,150,,80", f.read())      # stood at every Bo run: Bo_c <= 80

    def test_bad_files_exit_2_with_the_file_named(self):
        junk = os.path.join(self.tmp, "junk.h5")
        with open(junk, "w") as f:
            f.write("junk")
        foreign = os.path.join(self.tmp, "foreign.h5")
        with h5py.File(foreign, "w") as f:
            f["x"] = 1
        out = os.path.join(self.tmp, "o")
        for script, args in (("paper.py", [os.path.join(self.tmp, "missing.h5"), "--out", out]),
                             ("paper.py", [junk, "--out", out]),
                             ("figures.py", ["--store", foreign, "--out", out]),
                             ("figures.py", ["--run", junk, "--out", out]),
                             ("speed_accuracy.py", [junk, "--out", out])):
            p = helpers.run_script(script, *args)
            self.assertEqual(p.returncode, 2, (script, args, p.stderr))
            self.assertNotIn("Traceback", p.stderr)
            self.assertIn(args[0] if script != "figures.py" else args[1], p.stderr)
        self.assertFalse(os.path.exists(out))


class TrackedFiles(helpers.TempDir, unittest.TestCase):
    def test_tracked_files_are_kept_unless_forced(self):
        repo = os.path.join(self.tmp, "repo")
        figs = os.path.join(repo, "figs")
        os.makedirs(figs)
        git = ["git", "-C", repo, "-c", "user.name=t", "-c", "user.email=t@t"]
        subprocess.run(["git", "init", "-q", repo], check=True)
        tracked = os.path.join(figs, "fig8_grain_size.png")
        with open(tracked, "wb") as f:
            f.write(b"tracked")
        subprocess.run(git + ["add", "figs/fig8_grain_size.png"], check=True)
        subprocess.run(git + ["commit", "-q", "-m", "x"], check=True)
        store = helpers.small_store(self.tmp, a_values=(2.74,), bo_values=(0, 30))
        p = helpers.run_script("figures.py", "--store", store, "--out", figs, "--run-id", "fixture000",
                               "--formats", "png")
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("tracked by git", p.stderr)
        self.assertIn("FORCE=1", p.stderr)
        self.assertEqual(read(tracked), b"tracked")
        self.assertEqual(os.listdir(figs), ["fig8_grain_size.png"])    # nothing else written either
        p = helpers.run_script("figures.py", "--store", store, "--out", figs, "--force", "--run-id",
                               "fixture000", "--formats", "png")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertNotEqual(read(tracked), b"tracked")
        self.assertTrue(os.path.exists(os.path.join(figs, "fig4_runout_vs_a.png")))


class SpeedAccuracy(helpers.TempDir, unittest.TestCase):
    def test_pareto_panel_marks_the_cheapest_inside_and_no_label_overlaps(self):
        import speed_accuracy
        import talus
        from label_placement import overlaps
        store = os.path.join(self.tmp, "conv.h5")
        helpers.make_fixture.convergence(store, os.path.join(helpers.ROOT, "docs", "performance.md"))
        with talus.open(store) as st:
            groups, ref = speed_accuracy.collect(st.runs(), st.campaign_text)
        rows = speed_accuracy.summarise(groups)
        settings, cheapest, frontier = speed_accuracy.pareto_settings(rows)
        self.assertEqual(cheapest, ["dt_factor 0.05"])      # docs/performance.md: fidelity fast = dt_factor 0.05
        self.assertFalse(settings["dt_factor 0.05, kn 1e+09"][2])   # cheaper, but outside the scatter
        self.assertFalse(settings["dt_factor 0.08"][2])            # a seed failed
        self.assertNotIn("dt_factor 0.1", settings)                # every run failed: nothing to draw
        fig, texts, _ = speed_accuracy.draw(rows)
        for panel in texts:
            self.assertEqual(overlaps(panel), [], [t.get_text() for t in panel])
        self.assertIn("dt_factor 0.05", [t.get_text() for t in texts[-1]])
        p = helpers.run_script("speed_accuracy.py", store, "--out", os.path.join(self.tmp, "sa"))
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("cheapest inside the seed scatter at every Bo: dt_factor 0.05", p.stdout)
        for ext in ("png", "pdf"):
            self.assertTrue(os.path.exists(os.path.join(self.tmp, "sa", f"speed_accuracy.{ext}")))


if __name__ == "__main__":
    unittest.main()


# --- on stores that the talus binary wrote in the test ----------------------------------------------------------

TALUS = os.environ.get("TALUS_BIN") or os.path.join(helpers.ROOT, "build", "study", "talus")
# The head of a tiny campaign (tests/study/tiny_campaign.hpp): a coarse step and a loose rest, ~1 s a run.
TINY_HEAD = """name: {name}
defaults:
  particles: 100
  dt_factor: 0.03
  settle_rest_velocity: 0.01
  rest_velocity: 0.05
  quiet_tff: 1
  max_tff: 30
"""


def talus_run(directory, name, grid, extra=""):
    """Runs a tiny campaign with `talus run` in `directory`; returns its store and the CSV of its summary."""
    os.makedirs(directory, exist_ok=True)
    campaign = os.path.join(directory, "c.yaml")
    with open(campaign, "w") as f:
        f.write(TINY_HEAD.format(name=name) + extra + "grid:\n" + grid)
    store = os.path.join(directory, "s.h5")
    p = subprocess.run([TALUS, "run", campaign, "--store", store, "--jobs", "2", "--threads", "1",
                        "--checkpoint-minutes", "0"], capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        raise RuntimeError(f"talus run {campaign}: {p.returncode}\n{p.stderr}")
    summary = os.path.join(directory, "summary.csv")
    with open(summary, "w") as f:
        subprocess.run([TALUS, "summary", store, "--format", "csv"], stdout=f, stderr=subprocess.DEVNULL, check=True)
    return store, summary


@unittest.skipUnless(os.access(TALUS, os.X_OK), f"no talus binary at {TALUS} (set TALUS_BIN)")
class FromTalusRun(unittest.TestCase):
    """The paper's figures, fits and numbers on stores written by `talus run` here: a small grid (a = 0.61, 2.74,
    16.1 at Bo = 0 and 2: every figure has its runs), a column of a = 0.61 at Bo = 8 run as a campaign of its own
    (it stands: only its summary CSV is given, as docs/paper/late-summary.csv is), and a held column that stands."""

    @classmethod
    def setUpClass(cls):
        import tempfile
        cls._tmp = tempfile.TemporaryDirectory(prefix="talus-fig-")
        cls.tmp = cls._tmp.name
        cls.store, cls.csv = talus_run(os.path.join(cls.tmp, "grid"), "figs-grid", "  a: [0.61, 2.74, 16.1]\n"
                                       "  bo: [0, 2]\n")
        cls.extra_store, cls.extra_csv = talus_run(os.path.join(cls.tmp, "extra"), "figs-extra",
                                                   "  a: [0.61]\n  bo: [8]\n")
        cls.held_store, _ = talus_run(os.path.join(cls.tmp, "held"), "figs-held", "  bo: [20]\n", "  hold_tff: 4\n")

    @classmethod
    def tearDownClass(cls):
        cls._tmp.cleanup()

    def test_the_extra_column_stood(self):   # what the other tests lean on
        import sources
        (r,) = sources.read_summary_csv(self.extra_csv)
        self.assertEqual(r.status, "stable")

    def test_every_figure_from_a_store_and_a_csv_and_every_run_counts(self):
        out = os.path.join(self.tmp, "paper")
        p = helpers.run_script("paper.py", self.store, self.extra_csv, "--out", out, "--boot", "20")
        self.assertEqual(p.returncode, 0, p.stderr)
        for stem in PAPER_FIGURES + ["energy_shares"]:
            for ext in ("png", "pdf"):
                self.assertGreater(os.path.getsize(os.path.join(out, f"{stem}.{ext}")), 1000, stem)
        with open(os.path.join(out, "bo_c.csv")) as f:
            bo_c = f.read()
        self.assertIn("0.61,100,2,8", bo_c)           # the CSV's column that stood closes the bracket: (2, 8]
        with open(os.path.join(out, "fragmentation_fits.csv")) as f:
            fits_csv = f.read()
        for name in ("a <= 3.2", "a >= 8", "gamma = gamma1 a^delta", "without the Bo = 0 points", "eq. 8 as eta0"):
            self.assertIn(name, fits_csv)
        p = helpers.run_script("paper.py", self.store, "--out", os.path.join(self.tmp, "alone"), "--boot", "5",
                               "--formats", "png")
        with open(os.path.join(self.tmp, "alone", "bo_c.csv")) as f:
            self.assertIn("0.61,100,2,none in the grid", f.read())   # the same store alone: open above

    def test_summaries_alone_redraw_the_grid_figures_and_say_what_needs_a_store(self):
        out = os.path.join(self.tmp, "csv")
        p = helpers.run_script("paper.py", self.csv, self.extra_csv, "--out", out, "--boot", "10", "--formats", "png")
        self.assertEqual(p.returncode, 0, p.stderr)
        for stem in ("fig4_runout_vs_a", "fig9_runout_vs_phi", "phi_vs_bo", "bo_c"):
            self.assertTrue(os.path.exists(os.path.join(out, stem + ".png")), stem)
        self.assertFalse(os.path.exists(os.path.join(out, "fig5_fines.png")))
        self.assertIn("need a store", p.stdout)
        # the same fits from the CSV as from the store it was written from
        with open(os.path.join(out, "fits.csv")) as f:
            from_csv = f.read()
        p = helpers.run_script("paper.py", self.store, self.extra_csv, "--out", os.path.join(self.tmp, "st"),
                               "--boot", "10", "--formats", "png")
        with open(os.path.join(self.tmp, "st", "fits.csv")) as f:
            from_store = f.read()
        a, b = (list(csv.reader(io.StringIO(t))) for t in (from_csv, from_store))
        self.assertEqual(len(a), len(b))
        self.assertEqual(a[0], b[0])
        # the same numbers: to the tolerance at which the non-linear fit stops (it starts from the same guesses,
        # but the runs come in another order), and the bootstrap left out (it draws the columns in that order)
        for ra, rb in zip(a[1:], b[1:]):
            self.assertEqual(ra[:2], rb[:2])
            for x, y in zip(ra[2:4], rb[2:4]):   # value and se
                if x and y:
                    self.assertAlmostEqual(float(x), float(y), delta=1e-4 * max(1.0, abs(float(y))))

    def test_energy_shares_sum_to_the_budget_and_the_summary_estimate_is_near(self):
        import energy_shares
        import sources
        with sources.Runs([self.store]) as src:
            rows = energy_shares.table(src.runs)
        self.assertEqual(len(rows), 6)
        col = energy_shares.COLUMNS.index
        for row in rows:
            # the six terms over E_p(0) sum to total(0)/E_p(0) within the budget's closure
            self.assertLessEqual(abs(row[col("sum")] - row[col("initial")]), row[col("energy_closure")] * 1.001 + 1e-12)
            if row[col("bo")] == 0:
                self.assertEqual(row[col("broken")], 0.0)
            else:
                self.assertGreater(row[col("broken")], 0.0)
        est = {r.run_id: energy_shares.estimated_broken_share(r) for r in sources.read_summary_csv(self.csv)}
        for row in rows:
            if row[col("bo")] > 0:
                self.assertAlmostEqual(est[row[0]] / row[col("broken")], 1.0, delta=0.1)
        p = helpers.run_script("energy_shares.py", self.csv, "--out", os.path.join(self.tmp, "e"))
        self.assertEqual(p.returncode, 1)            # a summary has no series: said, nothing written
        self.assertIn("no finished run with an energy budget", p.stderr)

    def test_fig5_draws_the_papers_guides_and_each_fit_over_its_own_range(self):
        import numpy as np
        import talus
        import time_series
        with talus.open(self.store) as st:
            runs = [r for r in st.runs() if abs(r.param("a") - 16.1) < 1e-9]
            fig, found = time_series.fig_fines(runs, "a = 16.1")
            self.assertTrue(found)
            ax = fig.axes[0]
            slopes = []
            for line in ax.get_lines():
                x, y = (np.asarray(v, dtype=float) for v in line.get_data())
                if len(x) > 2 and line.get_linewidth() > 2:                     # the guides
                    slopes.append(round(float(np.polyfit(np.log(x), np.log(y), 1)[0]), 6))
            self.assertEqual(sorted(slopes), [0.2, 2.7])
            ranges = []
            for r, e in found:
                t, y = time_series._fines_curve(r)
                rr = time_series._fit_ranges(t, y, e)
                ranges += [rr["p1"], rr["p2"]]
            dashed = [ln for ln in ax.get_lines() if ln.get_linestyle() == "--"]
            self.assertTrue(dashed)
            for ln in dashed:     # each fit line lies inside the range its exponent was fitted over
                x = np.asarray(ln.get_xdata(), dtype=float)
                self.assertTrue(any(lo - 1e-12 <= x.min() and x.max() <= hi + 1e-12 for lo, hi in ranges),
                                (x.min(), x.max(), ranges))
            t_ends = [time_series._fines_curve(r)[0][-1] for r, _ in found]
            self.assertTrue(all(rr[1] <= te for rr, te in zip(ranges[1::2], t_ends)))

    def test_fig9_draws_no_band_for_a_fit_of_too_few_columns(self):
        import paper_fits
        import runout
        import sources
        with sources.Runs([self.csv]) as src:
            runs = src.runs
            variants = paper_fits.variants(runs, n_boot=24)   # a band needs 20 replicates
            self.assertEqual(variants["every a (reported)"].columns, 3)   # fewer than a bootstrap can say anything of
            self.assertEqual(variants["a <= 3.2"].columns, 2)

            def bands():     # fill_between's polygons on the left panel
                from matplotlib.collections import PolyCollection
                fig, _ = runout.fig_runout_vs_phi(runs, variants)
                return sum(isinstance(c, PolyCollection) for c in fig.axes[0].collections)
            self.assertEqual(bands(), 0)
            saved = paper_fits.MIN_BOOT_COLUMNS
            try:
                paper_fits.MIN_BOOT_COLUMNS = 1                      # the same fits, each bootstrap trusted
                self.assertGreaterEqual(bands(), 1)                  # so the check above can see a band
            finally:
                paper_fits.MIN_BOOT_COLUMNS = saved

    def test_stood_columns_are_stacked_one_per_point(self):
        import numpy as np
        import runout
        import sources
        with sources.Runs([self.csv, self.extra_csv, self.extra_csv]) as src:
            fig = runout.fig_phi_vs_bo(src.runs)
        ax = fig.axes[0]
        opened = [ln for ln in ax.get_lines() if ln.get_markerfacecolor() in ("white", (1, 1, 1, 1))]
        spots = [(float(np.asarray(ln.get_xdata())[0]), float(np.asarray(ln.get_ydata())[0])) for ln in opened]
        self.assertEqual(len(spots), 1)              # the one column that stood, once (its CSV given twice)
        items = [(8.0, "k", "o"), (8.0, "k", "s"), (8.0, "k", "^"), (10.0, "k", "o")]
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots()
        runout.mark_stable(ax, items)
        ys = [float(np.asarray(ln.get_ydata())[0]) for ln in ax.get_lines()]
        self.assertEqual(len(set(zip([i[0] for i in items], ys))), 4)   # none on another

    def test_paper_numbers_prints_every_section_from_store_and_csv(self):
        p = helpers.run_script("paper_numbers.py", self.store, self.extra_csv, "--boot", "10")
        self.assertEqual(p.returncode, 0, p.stderr)
        for head in ("## Table 2", "## Fig. 4 and eq. 8", "## Fig. 9 and eq. 10", "## N = 2 000 against N = 10 000",
                     "## Bo_c(a)", "## Fig. 5", "## Energy"):
            self.assertIn(head, p.stdout)
        self.assertIn("a = 0.61 (N 100, seeds 1): Bo_c in (2, 8]", p.stdout)
        self.assertIn("measured, 3 brittle runs with series", p.stdout)
        self.assertIn("N = 2000, a = 2.74, 10 collapsed runs on 3 columns", p.stdout)   # docs/validation.md's table

    def test_stop_rule_tail_says_why_a_panel_is_empty_and_titles_what_is_drawn(self):
        import stop_rule_tail
        runs = stop_rule_tail.load(self.held_store)
        self.assertEqual([r["status"] for r in runs], ["stable"])
        fig = stop_rule_tail.figure(runs)
        phi_ax = fig.axes[2]
        self.assertEqual(len(phi_ax.get_lines()), 0)
        self.assertIn("undefined", " ".join(t.get_text() for t in phi_ax.texts))
        title = fig.axes[0].get_title(loc="left")
        self.assertIn("1 held run(s)", title)
        if not any(r["rules"] for r in runs):
            self.assertNotIn("markers", title)
        dotted = [ln for ax in fig.axes for ln in ax.get_lines() if ln.get_linestyle() == ":"]
        self.assertEqual(bool(dotted), "dotted" in title)


class BenchScaling(helpers.TempDir, unittest.TestCase):
    """bench/scaling.sh on a tiny column with the talus binary (TALUS_BIN), and analysis/plots/bench_scaling.py
    on the table it writes: every row parsed from `talus bench`'s own output, and a table that is not one refused."""

    def test_the_script_tables_every_size_and_thread_count_and_the_plot_draws_it(self):
        talus = os.environ.get("TALUS_BIN", os.path.join(helpers.ROOT, "build", "study", "talus"))
        if not os.path.exists(talus):
            self.skipTest("the talus binary is not built")
        env = dict(os.environ, TALUS=talus, NS="40 60", THREADS="1 2", TARGET="4000",
                   CACHE=os.path.join(self.tmp, "cache"), OUT=os.path.join(self.tmp, "bench"))
        p = subprocess.run([os.path.join(helpers.ROOT, "bench", "scaling.sh")], capture_output=True, text=True,
                           env=env, timeout=600)
        self.assertEqual(p.returncode, 0, p.stderr + p.stdout)
        table = os.path.join(self.tmp, "bench", "scaling.tsv")
        with open(table, newline="") as f:
            rows = list(csv.DictReader(f, delimiter="\t"))
        self.assertEqual([(r["N"], r["threads"]) for r in rows], [("40", "1"), ("40", "2"), ("60", "1"), ("60", "2")])
        for r in rows:
            self.assertGreater(float(r["particle_steps_per_s"]), 0, r)
            self.assertGreater(float(r["pairs_per_grain"]), 0, r)
            self.assertGreater(int(r["peak_kib"]), 1000, r)
            self.assertIn(r["fits_in"], ("L1", "L2", "L3", "memory"), r)
            self.assertEqual(int(r["steps"]), max(20, 4000 // int(r["N"])), r)
        self.assertNotEqual(rows[0]["settle_s"], "", "the first call of a size settles its column and says so")
        out = os.path.join(self.tmp, "plot")
        p = helpers.run_script("bench_scaling.py", table, "--out", out)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertTrue(os.path.exists(os.path.join(out, "bench_scaling.png")))

    def test_a_table_that_is_not_the_scripts_is_refused(self):
        bad = os.path.join(self.tmp, "bad.tsv")
        with open(bad, "w") as f:
            f.write("N\tthreads\n1000\t1\n")
        p = helpers.run_script("bench_scaling.py", bad, "--out", self.tmp)
        self.assertEqual(p.returncode, 2)
        self.assertIn("not a table of bench/scaling.sh", p.stderr)
