"""analysis/plots/models_creep.py on stores that `talus run` writes here: a tiny column held under the spring and
under the paper's tangential law read literally (docs/physics.md, "Model choices")."""
import math
import os
import sys
import tempfile
import unittest

import helpers
from test_figures import TALUS, talus_run

sys.path.insert(0, os.path.join(helpers.ROOT, "analysis", "plots"))


@unittest.skipUnless(os.access(TALUS, os.X_OK), f"no talus binary at {TALUS} (set TALUS_BIN)")
class ModelsCreep(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls._tmp = tempfile.TemporaryDirectory(prefix="talus-models-")
        cls.tmp = cls._tmp.name
        cls.store, _ = talus_run(os.path.join(cls.tmp, "m"), "models-tiny",
                                 "  bo: [0, 20]\n  tangential_law: [spring, paper]\n", "  hold_tff: 5\n")

    @classmethod
    def tearDownClass(cls):
        cls._tmp.cleanup()

    def test_every_run_is_measured_and_the_quiet_period_follows_the_series(self):
        import models_creep
        import talus
        rows = [models_creep.measure(r) for r in talus.open(self.store).runs()]
        self.assertEqual(sorted((r["law"], r["bo"]) for r in rows),
                         [("paper", 0.0), ("paper", 20.0), ("spring", 0.0), ("spring", 20.0)])
        for r in rows:
            t, front, disp, broken = r["series"]
            self.assertGreaterEqual(r["t_end"], 5.0 - 0.1)      # held 5 tau_ff
            crossed = [ti for ti, d in zip(t, disp) if d >= models_creep.COLLAPSE_DISPLACED]
            if crossed:
                self.assertEqual(r["t_s"], crossed[0])
                self.assertAlmostEqual(r["t_s_dt"], crossed[0] * 0.03)
            else:
                self.assertTrue(math.isnan(r["t_s"]))
            self.assertEqual(r["broken_end"], broken[-1])
        granular = [r for r in rows if r["bo"] == 0]
        self.assertTrue(all(r["t_s"] < r["t_end"] for r in granular))  # a cohesionless column fails
        # The column that bonds hold: still under the spring, its free face creeping under the literal law
        spring, paper = (next(r for r in rows if r["bo"] == 20 and r["law"] == law) for law in ("spring", "paper"))
        self.assertTrue(math.isnan(spring["t_s"]) and math.isnan(paper["t_s"]))
        self.assertGreater(paper["drift"], 10 * abs(spring["drift"]) + 1e-3)

    def test_the_standing_edge_is_bracketed_per_model(self):
        import models_creep
        import talus
        rows = [models_creep.measure(r) for r in talus.open(self.store).runs()]
        b = models_creep.brackets(rows)
        self.assertEqual(b[("spring", "contact", "at_bonding", 0.03)], (0.0, 20.0))   # Bo 0 fails, Bo 20 stands
        self.assertEqual(b[("paper", "contact", "at_bonding", 0.03)], (0.0, 20.0))
        text = models_creep.bracket_lines(rows, [("abc", ("spring", "contact", "after_rest"), 10.0, "why")])
        self.assertIn("| spring | contact | at_bonding | 0.03 | (0, 20] | 2 |", text)
        self.assertIn("Failed: abc (spring, contact, after_rest, Bo 10): why", text)
        one = [r for r in rows if r["bo"] == 0]
        self.assertIn("> 0 (none stood)", models_creep.bracket_lines(one, []))

    def test_the_script_writes_its_table_and_figure(self):
        out = os.path.join(self.tmp, "out")
        p = helpers.run_script("models_creep.py", self.store, "--out", out)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(os.path.join(out, "creep-table.md")) as f:
            table = f.read()
        import re
        self.assertEqual(len(re.findall(r"^\| [0-9a-f]{12} \|", table, re.M)), 4, table)   # one row a run
        self.assertIn("| paper | contact | 20 |", table)
        for ext in ("png", "pdf"):
            self.assertGreater(os.path.getsize(os.path.join(out, "creep." + ext)), 1000)

    def test_a_missing_store_is_refused_with_its_name(self):
        p = helpers.run_script("models_creep.py", os.path.join(self.tmp, "none.h5"), "--out", self.tmp)
        self.assertEqual(p.returncode, 2)
        self.assertIn("none.h5", p.stderr)


if __name__ == "__main__":
    unittest.main()
