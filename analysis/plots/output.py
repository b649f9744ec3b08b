"""Writing figures and tables: PNG beside a vector format, never over a tracked file unless asked, and a clear
message with exit code 2 for a file that cannot be read.

Everything a script makes is gathered first and written at the end, so a refusal writes nothing.
"""
import os
import subprocess
import sys

import matplotlib.pyplot as plt

import style  # noqa: F401,E402  (imported for its side effect: python/ on the path)
from talus import StoreError

DPI = 200


def tracked_in(directory):
    """Paths (absolute) of the files git tracks in `directory` (none when it is not in a work tree)."""
    if not os.path.isdir(directory):
        return set()
    try:
        out = subprocess.run(["git", "-C", directory, "ls-files", "-z", "--", "."], capture_output=True, check=True)
    except (OSError, subprocess.CalledProcessError):
        return set()
    return {os.path.abspath(os.path.join(directory, p)) for p in out.stdout.decode().split("\0") if p}


class Output:
    """Collects figures and text files for one directory; write() puts them there."""

    def __init__(self, directory, formats=("png", "pdf"), force=False, prog="figures"):
        self.directory, self.formats, self.force, self.prog = directory, tuple(formats), force, prog
        self.items = []   # (file name, figure or text)

    def figure(self, stem, fig):
        for ext in self.formats:
            self.items.append((f"{stem}.{ext}", fig))

    def text(self, name, content):
        self.items.append((name, content))

    def write(self):
        """Writes everything, or nothing (exit 2) if a file would overwrite a tracked one without force."""
        if os.path.exists(self.directory) and not os.path.isdir(self.directory):
            fail(self.prog, f"{self.directory}: exists and is not a directory; give OUT=DIR (--out DIR)")
        targets = [os.path.abspath(os.path.join(self.directory, n)) for n, _ in self.items]
        clash = sorted(set(targets) & tracked_in(self.directory))
        if clash and not self.force:
            shown = "\n  ".join(os.path.relpath(p) for p in clash[:10])
            more = f"\n  ... and {len(clash) - 10} more" if len(clash) > 10 else ""
            fail(self.prog, f"would overwrite {len(clash)} file(s) tracked by git:\n  {shown}{more}\n"
                 "nothing written. Write elsewhere (OUT=DIR, --out DIR), or overwrite them on purpose with "
                 "FORCE=1 (--force)")
        os.makedirs(self.directory, exist_ok=True)
        written = []
        for (name, item), path in zip(self.items, targets):
            if isinstance(item, str):
                with open(path, "w", encoding="utf-8") as f:
                    f.write(item)
            else:
                item.savefig(path, dpi=DPI)
            written.append(path)
        for fig in {id(i): i for _, i in self.items if not isinstance(i, str)}.values():
            plt.close(fig)
        return written


def fail(prog, message, code=2):
    print(f"{prog}: {message}", file=sys.stderr)
    sys.exit(code)


def run_main(prog, main):
    """Runs main(); a file the reader cannot use ends with its message and exit code 2, not a traceback."""
    try:
        return main()
    except StoreError as e:
        fail(prog, str(e))
