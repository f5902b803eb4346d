#!/usr/bin/python3
"""DEAP's CMA-ES (deap.cma.Strategy) on the 12 continuous genes, `microga eval`
as fitness.

Genes: (turn, advance) x 6, each in [0,1], rounded onto the chromosome's
14-bit / 10-bit levels (microga_eval.encode_genes), so a CMA-ES candidate is
scored exactly like the 144-bit chromosome it stands for.

What makes it a fair baseline rather than a naive one:
  bounds    mirroring: a sample x is evaluated at m(x), m folding the real
            line onto [0,1] with period 2 (0.3, -0.3 and 1.7 all score as
            0.3). The strategy keeps x, so its step sizes and covariance see
            a landscape without the flat plateaus that clipping makes
            outside the box (clipping stalls CMA-ES: every sample beyond a
            bound scores the same).
  restarts  IPOP: on stagnation the strategy restarts from a uniform random
            centroid with sigma0 and the population doubled (lambda0 x 2^k,
            capped at --lambda-max). Stagnation = the restart's best has not
            improved by 1e-6 m for 10 + 30 N / lambda generations
            (Hansen's TolHistFun horizon), or one generation's fitness range
            and the recent bests are flat within 1e-9 m (TolFun), or
            sigma x sqrt(max C_ii) < 1e-4 (below the 10-bit gene resolution,
            TolX).
  seed      numpy (CMA-ES sampling) and Python's random from --seed.

usage: deap_cmaes.py --microga BIN --world W --seed S --out DIR
                     [--budget 4500] [--sigma0 0.3] [--lambda0 0] [--lambda-max 176]
                     [--no-ipop] [--bounds mirror|clip] [--jobs 2] [--stop-at-goal]
  --lambda0 0 = DEAP's default 4 + 3 ln N (11 for N = 12).
"""
import argparse
import math
import os
import random
import sys

import numpy
from deap import base, cma, creator

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import microga_eval  # noqa: E402

N = 2 * microga_eval.MOVES          # continuous genes
IMPROVE_M = 1e-6                    # smaller gains do not reset the stall count
FLAT_M = 1e-9                       # TolFun
TOLX = 1e-4                         # TolX, in gene units


def mirror(x):
    """Folds x onto [0,1] with period 2 (reflection at both bounds)."""
    y = math.fmod(abs(x), 2.0)
    return 2.0 - y if y > 1.0 else y


def clip(x):
    return min(max(x, 0.0), 1.0)


def run(args):
    random.seed(args.seed)
    numpy.random.seed(args.seed)
    if not hasattr(creator, "FitnessMin"):
        creator.create("FitnessMin", base.Fitness, weights=(-1.0,))
    if not hasattr(creator, "RealIndividual"):
        creator.create("RealIndividual", list, fitness=creator.FitnessMin)
    fold = mirror if args.bounds == "mirror" else clip
    lambda0 = args.lambda0 or int(4 + 3 * math.log(N))
    settings = {"sigma0": args.sigma0, "lambda0": lambda0, "ipop": not args.no_ipop,
                "lambda_max": args.lambda_max, "bounds": args.bounds,
                "stall_generations": "10 + 30 N / lambda", "tolfun_m": FLAT_M, "tolx": TOLX}
    restarts = []                   # [lambda, generations, best m] per strategy instance
                                    # (a generation cut short by Stop counts, its best not)
    with microga_eval.Evaluator(args.microga, args.world, args.budget, args.jobs,
                                args.stop_at_goal) as ev:
        lam = lambda0
        try:
            while True:
                centroid = [random.random() for _ in range(N)]
                strategy = cma.Strategy(centroid=centroid, sigma=args.sigma0, lambda_=lam)
                best, stall, gens, recent = math.inf, 0, 0, []
                restarts.append([lam, 0, math.inf])
                horizon = 10 + int(math.ceil(30.0 * N / lam))
                while True:
                    pop = strategy.generate(creator.RealIndividual)
                    chroms = [microga_eval.encode_genes([fold(x) for x in ind]) for ind in pop]
                    restarts[-1][1] = gens + 1
                    fits = ev.evaluate(chroms)
                    for ind, f in zip(pop, fits):
                        ind.fitness.values = (f,)
                    strategy.update(pop)
                    gens += 1
                    gen_best = min(fits)
                    restarts[-1][2] = min(restarts[-1][2], gen_best)
                    if gen_best < best - IMPROVE_M:
                        best, stall = gen_best, 0
                    else:
                        stall += 1
                    recent = (recent + [gen_best])[-horizon:]
                    flat = (max(fits) - min(fits) < FLAT_M and len(recent) >= 10 and
                            max(recent[-10:]) - min(recent[-10:]) < FLAT_M)
                    tiny = strategy.sigma * math.sqrt(max(strategy.C.diagonal())) < TOLX
                    if stall >= horizon or flat or tiny:
                        break
                if not args.no_ipop:
                    lam = min(lam * 2, args.lambda_max)
        except microga_eval.Stop:
            pass
        restarts_out = [{"lambda": l, "generations": g, "best_distance_m": b} for l, g, b in restarts]
        summary = ev.write_run(args.out, "deap-cmaes", args.seed, settings,
                               {"restarts": restarts_out})
    if not args.quiet:
        print(f"deap-cmaes {args.world} seed {args.seed}: best {summary['best_distance_m']:.4f} m, "
              f"goal {'reached at evaluation ' + str(summary['evaluations_to_goal']) if summary['reached_goal'] else 'not reached'}, "
              f"{summary['evaluations']} evaluations, {len(restarts)} strategies, "
              f"{summary['wall_seconds']:.1f} s")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    microga_eval.common_args(ap)
    ap.add_argument("--sigma0", type=float, default=0.3, help="initial step size, gene units")
    ap.add_argument("--lambda0", type=int, default=0, help="first population (0: 4 + 3 ln N)")
    ap.add_argument("--lambda-max", type=int, default=176, help="IPOP cap on the population")
    ap.add_argument("--no-ipop", action="store_true", help="restart with the same population")
    ap.add_argument("--bounds", choices=["mirror", "clip"], default="mirror")
    return run(ap.parse_args())


if __name__ == "__main__":
    sys.exit(main())
