"""python/talus/fits.py and grid.py: the laws come back from data made with them, only collapsed runs are fitted,
the bootstrap draws whole settled columns, and Bo_c is bracketed by the runs that stood."""
import unittest

import numpy as np

import helpers  # noqa: F401  (paths)
from talus import fits, grid


class FakeRun:
    def __init__(self, a, bo, eta, phi=np.nan, seed=1, status="done", n=2000):
        self.params = dict(a=a, bo=bo, seed=seed, particles=n)
        self.scalars = dict(a=a, eta=eta, phi=phi)
        self.status = status
        self.column = (n, a, seed)

    def param(self, k, d=np.nan):
        return self.params.get(k, d)

    def scalar(self, k, d=np.nan):
        return self.scalars.get(k, d)


def law_runs(noise=0.0, seeds=(1, 2, 3), rng=None):
    """Bo = 0 runs on eta0 = 2.5 a (a <= 3) and 3.6 a^0.7 (a >= 3), brittle runs on 0.4 + 0.6 Phi^3.2; a column's
    noise multiplies all its runs (they share the settled column)."""
    rng = rng or np.random.default_rng(1)
    runs = []
    for a in (0.43, 0.61, 0.96, 2.74, 3.18, 8.0, 16.1):
        for seed in seeds:
            f = 1 + noise * rng.standard_normal()
            eta0 = (2.5 * a if a <= 3 else 3.6 * a ** 0.7) * f
            runs.append(FakeRun(a, 0, eta0, 1.0, seed))
            for bo, phi in ((10, 0.9), (20, 0.7), (30, 0.55), (50, 0.35), (80, 0.2)):
                runs.append(FakeRun(a, bo, eta0 * (0.4 + 0.6 * phi ** 3.2), phi, seed))
    return runs


class Laws(unittest.TestCase):
    def test_power_law_exact_and_its_errors_cover_the_truth(self):
        a = np.array([0.5, 1, 2, 4, 8.0])
        f = fits.fit_power_law(a, 3.0 * a ** 0.7)
        self.assertAlmostEqual(f.k, 3.0, places=10)
        self.assertAlmostEqual(f.n, 0.7, places=10)
        rng = np.random.default_rng(3)
        covered = 0
        for _ in range(200):
            y = 3.0 * a ** 0.7 * np.exp(0.05 * rng.standard_normal(len(a)))
            g = fits.fit_power_law(a, y)
            covered += abs(g.n - 0.7) <= 2 * g.n_se
        self.assertGreater(covered, 160)   # ~2 sigma of a Student t with 3 dof covers ~86 %
        with self.assertRaises(ValueError):
            fits.fit_power_law([1, 1], [2, 2])
        self.assertTrue(np.isnan(fits.fit_power_law([1, 2], [1, 3]).n_se))  # two points: no scatter to judge by

    def test_both_branches_and_the_fragmentation_law_come_back(self):
        runs = law_runs()
        r = fits.runout_law(runs, n_boot=50)
        self.assertAlmostEqual(r["low"].k, 2.5, places=6)
        self.assertAlmostEqual(r["low"].n, 1.0, places=6)
        self.assertAlmostEqual(r["high"].k, 3.6, places=6)
        self.assertAlmostEqual(r["high"].n, 0.7, places=6)
        g = fits.fragmentation_law(runs, n_boot=50)
        np.testing.assert_allclose(g.params, [0.4, 0.6, 3.2], atol=1e-4)

    def test_only_collapsed_runs_are_fitted(self):
        runs = law_runs()
        runs += [FakeRun(1.0, 0, 0.004, np.nan, 9, "stable"), FakeRun(5.0, 0, 0.004, np.nan, 9, "stable"),
                 FakeRun(1.5, 0, 50.0, 1.0, 9, "failed"), FakeRun(2.74, 30, 0.004, 0.01, 9, "stable"),
                 FakeRun(2.74, 30, 99.0, 0.5, 1, "failed")]
        r = fits.runout_law(runs, n_boot=20)
        self.assertAlmostEqual(r["low"].n, 1.0, places=6)
        self.assertAlmostEqual(r["high"].n, 0.7, places=6)
        np.testing.assert_allclose(fits.fragmentation_law(runs, n_boot=20).params, [0.4, 0.6, 3.2], atol=1e-4)

    def test_too_few_runs_give_a_reason_not_an_exception(self):
        runs = [FakeRun(1.0, 0, 2.5), FakeRun(1.0, 10, 2.0, 0.8)]
        r = fits.runout_law(runs)
        self.assertIsInstance(r["low"], str)
        self.assertIn("a <= 3", r["low"])
        self.assertIsInstance(fits.fragmentation_law(runs), str)


class Bootstrap(unittest.TestCase):
    def test_a_replicate_is_made_of_whole_columns(self):
        runs = law_runs()
        by_col = {}
        for r in runs:
            by_col.setdefault(r.column, []).append(r)
        for rep in fits._draws(runs, 20, seed=5):
            self.assertEqual(len(rep), len(runs))     # every column has the same number of runs here
            counts = {}
            for r in rep:
                counts[r.column] = counts.get(r.column, 0) + 1
            for col, c in counts.items():
                self.assertEqual(c % len(by_col[col]), 0)   # drawn k times: all its runs k times

    def test_column_noise_shows_in_the_bootstrap_and_eta0_error_enters_the_ratio(self):
        exact = fits.fragmentation_law(law_runs(), n_boot=60)
        self.assertLess(np.nanmax(exact.boot_sd), 1e-6)     # every column on the law: nothing to scatter
        # noise only in each column's Bo = 0 run (its eta0): every ratio of that column moves with it
        rng = np.random.default_rng(2)
        runs = law_runs()
        for r in runs:
            if r.params["bo"] == 0:
                r.scalars["eta"] *= 1 + 0.05 * rng.standard_normal()
        noisy = fits.fragmentation_law(runs, n_boot=200)
        self.assertGreater(noisy.boot_sd[0], 1e-3)
        self.assertLess(abs(noisy.alpha - 0.4), 5 * noisy.boot_sd[0] + 0.02)
        r = fits.runout_law(law_runs(noise=0.05), n_boot=200)
        self.assertGreater(r["low"].n_boot, 0.005)
        lo, hi = r["low"].band(np.array([1.0, 2.0]))
        self.assertTrue(np.all(lo < r["low"](np.array([1.0, 2.0]))) and np.all(hi > r["low"](np.array([1.0, 2.0]))))


class Fines(unittest.TestCase):
    def test_both_phase_exponents_come_back(self):
        t = np.logspace(-2, 1.5, 400)
        y = np.where(t < 2, 0.8 * (t / 2) ** 2.7, np.minimum(1.0, 0.8 * (t / 2) ** 0.2))
        e = fits.fines_exponents(t, y)
        self.assertAlmostEqual(e.p1, 2.7, places=6)
        self.assertAlmostEqual(e.p2, 0.2, places=6)
        self.assertGreaterEqual(e.p2_spread, 0.0)
        self.assertAlmostEqual(e.p1_upper, 2.7, places=6)

    def test_a_steep_start_moves_p1_but_not_the_upper_decades(self):
        # the first fines come off at t^6 up to 1 % of eps_inf, the bulk at t^2.7 (as at a = 16.1, N = 10 000)
        t = np.logspace(-1.5, 1.5, 600)
        tb = 2 * (0.01 / 0.8) ** (1 / 2.7)  # where the t^2.7 branch reaches 1 %
        y = np.where(t < tb, 0.01 * (t / tb) ** 6, 0.8 * (t / 2) ** 2.7)
        y = np.where(t < 2, y, np.minimum(1.0, 0.8 * (t / 2) ** 0.2))
        e = fits.fines_exponents(t, y)
        self.assertGreater(e.p1, 3.5)
        self.assertAlmostEqual(e.p1_upper, 2.7, places=6)


class StandingThreshold(unittest.TestCase):
    def test_bo_c_is_bracketed_by_the_last_collapse_and_the_first_stand(self):
        runs = [FakeRun(0.61, bo, 1.0, 0.5) for bo in (0, 10, 20, 30)]
        runs += [FakeRun(0.61, bo, 0.004, status="stable") for bo in (50, 80)]
        runs += [FakeRun(8.0, bo, 3.0, 0.5) for bo in (0, 50, 100)]
        runs += [FakeRun(0.43, bo, 0.004, status="stable") for bo in (10, 20)]
        runs += [FakeRun(0.61, 40, 0.0, status="failed")]
        th = grid.standing_threshold(runs)
        self.assertEqual(th[(0.61, 2000)], (30.0, 50.0))
        self.assertEqual(th[(8.0, 2000)][0], 100.0)
        self.assertTrue(np.isinf(th[(8.0, 2000)][1]))
        self.assertTrue(np.isnan(th[(0.43, 2000)][0]))
        self.assertEqual(th[(0.43, 2000)][1], 10.0)


if __name__ == "__main__":
    unittest.main()


def gamma_of_a_runs(delta, gamma1=2.0, alpha=0.35, seeds=(1, 2)):
    """Runs on eta/eta0 = alpha + (1 - alpha) Phi^(gamma1 a^delta), eta0 = eq. 8 exactly, at the paper's a."""
    runs = []
    for a in (0.43, 0.61, 0.96, 2.74, 3.18, 8.0, 16.1):
        eta0 = 2.5 * a if a <= 3 else 3.6 * a ** 0.7
        g = gamma1 * a ** delta
        for seed in seeds:
            runs.append(FakeRun(a, 0, eta0, 1.0, seed))
            for bo, phi in ((10, 0.92), (20, 0.75), (30, 0.6), (50, 0.42), (80, 0.3), (100, 0.22)):
                phi += 0.003 * seed      # seeds apart, on the law
                runs.append(FakeRun(a, bo, eta0 * (alpha + (1 - alpha) * phi ** g), phi, seed))
    return runs


class PaperFits(unittest.TestCase):
    """analysis/plots/paper_fits.py: eq. 10 per branch, with a term in a, without Bo = 0, with eq. 8 as eta0."""

    def test_a_term_in_a_comes_back_and_the_branches_part(self):
        import paper_fits
        v = paper_fits.variants(gamma_of_a_runs(delta=0.15), n_boot=20)
        g = v["gamma = gamma1 a^delta"].fit
        self.assertAlmostEqual(g.params[3], 0.15, delta=1e-4)
        self.assertAlmostEqual(g.params[2], 2.0, delta=1e-3)
        low, high = v["a <= 3.2"].fit, v["a >= 8"].fit
        self.assertLess(low.gamma, high.gamma)                       # the tall columns bend more
        self.assertEqual({r.param("a") for r in v["a >= 8"].kept}, {8.0, 16.1})
        self.assertEqual(v["a >= 8"].columns, 4)
        flat = paper_fits.variants(gamma_of_a_runs(delta=0.0), n_boot=20)["gamma = gamma1 a^delta"].fit
        self.assertAlmostEqual(flat.params[3], 0.0, delta=1e-4)      # no term in a where the data have none

    def test_the_bo0_points_and_eq8_change_what_is_fitted(self):
        import paper_fits
        runs = gamma_of_a_runs(delta=0.0)
        v = paper_fits.variants(runs, n_boot=10)
        self.assertEqual(v["every a (reported)"].fit.points, len([r for r in runs]))
        self.assertEqual(v["without the Bo = 0 points"].fit.points, len([r for r in runs if r.param("bo") > 0]))
        self.assertTrue(all(r.param("bo") > 0 for r in v["without the Bo = 0 points"].kept))
        # eta0 = eq. 8 exactly here, so both normalisations give the law's own numbers
        for name in ("every a (reported)", "eq. 8 as eta0"):
            self.assertAlmostEqual(v[name].fit.gamma, 2.0, delta=1e-3)
        # with eta0 10 % above eq. 8 the eq. 8 variant sees the ratio rise by 10 % (alpha + beta = 1.1)
        for r in runs:
            r.scalars["eta"] *= 1.1
        f = paper_fits.variants(runs, n_boot=10)["eq. 8 as eta0"].fit
        self.assertAlmostEqual(f.alpha + f.beta, 1.1, delta=1e-3)

    def test_the_bootstrap_draws_columns(self):
        import paper_fits
        v = paper_fits.fit_variant(gamma_of_a_runs(delta=0.1), paper_fits.Variant("x", "own", True, (0, np.inf)),
                                   kind="law", n_boot=15)
        self.assertEqual(v.columns, 14)
        self.assertEqual(len(v.fit.boot) + v.fit.dropped, 15)
        self.assertGreater(np.std(v.fit.boot[:, 2]), 0)


class ColumnResiduals(unittest.TestCase):
    def test_a_column_set_apart_shows_in_its_mean_residual(self):
        import paper_fits
        runs = gamma_of_a_runs(delta=0.0)
        for r in runs:                                   # seed 2 at a = 0.61 runs out 5 % of eta0 farther
            if r.param("a") == 0.61 and r.param("seed") == 2 and r.param("bo") > 0:
                r.scalars["eta"] += 0.05 * 2.5 * 0.61
        fit = paper_fits.variants(runs, n_boot=2)["every a (reported)"].fit
        res = paper_fits.column_residuals(fit, runs)
        self.assertEqual(len(res), 14)                   # 7 a x 2 seeds
        self.assertAlmostEqual(res[(0.61, 2)] - res[(0.61, 1)], 0.05, delta=0.002)
        self.assertLess(abs(res[(2.74, 2)] - res[(2.74, 1)]), 0.002)


class ValidationTable(unittest.TestCase):
    def test_the_n2000_runs_are_read_from_docs_validation_md(self):
        import os
        import paper_numbers
        runs = paper_numbers.validation_runs(os.path.join(helpers.ROOT, "docs", "validation.md"))
        self.assertEqual(len(runs), 15)                      # 5 Bo x 3 seeds; the Bo = 80 rows listed twice, once
        self.assertEqual(sum(r.status == "done" for r in runs), 10)
        self.assertEqual({r.param("particles") for r in runs}, {2000})
        self.assertEqual(len({r.column for r in runs}), 3)
