#!/usr/bin/env bash
# Robust plans (--robust K) against nominal ones, per world: each seed's
# best plan validated on N = 200 perturbed executions of the validate
# stream in the full simulation (the run's own spread_success_rate).
#   bash bench/robust.sh [BINARY]     env: WORLDS, SEEDS, K, JOBS, OUT
# Prints one line per run and a table per world and mode: success rate
# (median, min), nominal distance, evaluations, simulations, wall s; then
# the targets (>= 95 % on every seed and a median >= 98 %; maze2 wall <= 60 s).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-$here/build/microga}
worlds=${WORLDS:-"obstacle1 obstacle2 maze2"}
seeds=${SEEDS:-"0 1 2 3 4 5 6 7 8 9"}
k=${K:-16}
jobs=${JOBS:-2}
out=${OUT:-$(mktemp -d)}
modes=${MODES:-"robust nominal"}
for w in $worlds; do
  for mode in $modes; do
    for s in $seeds; do
      d=$out/$mode/$w-$s
      [ -e "$d/summary.json" ] && continue
      extra=(--robust "$k")
      [ "$mode" = nominal ] && extra=(--spread-samples 200)
      "$bin" --world "$here/worlds/$w.world" --seed "$s" --jobs "$jobs" --out "$d" --quiet \
        "${extra[@]}" > /dev/null
      python3 -c "import json,sys; s=json.load(open('$d/summary.json')); print('$mode $w seed $s: success %.3f, distance %.4f m, %d evaluations, %d simulations, %.1f s' % (s['spread_success_rate'], s['best_distance_m'], s['evaluations'], s['simulations'], s['wall_seconds']))"
    done
  done
done
python3 - "$out" "$worlds" "$modes" <<'PY'
import json, os, statistics as st, sys
out, worlds, modes = sys.argv[1], sys.argv[2].split(), sys.argv[3].split()
print("\n| world | mode | success median | success min | nominal distance median (m) | evaluations | simulations | wall s median |")
print("|---|---|---|---|---|---|---|---|")
verdict = []
for w in worlds:
    for m in modes:
        runs = [json.load(open(os.path.join(out, m, d, "summary.json")))
                for d in sorted(os.listdir(os.path.join(out, m))) if d.startswith(w + "-")]
        if not runs: continue
        rate = [r["spread_success_rate"] for r in runs]
        print(f"| {w} | {m} | {100*st.median(rate):.1f}% | {100*min(rate):.1f}% | "
              f"{st.median(r['best_distance_m'] for r in runs):.4f} | "
              f"{st.median(r['evaluations'] for r in runs):.0f} | {st.median(r['simulations'] for r in runs):.0f} | "
              f"{st.median(r['wall_seconds'] for r in runs):.1f} |")
        if m == "robust":
            ok = min(rate) >= 0.95 and st.median(rate) >= 0.98 and all(r["reached_goal"] for r in runs)
            verdict.append(f"{w}: success >= 95% every seed, median >= 98%, nominal reach {sum(r['reached_goal'] for r in runs)}/{len(runs)}: {'met' if ok else 'not met'}")
            if w == "maze2":
                wall = st.median(r["wall_seconds"] for r in runs)
                verdict.append(f"maze2: median wall {wall:.1f} s <= 60 s: {'met' if wall <= 60 else 'not met'}")
print()
for v in verdict: print(v)
PY
