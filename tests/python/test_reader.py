"""python/talus reads a store and a run file: the summary as a DataFrame, arrays and snapshots lazily, and a clear
StoreError for a file it cannot use."""
import os
import unittest

import h5py
import numpy as np

import helpers
import talus


class Reader(helpers.TempDir, unittest.TestCase):
    def setUp(self):
        super().setUp()
        self.store = helpers.small_store(self.tmp)

    def test_summary_is_a_dataframe_of_every_run(self):
        df = talus.summary(self.store)
        with h5py.File(self.store) as f:
            n = len(f["runs"])
            rows = int(f["summary"].attrs["rows"])
        self.assertEqual(len(df), rows)
        self.assertEqual(len(df), n)
        self.assertEqual(list(df.columns[:6]), ["run_id", "status", "bo", "a_target", "a", "particles"])
        self.assertEqual(set(df.status), {"done", "stable", "failed"})
        self.assertEqual(df.run_id.dtype, object)
        self.assertTrue(np.issubdtype(df.eta.dtype, np.floating))

    def test_summary_of_a_store_without_summary_is_built_from_runs(self):
        with h5py.File(self.store, "a") as f:
            del f["summary"]
        df = talus.summary(self.store)
        self.assertEqual(len(df), len(talus.open(self.store).run_ids))
        self.assertIn("settle_id", df.columns)

    def test_arrays_are_read_when_asked_for(self):
        with talus.open(self.store) as st:
            run = st.runs("done")[0]
            self.assertEqual(run.series._cache, {})
            self.assertEqual(run.deposit._cache, {})
            self.assertGreater(run.deposit.size("x"), 0)
            self.assertEqual(run.deposit._cache, {})     # size() does not read
            t = run.series["t"]
            self.assertEqual(list(run.series._cache), ["t"])
            with h5py.File(self.store) as f:
                np.testing.assert_array_equal(t, f["runs"][run.run_id]["series/t"][()])
            self.assertEqual(run.grain["s"].ndim, 1)
            with self.assertRaises(KeyError):
                run.series["no_such_series"]

    def test_snapshots_absent_is_none_and_both_layouts_read(self):
        with h5py.File(self.store, "a") as f:
            ids = sorted(f["runs"])
            stacked = f["runs"][ids[0]].create_group("snapshots")
            stacked["t"] = np.array([0.0, 0.5, 1.0])
            stacked["x"] = np.arange(12.0).reshape(3, 4)
            per = f["runs"][ids[1]].create_group("snapshots")
            for i, t in enumerate((0.0, 2.0)):
                g = per.create_group(f"{i:06d}")
                g.attrs["t"] = t
                g["x"] = np.full(5, float(i))
                g["vx"] = np.full(5, 10.0 + i)
        with talus.open(self.store) as st:
            self.assertIsNone(st.run(ids[2]).snapshots)
            s = st.run(ids[0]).snapshots
            self.assertEqual(len(s), 3)
            np.testing.assert_array_equal(s.times, [0, 0.5, 1])
            np.testing.assert_array_equal(s[1]["x"], [4, 5, 6, 7])
            np.testing.assert_array_equal(s[-1]["x"], [8, 9, 10, 11])
            s2 = st.run(ids[1]).snapshots
            self.assertEqual(len(s2), 2)
            np.testing.assert_array_equal(s2.times, [0, 2])
            self.assertEqual(sorted(s2[1]), ["vx", "x"])
            np.testing.assert_array_equal(s2[1]["vx"], np.full(5, 11.0))
            with self.assertRaises(IndexError):
                s2[2]

    def test_snapshots_at_the_root_of_a_run_file(self):
        path = os.path.join(self.tmp, "run.h5")
        with h5py.File(self.store) as src, h5py.File(path, "w") as dst:
            rid = sorted(src["runs"])[0]
            src.copy(src["runs"][rid], dst.create_group("runs"), name=rid)
            top = dst.create_group("snapshots")
            for i in range(3):
                g = top.create_group(f"{i:06d}")
                g.attrs["t"] = 0.1 * i
                g["position"] = np.full((4, 3), float(i))
        with talus.open(path) as st:
            s = st.run(rid).snapshots
            self.assertEqual(len(s), 3)
            np.testing.assert_allclose(s.times, [0, 0.1, 0.2])
            self.assertEqual(s[2]["position"].shape, (4, 3))
            self.assertEqual(float(s[2]["position"][0, 0]), 2.0)

    def test_a_run_file_reads_like_a_store(self):
        path = os.path.join(self.tmp, "run.h5")
        with h5py.File(self.store) as src, h5py.File(path, "w") as dst:
            dst.attrs["kind"] = "run"
            rid = sorted(src["runs"])[0]
            src.copy(src["runs"][rid], dst.create_group("runs"), name=rid)
        df = talus.summary(path)
        self.assertEqual(len(df), 1)
        self.assertEqual(df.run_id[0], rid)
        with talus.open(path) as st:
            self.assertEqual(st.kind, "run")
            self.assertGreater(len(st.run(rid).series["t"]), 10)

    def test_files_it_cannot_use_raise_store_error_naming_the_file(self):
        missing = os.path.join(self.tmp, "nope.h5")
        text = os.path.join(self.tmp, "text.h5")
        with open(text, "w") as f:
            f.write("not hdf5\n")
        foreign = os.path.join(self.tmp, "foreign.h5")
        with h5py.File(foreign, "w") as f:
            f["x"] = 1
        for path, words in ((missing, "no such file"), (text, "not an HDF5 file"), (foreign, "no /runs group"),
                            (self.tmp, "is a directory")):
            with self.assertRaises(talus.StoreError) as cm:
                talus.summary(path)
            self.assertIn(path, str(cm.exception))
            self.assertIn(words, str(cm.exception))
        with talus.open(self.store) as st, self.assertRaises(talus.StoreError):
            st.run("0000000000000000")


class Docstrings(unittest.TestCase):
    def test_every_public_function_and_class_of_python_talus_has_one(self):
        import ast
        import glob

        missing = []
        for path in sorted(glob.glob(os.path.join(helpers.ROOT, "python", "talus", "*.py"))):
            with open(path) as f:
                tree = ast.parse(f.read())
            scopes = [(tree, "")]  # module level and class bodies; closures inside functions are not public
            while scopes:
                node, prefix = scopes.pop()
                for child in node.body:
                    if isinstance(child, (ast.FunctionDef, ast.ClassDef)) and not child.name.startswith("_"):
                        if ast.get_docstring(child) is None:
                            missing.append(f"{os.path.basename(path)}:{child.lineno} {prefix}{child.name}")
                        if isinstance(child, ast.ClassDef):
                            scopes.append((child, child.name + "."))
        self.assertEqual(missing, [])


class PaperLaws(unittest.TestCase):
    def test_the_paper_laws_and_material_numbers(self):
        np.testing.assert_allclose(talus.eta0_paper([1.0, 3.0, 10.0]), [2.5, 7.5, 3.6 * 10 ** 0.7])
        self.assertAlmostEqual(float(talus.fragmentation_paper(1.0)), 1.0)
        self.assertAlmostEqual(float(talus.fragmentation_paper(0.0)), 0.4)
        # Table 4 of the paper: 0.16, 0.8, 1.6 MPa at Bo = 10, 50, 100 (R0 = 0.5 m, rho_s = 2500, g = 9.81)
        s = talus.laws.tensile_strength(np.array([10, 50, 100]), 0.5, 2500.0, 9.81) / 1e6
        np.testing.assert_allclose(s, [0.16, 0.8, 1.6], rtol=0.03)
        # Table 2: H0 = 65 m gives 1.3 MPa, 403 m 7.9 MPa
        np.testing.assert_allclose(talus.laws.basal_pressure(np.array([65.0, 403.0]), 2500.0, 9.81) / 1e6,
                                   [1.3, 7.9], rtol=0.02)


if __name__ == "__main__":
    unittest.main()
