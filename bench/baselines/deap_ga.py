#!/usr/bin/python3
"""DEAP's standard GA on microga's 144-bit chromosome, `microga eval` as fitness.

  algorithms.eaSimple, population 50, tools.cxTwoPoint (cxpb 0.5),
  tools.mutFlipBit (mutpb 0.2, indpb 0.05), tools.selTournament (size 3):
  the settings of DEAP's own one-max example, which is the standard GA a
  user would reach for. eaSimple evaluates only offspring changed by
  crossover or mutation; each of those requests counts as an evaluation.
  The run ends when --budget evaluations are spent (the generation in flight
  is cut short), or at the goal with --stop-at-goal.

Python's random (DEAP's operators) and numpy are seeded from --seed, so a
(world, seed, budget) gives the same run every time.

usage: deap_ga.py --microga BIN --world W --seed S --out DIR
                  [--budget 4500] [--jobs 2] [--stop-at-goal] [--quiet]
"""
import argparse
import os
import random
import sys

import numpy
from deap import algorithms, base, creator, tools

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import microga_eval  # noqa: E402

POPULATION = 50
CXPB, MUTPB, INDPB, TOURNAMENT = 0.5, 0.2, 0.05, 3
GENERATIONS_MAX = 100000        # never reached: the budget ends the run


def run(args):
    random.seed(args.seed)
    numpy.random.seed(args.seed)
    if not hasattr(creator, "FitnessMin"):
        creator.create("FitnessMin", base.Fitness, weights=(-1.0,))
    if not hasattr(creator, "BitIndividual"):
        creator.create("BitIndividual", list, fitness=creator.FitnessMin)
    tb = base.Toolbox()
    tb.register("bit", random.randint, 0, 1)
    tb.register("individual", tools.initRepeat, creator.BitIndividual, tb.bit,
                microga_eval.CHROMOSOME_BITS)
    tb.register("population", tools.initRepeat, list, tb.individual)
    tb.register("mate", tools.cxTwoPoint)
    tb.register("mutate", tools.mutFlipBit, indpb=INDPB)
    tb.register("select", tools.selTournament, tournsize=TOURNAMENT)

    settings = {"population": POPULATION, "cxpb": CXPB, "mutpb": MUTPB, "indpb": INDPB,
                "crossover": "cxTwoPoint", "mutation": "mutFlipBit",
                "selection": f"selTournament({TOURNAMENT})"}
    with microga_eval.Evaluator(args.microga, args.world, args.budget, args.jobs,
                                args.stop_at_goal) as ev:
        # eaSimple maps toolbox.evaluate over the invalid individuals of a
        # generation; one map call is one batch through microga eval
        def batch_map(_func, inds):
            inds = list(inds)
            fits = ev.evaluate(["".join(map(str, ind)) for ind in inds])
            return [(f,) for f in fits]
        tb.register("evaluate", lambda ind: None)   # never called: batch_map does the work
        tb.register("map", batch_map)
        pop = tb.population(n=POPULATION)
        try:
            algorithms.eaSimple(pop, tb, cxpb=CXPB, mutpb=MUTPB, ngen=GENERATIONS_MAX,
                                verbose=False)
        except microga_eval.Stop:
            pass
        summary = ev.write_run(args.out, "deap-ga", args.seed, settings)
    if not args.quiet:
        print(f"deap-ga {args.world} seed {args.seed}: best {summary['best_distance_m']:.4f} m, "
              f"goal {'reached at evaluation ' + str(summary['evaluations_to_goal']) if summary['reached_goal'] else 'not reached'}, "
              f"{summary['evaluations']} evaluations, {summary['wall_seconds']:.1f} s")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    microga_eval.common_args(ap)
    return run(ap.parse_args())


if __name__ == "__main__":
    sys.exit(main())
