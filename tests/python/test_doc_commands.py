"""Every command a user can copy from README.md and docs/*.md runs here as written, on tiny stores and a tiny
run file that the `talus` binary writes in the test, and its promised output is checked; the commands that take
minutes or more are listed in LONG with the reason. A command found in those pages that is in neither list fails
the test, so a new command gets a check.

The commands run in a scratch folder laid out like the project root (links to build/, python/, analysis/, tools/,
campaigns/ and the Makefile; its own results/ and docs/figures/), so that `talus` (README: build/study/talus),
`make`, relative paths and default outputs behave as they do for a user, without writing into the repository.
The stores stand in for the ones the pages name (results/x.h5, results/demo.h5, results/paper.h5, ...): tiny
campaigns of that name; `<run_id>` in a command stands for one of the store's run ids. Skips when the binary is
not built."""
import glob
import os
import re
import shutil
import subprocess
import unittest

import h5py

import helpers

TALUS = os.environ.get("TALUS_BIN", os.path.join(helpers.ROOT, "build", "study", "talus"))
PAGES = ["README.md"] + sorted(os.path.relpath(p, helpers.ROOT) for p in glob.glob(os.path.join(helpers.ROOT, "docs", "*.md")))
STORES = ("x", "demo", "paper-small", "paper", "paper-seeds", "paper-fidelity", "validation-brittle")
TINY = ("particles: 60, dt_factor: 0.03, settle_rest_velocity: 0.01, rest_velocity: 0.05, quiet_tff: 1, "
        "max_tff: 30")
CAMPAIGN = """name: {name}
defaults: {{{tiny}}}
runs:
  - {{bo: 2}}
  - {{bo: 2, snapshots: 3}}
  - {{bo: 0, a: 2}}
"""
TINY_SET = [x for kv in TINY.split(", ") for x in ("--set", kv.replace(": ", "="))]

# Commands not run here, and why (the exact text of each, as on its page).
LONG = {
    "make demo": "8 runs at N = 500, a few minutes (campaigns/demo.yaml); tests/study run the same code on tiny campaigns",
    "make test": "the whole suite, of which this test is part",
    "talus run campaigns/paper-small.yaml": "the paper's grid at N = 2 000: hours",
    "talus simulate --set particles=2000 --set bo=50 --out run.h5": "one N = 2 000 collapse: minutes",
    "talus simulate --set snapshots=100 --out run.h5 --force": "one collapse at the default N = 2 000: minutes "
                                                               "(the tests make run.h5 at N = 60 instead)",
    "talus simulate --set particles=2000 --set bo=50 --set snapshots=100 --set crack_dt_tff=0.01 --out run.h5":
        "one N = 2 000 collapse: minutes",
    "talus simulate --set particles=2000 --set bo=50 --set snapshots=100 --set snapshot_fields=all --out forces.h5":
        "one N = 2 000 collapse: minutes (tests/cli/test_snapshots.cpp and tests/viewers record the fields at N = 60)",
    "make paper STORE=results/paper.h5": "needs the full study's store (77 runs at N = 10 000); tests/python "
                                         "test_figures.Paper draws it from a fixture",
    "talus submit campaigns/paper.yaml --partition P --time 12:00:00": "needs a SLURM cluster (tests/slurm runs "
                                                                       "submit against a fake sbatch)",
    "talus bench --particles 10000 --steps 2000 --threads 1": "a benchmark (settles an N = 10 000 column)",
    "make bench": "LAMMPS and Talus side by side: an hour",
    "make bench-campaign": "a campaign benchmark: minutes",
    "make bench-threads": "a benchmark of thread scaling: minutes",
    "make bench-scaling": "a benchmark that settles columns of up to 10^6 grains: hours",
    "make build": "builds the project (make test and every other test build it first)",
    "talus run campaigns/paper.yaml": "the study: 77 runs at N = 10 000, two hours on two cores",
    "talus run campaigns/paper-fidelity.yaml": "N = 10 000 runs: hours",
    "talus run campaigns/convergence.yaml": "the speed-accuracy grid: hours",
    "talus run campaigns/stability-bo.yaml": "N = 2 000 runs: tens of minutes",
    "talus run campaigns/stop-rule.yaml": "held N = 2 000 runs: tens of minutes",
    "talus submit campaigns/paper.yaml --partition compute --time 12:00:00 --cpus-per-task 2 --max-parallel 20":
        "needs a SLURM cluster (tests/slurm runs submit against a fake sbatch)",
    "talus submit campaigns/paper.yaml ...": "needs a SLURM cluster; an elided form of the line above",
    "make paper STORE=\"results/paper.h5 results/paper-seeds.h5 results/paper-late.h5\" FORCE=1":
        "needs the study's three stores (122 runs at N = 10 000); test_figures.FromTalusRun draws from talus run stores",
    "make figures STOP_RULE=results/paper-late.h5 OUT=docs/paper/late FORCE=1":
        "needs the held N = 10 000 runs of campaigns/paper-late.yaml (hours)",
    "talus run campaigns/paper-seeds.yaml": "42 runs at N = 10 000: hours on two cores",
    "talus run campaigns/models-creep.yaml": "5 runs at N = 1 000 held 300 tau_ff: about 40 minutes on two cores",
    "talus run campaigns/models-creep-spring.yaml": "3 runs at N = 1 000 at the reference step: minutes "
                                                    "(tests/python/test_models.py runs both laws on tiny columns)",
    "talus run campaigns/models-variants.yaml": "18 runs at N = 2 000 held 60 tau_ff at the reference step: about "
                                                "2 core-hours (tests/python/test_models.py runs the models on tiny columns)",
    "talus run campaigns/models-eta0.yaml": "4 runs at N = 2 000 held 40 tau_ff at the reference step: about "
                                            "40 core-minutes (tests/python/test_models.py runs both laws on tiny columns)",
    "talus summary results/models-eta0.h5 --format csv > docs/models/eta0-summary.csv":
        "needs the store of the line above; the same command on tiny stores runs here as "
        "`talus summary results/paper.h5 --format csv > docs/paper/summary.csv`",
    "talus summary results/models-variants.h5 --format csv > docs/models/variants-summary.csv":
        "needs the store of the line above; the same command on tiny stores runs here as "
        "`talus summary results/paper.h5 --format csv > docs/paper/summary.csv`",
    "talus profile build/bench/whole-run-N10000-bo0.h5": "the run file `make bench` writes (an hour)",
    "make figures FORCE=1": "draws the speed-accuracy chart from results/convergence.h5 (hours to make)",
    "make figures STOP_RULE=results/stop-rule.h5 FORCE=1": "needs the held runs of campaigns/stop-rule.yaml",
    "make figures RUN=run.h5 | STORE=results/x.h5 [OUT=DIR] [FORCE=1]": "a synopsis: its forms run as README's lines",
    "make figures [CONVERGENCE=results/convergence.h5] [OUT=DIR]": "a synopsis of the speed-accuracy chart's line",
    "make paper STORE=\"results/paper.h5 ...\" [OUT=docs/paper] [FORCE=1]": "a synopsis of make paper (the full study)",
    "make paper-numbers [SOURCES=\"docs/paper/summary.csv ...\"]": "a synopsis of make paper-numbers, run as written here",
}


def page_commands(page):
    """The shell commands of a page: lines of its plain fenced blocks that start with talus or make, and inline
    code that starts with PYTHONPATH=; without their trailing comments."""
    with open(os.path.join(helpers.ROOT, page)) as f:
        text = f.read()
    out, fence = [], None  # fence: the language of the block we are in ("" for a plain one), None outside
    for line in text.splitlines():
        m = re.match(r"\s*```(\w*)\s*$", line)
        if m:
            fence = m.group(1) if fence is None else None
            continue
        if fence == "":
            line = re.split(r"\s{2,}#", line)[0].strip()
            if re.match(r"(talus|make) ", line + " ") and not line.startswith("talus:"):
                out.append(line)
    out += re.findall(r"`(PYTHONPATH=[^`]+)`", text)
    return out


def page_python(page):
    """The ```python blocks of a page (dedented), with the line each starts at."""
    with open(os.path.join(helpers.ROOT, page)) as f:
        text = f.read()
    out = []
    for m in re.finditer(r"^( *)```python\n(.*?)^\1```", text, re.S | re.M):
        body = "\n".join(line[len(m.group(1)):] for line in m.group(2).splitlines())
        out.append((text[:m.start()].count("\n") + 1, body))
    return out


@unittest.skipUnless(os.access(TALUS, os.X_OK), f"SKIP: no talus binary at {TALUS}")
class DocCommands(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls._tmp = helpers.tempfile.TemporaryDirectory(prefix="talus-docs-")
        w = cls.work = cls._tmp.name
        for name in ("python", "analysis", "tools", "campaigns", "Makefile"):
            os.symlink(os.path.join(helpers.ROOT, name), os.path.join(w, name))
        os.makedirs(os.path.join(w, "build", "study"))
        os.symlink(TALUS, os.path.join(w, "build", "study", "talus"))
        for name in ("CMakeCache.txt",):  # `make` targets depend on a configured build
            open(os.path.join(w, "build", name), "w").close()
        os.makedirs(os.path.join(w, "docs", "figures"))
        os.makedirs(os.path.join(w, "tiny"))
        os.makedirs(os.path.join(w, "docs", "paper"))
        for csv in glob.glob(os.path.join(helpers.ROOT, "docs", "paper", "*summary.csv")):
            shutil.copy(csv, os.path.join(w, "docs", "paper"))  # what `make paper-numbers` reads
        os.symlink(os.path.join(helpers.ROOT, "docs", "validation.md"), os.path.join(w, "docs", "validation.md"))
        for name in STORES:
            yaml = os.path.join(w, "tiny", name + ".yaml")
            with open(yaml, "w") as f:
                f.write(CAMPAIGN.format(name=name, tiny=TINY))
            r = cls.sh(f"build/study/talus run tiny/{name}.yaml --jobs 2")
            assert r.returncode == 0, (r.stdout, r.stderr)
        r = cls.sh("build/study/talus simulate --threads 1 " + " ".join(TINY_SET) + " --set bo=2 --set snapshots=12 "
                   "--set crack_dt_tff=0.05 --out run.h5")
        assert r.returncode == 0, (r.stdout, r.stderr)

    @classmethod
    def tearDownClass(cls):
        cls._tmp.cleanup()

    @classmethod
    def sh(cls, command, timeout=240):
        env = dict(os.environ, MPLBACKEND="Agg")
        return subprocess.run(["bash", "-c", command], cwd=cls.work, capture_output=True, text=True, env=env,
                              timeout=timeout)

    def run_as_written(self, command):
        """Runs a command of the pages with `talus` standing for build/study/talus (README's convention)."""
        with h5py.File(os.path.join(self.work, "results", "x.h5"), "r") as f:
            run_id = sorted(f["runs"])[0]
        r = self.sh(re.sub(r"^talus ", "build/study/talus ", command).replace("<run_id>", run_id))
        self.assertEqual(r.returncode, 0, f"{command}\n{r.stdout}\n{r.stderr}")
        return r.stdout

    def exists(self, *paths):
        for p in paths:
            self.assertTrue(os.path.exists(os.path.join(self.work, p)), p)

    def test_every_command_is_run_or_listed_as_long(self):
        checks = self.checks()
        found = [c for page in PAGES for c in page_commands(page)]
        self.assertGreater(len(found), 15)
        unknown = [c for c in found if c not in checks and c not in LONG]
        self.assertEqual(unknown, [], "commands of README.md / docs/*.md with no check: add one, or list it in "
                                      "LONG with the reason")
        self.assertEqual([c for c in LONG if c not in found], [], "LONG lists commands no page has any more")
        for command in sorted(set(found) & set(checks)):
            with self.subTest(command=command):
                shutil.rmtree(os.path.join(self.work, "docs", "figures"))  # so that a figure check sees its own
                os.makedirs(os.path.join(self.work, "docs", "figures"))
                checks[command](self.run_as_written(command))

    def checks(self):
        """command -> a check of what its page promises, given its stdout."""
        csv_head = "run_id,status,bo,a_target,a,particles,seed,L0,H0,L_inf,H_inf,eta,phi,eps_inf,steps,wall_s,"

        def figures(out):  # PNG (and PDF) into docs/figures
            made = os.listdir(os.path.join(self.work, "docs", "figures"))
            self.assertTrue(any(f.endswith(".png") for f in made) and any(f.endswith(".pdf") for f in made), made)

        def xyz(out):
            self.exists("run.xyz")
            with open(os.path.join(self.work, "run.xyz")) as f:
                frames = sum(1 for line in f if line.startswith("Properties="))
            with h5py.File(os.path.join(self.work, "run.h5"), "r") as f:
                self.assertEqual(frames, len(f["snapshots/t"]))

        def movie(out):
            self.assertTrue(any(os.path.exists(os.path.join(self.work, "run_height" + e)) for e in (".mp4", ".gif")))

        return {
            "talus summary results/x.h5 --format csv": lambda out: self.assertTrue(out.startswith(csv_head), out),
            "talus summary results/x.h5 --format markdown": lambda out: self.assertIn("| run_id", out),
            "make figures STORE=results/x.h5": figures,
            "make figures RUN=run.h5": figures,
            "PYTHONPATH=python /usr/bin/python3 -c 'import talus; print(talus.summary(\"results/x.h5\"))'":
                lambda out: self.assertIn("run_id", out),
            "talus status results/paper-small.h5": lambda out: self.assertIn("3 done", out),
            "talus summary results/paper-small.h5": lambda out: self.assertIn("eta0_low", out),
            "talus export run.h5 --format xyz --all --out run.xyz": xyz,
            "make movie RUN=run.h5 COLOR=height": movie,
            "talus collate results/x.h5": lambda out: self.assertIn("results/x.h5", out),
            "talus profile results/x.h5": lambda out: self.assertIn("collapse", out),
            "talus profile results/x.d/runs/<run_id>.h5": lambda out: self.assertIn("collapse", out),
            "talus status results/paper.h5": lambda out: self.assertIn("3 done", out),
            "talus summary results/paper.h5": lambda out: self.assertIn("eta0_low", out),
            "talus summary results/paper.h5 --format csv > docs/paper/summary.csv":
                lambda out: self.csv_written("docs/paper/summary.csv", csv_head),
            "talus summary results/paper-seeds.h5 --format csv > docs/paper/seeds-summary.csv":
                lambda out: self.csv_written("docs/paper/seeds-summary.csv", csv_head),
            # on copies of the summaries kept in git (setUpClass); sorted, it runs before the lines above
            # overwrite them with the tiny stores' summaries
            "make paper-numbers": lambda out: self.assertIn("## Table 2", out),
            "talus summary results/paper-fidelity.h5 --format csv > docs/paper/fidelity-summary.csv":
                lambda out: self.csv_written("docs/paper/fidelity-summary.csv", csv_head),
            "make figures STORE=results/validation-brittle.h5": figures,
        }

    def csv_written(self, path, head):
        with open(os.path.join(self.work, path)) as f:
            lines = f.read().splitlines()
        self.assertTrue(lines[0].startswith(head), lines[0])
        self.assertEqual(len(lines), 4)  # the three runs

    def test_the_python_of_docs_store_md_runs(self):
        """docs/store.md's Python examples, on results/demo.h5 and run.h5; the ParaView recipe (pvpython) runs in
        tests/viewers/paraview_xdmf.sh."""
        blocks = page_python("docs/store.md")
        self.assertGreaterEqual(len(blocks), 4)
        for line, body in blocks:
            if body.startswith("# frame.py"):
                continue
            with self.subTest(line=line):
                r = subprocess.run([helpers.PYTHON, "-c", body], cwd=self.work, capture_output=True, text=True,
                                   env=dict(os.environ, PYTHONPATH="python"), timeout=120)
                self.assertEqual(r.returncode, 0, f"docs/store.md line {line}:\n{body}\n{r.stderr}")


if __name__ == "__main__":
    unittest.main()
