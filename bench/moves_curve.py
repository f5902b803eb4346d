#!/usr/bin/env python3
"""Success under the spread against the moves a maze needs, for microga and
the OMPL peer, from bench/baselines/ompl.sh tables (docs/optimiser.md,
"Long mazes"):

    python3 bench/moves_curve.py -o success-vs-moves.png 6:stages.md 12:grid12.md ...

Each MOVES:FILE is one ompl.sh table of mazes that need MOVES moves. Prints
per class and planner the mazes, the median and the range of the success
rates, then draws the medians (with the range as error bars) with gnuplot.
"""
import argparse
import re
import statistics
import subprocess
import sys

ROW = re.compile(r"^\| (\S+) \| (OMPL peer|microga) \| [^|]* \| (yes|no) \| (\d+) \| \d+/\d+ \(([\d.]+)%\)")


def read(path):
    rows = []
    for line in open(path):
        m = ROW.match(line)
        if m:
            rows.append((m.group(1), m.group(2), m.group(3) == "yes", int(m.group(4)), float(m.group(5))))
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("tables", nargs="+", help="MOVES:FILE")
    a = ap.parse_args()
    data = []
    print("| moves | planner | mazes | success median | min | max | nominal contacts | moves used |")
    print("|---|---|---|---|---|---|---|---|")
    for spec in a.tables:
        need, path = spec.split(":", 1)
        rows = read(path)
        for planner in ("microga", "OMPL peer"):
            r = [x for x in rows if x[1] == planner]
            if not r:
                continue
            s = [x[4] for x in r]
            used = sorted({x[3] for x in r})
            print(f"| {need} | {planner} | {len(r)} | {statistics.median(s):.1f}% | {min(s):.1f}% | "
                  f"{max(s):.1f}% | {sum(x[2] for x in r)} | {used[0]}-{used[-1]} |")
            data.append((int(need), planner, statistics.median(s), min(s), max(s)))
    script = [
        "set terminal png size 800,500",
        f'set output "{a.output}"',
        'set xlabel "moves the maze needs"',
        'set ylabel "success under the spread (%)"',
        "set logscale x 2",
        "set xtics (6, 12, 24, 48)",
        "set yrange [0:100]",
        "set key top right",
        "set grid",
        'plot "-" using 1:2:3:4 with yerrorlines title "microga", '
        '"-" using 1:2:3:4 with yerrorlines title "OMPL peer (never simulates)"',
    ]
    for planner in ("microga", "OMPL peer"):
        for need, p, med, lo, hi in sorted(data):
            if p == planner:
                script.append(f"{need} {med} {lo} {hi}")
        script.append("e")
    subprocess.run(["gnuplot"], input="\n".join(script) + "\n", text=True, check=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
