"""`microga eval` as a fitness function for the Python baselines.

One long-lived `microga eval --world W --jobs N` subprocess per run. A
generation's chromosomes are written as one block of lines and exactly that
many JSON lines are read back (microga eval evaluates whatever input is
already buffered, up to 64 lines, and flushes after each batch, so a block
of at most 64 lines never blocks either pipe: 64 x 145 bytes in, 64 x ~260
bytes out, both far below a pipe's 64 KiB).

Bookkeeping shared by every baseline, so they count alike:
  evaluation   one fitness request, duplicates included (the micro-GA's
               "evaluations" counts the same way, its cache hits included)
  simulation   one request that missed the per-run cache and went to microga
  reached      fitness <= the world's goal tolerance (a collision adds 3 robot
               radii, so a collided candidate never counts), which is what
               microga eval's "reached" says; the two are checked to agree
  evaluations_to_goal  the 1-based index of the first reached evaluation
The budget is hard: a request past it is not evaluated and Stop is raised,
as it is at the goal when stop_at_goal is set. Chromosome bits are LSB
first per gene (include/microga/plan.h); encode_genes() maps [0,1] genes onto them.
"""
import json
import os
import subprocess
import time

CHUNK = 64                          # lines per write; microga eval's batch size
TURN_BITS, ADVANCE_BITS, MOVES = 14, 10, 6
CHROMOSOME_BITS = MOVES * (TURN_BITS + ADVANCE_BITS)


class Stop(Exception):
    """The run is over: budget spent, or goal reached with stop_at_goal."""


class MicrogaError(RuntimeError):
    pass


def world_goal(microga, world):
    """(goal_x, goal_y, tolerance_m) as `microga world` reads them."""
    out = subprocess.run([microga, "world", "--world", world], check=True,
                         capture_output=True, text=True).stdout
    for line in out.splitlines():
        f = line.split()
        if f and f[0] == "goal":               # "goal X Y tolerance R m"
            return float(f[1]), float(f[2]), float(f[4])
    raise MicrogaError(f"`microga world --world {world}` printed no goal line")


def encode_genes(genes):
    """12 genes in [0,1] (turn, advance, ... six times) -> 144-char chromosome.
    Each gene is rounded to the nearest of its 2^bits levels."""
    assert len(genes) == 2 * MOVES
    bits = []
    for k, g in enumerate(genes):
        width = TURN_BITS if k % 2 == 0 else ADVANCE_BITS
        top = (1 << width) - 1
        v = int(round(min(max(g, 0.0), 1.0) * top))
        bits.extend("1" if (v >> i) & 1 else "0" for i in range(width))
    return "".join(bits)


class Evaluator:
    """Counts, caches and records every evaluation of one run."""

    def __init__(self, microga, world, budget, jobs=2, stop_at_goal=False):
        self.microga, self.world, self.budget = microga, world, budget
        self.stop_at_goal = stop_at_goal
        _, _, self.tolerance_m = world_goal(microga, world)
        self.proc = subprocess.Popen(
            [microga, "eval", "--world", world, "--jobs", str(jobs)],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1)
        self.cache = {}
        self.evaluations = 0
        self.simulations = 0
        self.evaluations_to_goal = None
        self.best = None                   # (fitness, chromosome, result)
        self.history = []                  # one row per evaluate() call
        self.start_s = time.monotonic()

    def close(self):
        if self.proc.stdin:
            self.proc.stdin.close()
        status = self.proc.wait()
        self.proc.stdout.close()
        if status != 0:
            raise MicrogaError(f"microga eval exited with status {status}")

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def _simulate(self, chroms):
        out = []
        for i in range(0, len(chroms), CHUNK):
            block = chroms[i:i + CHUNK]
            self.proc.stdin.write("".join(c + "\n" for c in block))
            self.proc.stdin.flush()
            for c in block:
                line = self.proc.stdout.readline()
                if not line:
                    raise MicrogaError("microga eval ended early")
                r = json.loads(line)
                if "error" in r:
                    raise MicrogaError(f"microga eval rejected a chromosome: {r['error']}")
                out.append(r)
        self.simulations += len(chroms)
        return out

    def evaluate(self, chroms):
        """Fitness (m, minimised) of each chromosome, in order. Raises Stop
        once the budget is spent (requests past it are not evaluated) or, with
        stop_at_goal, after a batch that reached the goal."""
        n = min(len(chroms), self.budget - self.evaluations)
        todo = chroms[:n]
        misses = list(dict.fromkeys(c for c in todo if c not in self.cache))
        for c, r in zip(misses, self._simulate(misses)):
            self.cache[c] = r
        fits = []
        for c in todo:
            r = self.cache[c]
            self.evaluations += 1
            f = r["fitness"]
            fits.append(f)
            reached = f <= self.tolerance_m
            if reached != r["reached"]:
                raise MicrogaError(f"fitness {f} vs tolerance {self.tolerance_m} disagrees "
                                   f"with microga's reached={r['reached']}")
            if reached and self.evaluations_to_goal is None:
                self.evaluations_to_goal = self.evaluations
            if self.best is None or f < self.best[0]:
                self.best = (f, c, r)
        if fits:
            self.history.append((self.evaluations, self.best[0], sum(fits) / len(fits),
                                 time.monotonic() - self.start_s))
        if n < len(chroms) or self.evaluations >= self.budget:
            raise Stop("budget")
        if self.stop_at_goal and self.evaluations_to_goal is not None:
            raise Stop("goal")
        return fits

    def write_run(self, out_dir, algorithm, seed, settings, extra=None):
        """summary.json (microga's field names where they mean the same) and
        convergence.csv (one row per batch) into out_dir, atomically per file."""
        os.makedirs(out_dir, exist_ok=True)
        f, chrom, r = self.best
        summary = {
            "world": self.world, "seed": seed, "algorithm": algorithm,
            "evaluations": self.evaluations, "simulations": self.simulations,
            "budget": self.budget, "stop_at_goal": self.stop_at_goal,
            "best_distance_m": f, "reached_goal": self.evaluations_to_goal is not None,
            "evaluations_to_goal": self.evaluations_to_goal,
            "goal_tolerance_m": self.tolerance_m, "collided": r["collided"],
            "best_chromosome": chrom, "best_eval": r,
            "wall_seconds": time.monotonic() - self.start_s, "settings": settings,
        }
        summary.update(extra or {})
        _write_atomic(os.path.join(out_dir, "summary.json"), json.dumps(summary, indent=1) + "\n")
        rows = ["batch,evaluations,best_distance_m,mean_distance_m,elapsed_s\n"]
        rows += [f"{i + 1},{e},{b:.17g},{m:.17g},{t:.3f}\n" for i, (e, b, m, t) in enumerate(self.history)]
        _write_atomic(os.path.join(out_dir, "convergence.csv"), "".join(rows))
        return summary


def _write_atomic(path, text):
    tmp = f"{path}.tmp.{os.getpid()}"
    with open(tmp, "w") as fp:
        fp.write(text)
    os.replace(tmp, path)


def common_args(ap, budget=4500):
    """Flags every baseline takes."""
    ap.add_argument("--microga", default=os.environ.get("MICROGA", "microga"),
                    help="the microga binary (default: $MICROGA, else microga on PATH)")
    ap.add_argument("--world", required=True)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--budget", type=int, default=budget, help="evaluations (default %(default)s)")
    ap.add_argument("--jobs", type=int, default=2, help="microga eval --jobs")
    ap.add_argument("--stop-at-goal", action="store_true")
    ap.add_argument("--out", required=True, help="run directory: summary.json, convergence.csv")
    ap.add_argument("--quiet", action="store_true")
