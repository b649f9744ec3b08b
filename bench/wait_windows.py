#!/usr/bin/env python3
"""Where two threads' waits come from, window by window of the balancer (docs/performance.md, "Benchmarking").

    talus bench --particles 10000 --steps 6000 --threads 2 --bo 20 --trace /tmp/trace.csv
    bench/wait_windows.py /tmp/trace.csv [--windows]   (a one-thread log: its work and slices only)

Reads the per-step log of `talus bench --trace` (each thread's work and wait in each step). For each thread
it prints the median and mean work a step, and the steps the host took a short slice of (SLICE µs or more
over the median), with how far apart they fall. With two threads or more it then sums the
waits, over the threads, in four kinds of balancer window (LoadBalance::kWindow steps, counted from step 0):
  first        the first four windows of the run, while the shares move from equal to the vCPUs' speeds;
  stall        a window where a step of some thread took over STALL times that thread's median step;
  after stall  the window after a stall window (the balancer may have read the stall as a slow thread);
  rest         all others: the shares' noise and the lag's random walk past the split barrier's slack.
It also prints the correlation, over the windows, between one thread's excess of busy time and the other's
wait (near 1: the waits of a window are its imbalance). Standard library only.

A step's wait is the one at its split barrier, for the other threads' previous step; the full barriers of
rebuilds and new splits are not in it (talus bench prints them apart). STALL is set against the whole
run's median step, to find the host's stalls (milliseconds); the balancer's own clip (LoadBalance::kClip,
twice the window's median) is lower because it needs only keep a stall from moving the shares. The first
and last windows may be partial (the log starts at step 1).
"""
import csv
import signal
import statistics
import sys

STALL = 3.0  # a step this many times the thread's median is a stall of the host, not the thread's work
SLICE = 15.0  # µs over the median: a step the host took a short slice of (they are 20-40 µs here)


def read(path):
    window = 100
    work, wait = {}, {}
    with open(path) as f:
        lines = []
        for line in f:
            if line.startswith("#"):  # talus bench's comment line: the window's length
                if "window" in line:
                    window = int(line.split("window")[1].split()[0])
            else:
                lines.append(line)
        for row in csv.DictReader(lines):
            t = int(row["thread"])
            work.setdefault(t, {})[int(row["step"])] = float(row["work_us"])
            wait.setdefault(t, {})[int(row["step"])] = float(row["wait_us"])
    return window, work, wait


def correlation(x, y):
    try:
        return statistics.correlation(x, y)
    except statistics.StatisticsError:  # under two windows, or one series constant
        return float("nan")


def slices(work, wait):
    """The host's short slices on one thread: the steps SLICE µs or more over the median, and how far apart
    they fall in time (the thread's clock: its summed work and waits, which leave out only the rebuilds' and
    new splits' barriers, 1-2 % of a run)."""
    steps = sorted(work)
    med = statistics.median(work[s] for s in steps)
    clock, at, excess = 0.0, [], []
    for s in steps:
        clock += work[s] + wait[s]
        if work[s] >= med + SLICE:
            at.append(clock), excess.append(work[s] - med)
    gaps = [(b - a) / 1e3 for a, b in zip(at, at[1:])]
    near_ms = sum(1 for g in gaps if 0.9 <= g <= 1.1)
    return med, statistics.fmean(work[s] for s in steps), len(at), len(steps), excess, gaps, near_ms


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    try:
        window, work, wait = read(argv[1])
    except (OSError, KeyError, ValueError) as e:
        sys.exit("wait_windows: cannot read %s as a talus bench --trace log (%s)" % (argv[1], e))
    threads = sorted(work)
    if not threads:
        sys.exit("wait_windows: %s holds no steps" % argv[1])
    for t in threads:
        med, mean, n, of, excess, gaps, near_ms = slices(work[t], wait[t])
        print("thread %d: work a step median %.1f us, mean %.1f us; %d of %d steps %g us or more over the median"
              % (t, med, mean, n, of, SLICE), end="")
        if len(gaps) > 1:
            print(" (by %.1f us, median), %.2f ms apart (median), %d of %d gaps within 0.9-1.1 ms"
                  % (statistics.median(excess), statistics.median(gaps), near_ms, len(gaps)))
        else:
            print()
    if len(threads) < 2:
        return  # the windows' waits need two threads
    steps = sorted(set.intersection(*(set(work[t]) for t in threads)))
    median = {t: statistics.median(work[t][s] for s in steps) for t in threads}
    wins = sorted({s // window for s in steps})
    rows = []
    for w in wins:
        ss = [s for s in steps if s // window == w]
        busy = [sum(work[t][s] for s in ss) / 1e3 for t in threads]
        waited = [sum(wait[t][s] for s in ss) / 1e3 for t in threads]
        stall = any(work[t][s] > STALL * median[t] for t in threads for s in ss)
        rows.append((w, len(ss), busy, waited, stall))
    kinds = {"first": [], "stall": [], "after stall": [], "rest": []}
    for i, (w, n, busy, waited, stall) in enumerate(rows):
        if i < 4:
            kind = "first"
        elif stall:
            kind = "stall"
        elif rows[i - 1][4]:
            kind = "after stall"
        else:
            kind = "rest"
        kinds[kind].append(sum(waited))
        if "--windows" in argv:
            print("window %5d (%3d steps) %-11s busy %s ms  wait %s ms" % (
                w, n, kind, " ".join("%6.2f" % b for b in busy), " ".join("%5.2f" % x for x in waited)))
    total_work = sum(sum(work[t][s] for s in steps) for t in threads) / 1e3
    total_wait = sum(sum(v) for v in kinds.values())
    print("%s: %d threads, %d steps, %d windows of %d; work %.1f ms, waits %.1f ms (both summed over the threads)" % (
        argv[1], len(threads), len(steps), len(rows), window, total_work, total_wait))
    for kind, v in kinds.items():
        med = " (median window %.2f ms)" % statistics.median(v) if v else ""
        print("  %-12s %3d windows  waits %6.1f ms%s" % (kind, len(v), sum(v), med))
    d = [r[2][0] - r[2][1] for r in rows]
    e = [r[3][1] - r[3][0] for r in rows]
    print("  correlation over the windows of thread 0's excess busy time and thread 1's excess wait: %.3f"
          % correlation(d, e))


if __name__ == "__main__":
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)  # quiet when piped into head
    main(sys.argv)
