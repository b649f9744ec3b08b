"""python/talus on files the `talus` binary writes in the test (not fixtures): pandas on a store that `talus run`
wrote, with done, stable and failed runs; a campaign run's snapshots reached from its store; the seal checked as
study/store/seal.cpp checks it, so that a flipped byte in a run's `eta` attribute raises. Skips when the binary is not
built (TALUS_BIN, set by ctest, or build/study/talus)."""
import io
import os
import subprocess
import sys
import unittest

import h5py
import numpy as np

import helpers
import talus

TALUS = os.environ.get("TALUS_BIN", os.path.join(helpers.ROOT, "build", "study", "talus"))
# A column of 60 grains that collapses in a second (tests/viewers/tiny_run.sh), one that stands (Bo = 2000)
# and one that fails while settling (dt_factor 1 blows up).
CAMPAIGN = """name: mix
defaults: {particles: 60, dt_factor: 0.03, settle_rest_velocity: 0.01, rest_velocity: 0.05, quiet_tff: 1,
           max_tff: 30}
runs:
  - {bo: 2}
  - {bo: 2, snapshots: 3}
  - {bo: 2000, a: 0.5}
  - {dt_factor: 1}
"""
TINY = ["--threads", "1", "--set", "particles=60", "--set", "bo=2", "--set", "dt_factor=0.03", "--set",
        "settle_rest_velocity=0.01", "--set", "rest_velocity=0.05", "--set", "quiet_tff=1", "--set", "max_tff=30"]


def talus_cmd(*args, cwd):
    return subprocess.run([TALUS, *args], capture_output=True, text=True, cwd=cwd, timeout=300)


def tiny_run_file(test, *settings):
    """The path of run.h5 in test.tmp, a tiny collapse that `talus simulate` wrote with these --set settings."""
    path = os.path.join(test.tmp, "run.h5")
    r = talus_cmd("simulate", *TINY, *[x for kv in settings for x in ("--set", kv)], "--out", path, cwd=test.tmp)
    test.assertEqual(r.returncode, 0, r.stderr)
    return path


@unittest.skipUnless(os.access(TALUS, os.X_OK), f"SKIP: no talus binary at {TALUS} (build it: cmake --build build "
                     "--target talus)")
class StoreFromTalusRun(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls._tmp = helpers.tempfile.TemporaryDirectory(prefix="talus-py-run-")
        cls.dir = cls._tmp.name
        with open(os.path.join(cls.dir, "mix.yaml"), "w") as f:
            f.write(CAMPAIGN)
        r = talus_cmd("run", "mix.yaml", "--jobs", "2", cwd=cls.dir)
        assert r.returncode == 1, (r.returncode, r.stdout, r.stderr)  # one run failed, as meant
        cls.store = os.path.join(cls.dir, "results", "mix.h5")

    @classmethod
    def tearDownClass(cls):
        cls._tmp.cleanup()

    def test_summary_is_what_talus_summary_prints(self):
        import pandas as pd

        df = talus.summary(self.store)
        self.assertEqual(sorted(df.status), ["done", "done", "failed", "stable"])
        self.assertEqual(list(df.columns[:6]), ["run_id", "status", "bo", "a_target", "a", "particles"])
        self.assertEqual(df.particles.dtype, np.int64)
        failed = df[df.status == "failed"].iloc[0]
        self.assertTrue(np.isnan(failed.eta) and np.isnan(failed.phi))
        self.assertGreater(df[df.status == "done"].eta.min(), 0.1)
        # the same table as `talus summary --format csv`, read by pandas (reals at %.17g: the same doubles)
        r = talus_cmd("summary", self.store, "--format", "csv", cwd=self.dir)
        self.assertEqual(r.returncode, 0, r.stderr)
        csv = pd.read_csv(io.StringIO(r.stdout), keep_default_na=False, na_values={"eta": [""], "phi": [""]})
        self.assertEqual(list(csv.run_id), list(df.run_id))
        np.testing.assert_array_equal(csv.eta.to_numpy(float), df.eta.to_numpy(float))
        np.testing.assert_array_equal(csv.phi.to_numpy(float), df.phi.to_numpy(float))
        self.assertEqual(list(csv.status), list(df.status))
        units = df.attrs["units"]
        self.assertEqual((units["L0"], units["eta"], units["wall_s"], units["status"]), ("m", "1", "s", ""))

    def test_a_campaign_runs_snapshots_are_reached_from_its_store(self):
        with talus.open(self.store) as st:
            have = {r.run_id: r.snapshots for r in st.runs()}
            with_snaps = [rid for rid, s in have.items() if s is not None]
            self.assertEqual(len(with_snaps), 1, have)
            rid = with_snaps[0]
            self.assertEqual(st.run(rid).param("snapshots"), 3)
            s = have[rid]
            self.assertGreaterEqual(len(s), 3)
            run_file = st.run_file_path(rid)
            with h5py.File(run_file, "r") as f:
                np.testing.assert_array_equal(s.times, f["snapshots/t"][:])
                np.testing.assert_array_equal(s[-1]["position"], f["snapshots"]["%06d" % (len(s) - 1)]["position"][:])
                tau_ff = f["runs"][rid]["scalars"].attrs["tau_ff"]
            np.testing.assert_allclose(s.times_tff, s.times / tau_ff, rtol=1e-15)
            self.assertEqual(s[1].units["position"], "m")
            first_grains = len(s[0]["id"])
        # and `talus export` takes the store with --run, or names the run files with snapshots
        r = talus_cmd("export", self.store, cwd=self.dir)
        self.assertEqual(r.returncode, 2)
        self.assertIn("--run ID (runs with snapshots: " + rid, r.stderr)
        out = os.path.join(self.dir, "one.xyz")
        r = talus_cmd("export", self.store, "--run", rid, "--out", out, cwd=self.dir)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(out) as f:
            self.assertEqual(int(f.readline()), first_grains)


def flip_eta_byte(path):
    """Flips one byte of the float64 value of the run's `eta` attribute in the file; returns (run_id, eta)."""
    with h5py.File(path, "r") as f:
        rid = list(f["runs"])[0]
        eta = float(f["runs"][rid]["scalars"].attrs["eta"])
    with open(path, "rb") as f:
        data = bytearray(f.read())
    pattern = np.float64(eta).tobytes()  # little-endian, as Talus writes reals
    at = data.find(pattern)
    assert at > 0 and data.find(pattern, at + 1) < 0, "eta's bytes are not unique in the file"
    data[at + 3] ^= 0x40
    with open(path, "wb") as f:
        f.write(bytes(data))
    return rid, eta


@unittest.skipUnless(os.access(TALUS, os.X_OK), f"SKIP: no talus binary at {TALUS}")
class BondsAndCracks(helpers.TempDir, unittest.TestCase):
    def test_the_snapshots_bonds_and_cracks_agree_with_the_run(self):
        with talus.open(tiny_run_file(self, "snapshots=4", "crack_dt_tff=0.05")) as st:
            run = st.runs()[0]
            snaps = run.snapshots
            sc = run.scalars
            self.assertEqual(sc["lost"], 0)
            release = snaps[0]
            self.assertEqual(len(release["bond_rows"]), sc["bonds_made"])
            self.assertEqual(len(release["crack_rows"]), 0)
            self.assertEqual(len(snaps[-1]["crack_rows"]), sc["bonds_broken"])
            self.assertGreater(sc["bonds_broken"], 0)
            crack_t = {(a, b): t for a, b, t in zip(run.cracks["a"], run.cracks["b"], run.cracks["t"])}
            keys0 = {tuple(sorted(release["id"][r])) for r in release["bond_rows"]}
            for s in snaps:
                ids, rows = s["id"], s["bond_rows"]
                # each grain's count of bonds is its number of lines in bond_rows
                np.testing.assert_array_equal(np.bincount(rows.ravel(), minlength=len(ids)), s["bonds"])
                self.assertTrue(np.all(rows[:, 0] < rows[:, 1]))
                intact = {tuple(sorted(ids[r])) for r in rows}
                broken = [tuple(sorted(ids[r])) for r in s["crack_rows"]]
                self.assertEqual(set(broken), keys0 - intact)  # the bonds of the release that are gone
                np.testing.assert_array_equal(s["crack_t"], [crack_t[k] for k in broken])
                np.testing.assert_allclose(s["crack_t_tff"], s["crack_t"] / snaps.tau_ff, rtol=1e-15)
                self.assertEqual(s.t_tff, s.t / snaps.tau_ff)
            walls = st.file["snapshots/walls"]
            self.assertGreater(len(walls["radius"]), 10)
            self.assertTrue(np.all(walls["position"][:, 1] == 0))
            self.assertEqual(len(snaps), len(st.file["snapshots/t"]))  # the walls group is no snapshot
            with self.assertRaises(KeyError):  # recorded only on request (snapshot_fields)
                snaps[-1].stress_tensor()


@unittest.skipUnless(os.access(TALUS, os.X_OK), f"SKIP: no talus binary at {TALUS}")
class ContactForcesAndStress(helpers.TempDir, unittest.TestCase):
    def test_the_fields_of_snapshot_fields_read_with_their_units(self):
        with talus.open(tiny_run_file(self, "snapshots=4", "snapshot_fields=all")) as st:
            run = st.runs()[0]
            self.assertEqual(run.param("snapshot_fields"), 3)  # the index of its word, "all"
            s = run.snapshots[-1]  # the deposit, at rest
            units = s.units
            self.assertEqual((units["contact_force"], units["contacts"], units["stress_xx"], units["pressure"]),
                             ("N", "1", "Pa", "Pa"))
            sigma = s.stress_tensor()
            self.assertEqual(sigma.shape, (len(s["id"]), 3, 3))
            np.testing.assert_array_equal(sigma[:, 0, 2], s["stress_xz"])
            np.testing.assert_array_equal(sigma, np.transpose(sigma, (0, 2, 1)))
            self.assertTrue(np.all(sigma[:, 1, :] == 0))
            np.testing.assert_allclose(s["pressure"], (s["stress_xx"] + s["stress_zz"]) / 2, rtol=1e-15)
            # at rest the contacts carry the grains' weight (to 2 %: this quick run stops at a loose rest,
            # rest_velocity 0.05, with the deposit still ringing by about 1 % of its weight); most grains are
            # in compression
            mass = 4 / 3 * np.pi * s["radius"] ** 3 * run.param("density")
            force = s["contact_force"]
            self.assertTrue(np.all(force[:, 1] == 0))
            np.testing.assert_allclose(force[:, 2].sum(), run.param("gravity") * mass.sum(), rtol=2e-2)
            self.assertGreater(np.mean(s["pressure"] > 0), 0.8)
            self.assertGreater(s["contacts"].mean(), 2)


@unittest.skipUnless(os.access(TALUS, os.X_OK), f"SKIP: no talus binary at {TALUS}")
class Seal(helpers.TempDir, unittest.TestCase):
    def test_a_flipped_byte_in_eta_raises(self):
        path = os.path.join(self.tmp, "run.h5")
        r = talus_cmd("simulate", *TINY, "--out", path, cwd=self.tmp)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(talus.seal.check_seal(path), "sealed")
        self.assertEqual(len(talus.summary(path)), 1)
        rid, eta = flip_eta_byte(path)
        with self.assertRaises(talus.StoreError) as cm:
            talus.open(path)
        self.assertIn(path, str(cm.exception))
        self.assertIn("checksum mismatch", str(cm.exception))
        with self.assertRaises(talus.StoreError):
            talus.summary(path)
        # what the seal saves a reader from: HDF5 itself reads the damaged attribute without a word
        with talus.open(path, check_seal=False) as st:
            self.assertNotEqual(st.run(rid).scalar("eta"), eta)
        # the C++ side agrees
        self.assertNotEqual(talus_cmd("status", path, cwd=self.tmp).returncode, 0)

    def test_the_libxxhash_fallback_checks_the_same(self):
        """Without python3-xxhash the reader hashes with the libxxhash Talus links (ctypes)."""
        path = os.path.join(self.tmp, "run.h5")
        self.assertEqual(talus_cmd("simulate", *TINY, "--out", path, cwd=self.tmp).returncode, 0)
        code = ("import sys; sys.modules['xxhash'] = None; sys.path.insert(0, sys.argv[1]); import talus\n"
                "print(talus.seal.check_seal(sys.argv[2]))\n")
        py = [helpers.PYTHON, "-c", code, os.path.join(helpers.ROOT, "python"), path]
        r = subprocess.run(py, capture_output=True, text=True)
        self.assertEqual(r.stdout.strip(), "sealed", r.stderr)
        flip_eta_byte(path)
        r = subprocess.run(py, capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("checksum mismatch", r.stderr)


if __name__ == "__main__":
    unittest.main()
