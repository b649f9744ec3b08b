"""The figure scripts end to end on fixture stores: every figure and table of `make paper`, what a store lacks
said rather than failed, tracked files never overwritten without --force, exit 2 for a file they cannot read, and
the speed-accuracy chart's Pareto panel (cheapest inside the scatter; no label over another)."""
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
