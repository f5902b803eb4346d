#!/usr/bin/env bash
# scripts/gen-maze: the move count it accepts stages by, checked against
# hand-counted cases (a 50 cm move, turning free, the robot inflated by
# 0.106 m, the goal reached within 0.2 m); the same seed writes the same
# bytes; every stage says how many moves it needs, no more than asked, and
# loads in microga with its 4 outer and 2-3 inner walls; grid mazes with
# --moves N need exactly N moves (hand-counted corridors, and the written
# maze recounted), load with every wall, and are the same bytes for a seed;
# bad options exit 2.
set -euo pipefail
bin=$1
src=$2
gen="$src/scripts/gen-maze"
if ! command -v python3 > /dev/null; then
  echo "SKIP: no python3"
  exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf -- "$tmp"' EXIT
export PYTHONDONTWRITEBYTECODE=1

python3 - "$gen" <<'PY'
import importlib.machinery, importlib.util, sys
loader = importlib.machinery.SourceFileLoader("gen_maze", sys.argv[1])
gm = importlib.util.module_from_spec(importlib.util.spec_from_loader("gen_maze", loader))
loader.exec_module(gm)
box = [("n", 1.0, 0.75, 3.01, 0.01), ("s", 1.0, -0.75, 3.01, 0.01),
       ("w", -0.5, 0.0, 0.01, 1.5), ("e", 2.5, 0.0, 0.01, 1.5)]
def moves(walls, goal, most=6):
    return gm.moves_needed(walls, (0.0, 0.0), goal, -0.5, 2.5, -0.75, 0.75, most)
cases = [
    # (what, walls, goal, most, moves): straight on, the goal reached 0.2 m short
    ("open, goal 0.6 m ahead (0.4 m to drive)", box, (0.6, 0.0), 6, 1),
    ("open, goal 0.75 m ahead (0.55 m)", box, (0.75, 0.0), 6, 2),
    ("open, goal 1.1 m ahead (0.9 m)", box, (1.1, 0.0), 6, 2),
    ("open, goal 2 m ahead (1.8 m)", box, (2.0, 0.0), 6, 4),
    ("open, goal 2 m ahead, at most 3", box, (2.0, 0.0), 3, None),
    # a 40 cm post at x = 0.35 blocks the single move to a goal 0.6 m ahead
    ("post across a one-move line", box + [("p", 0.35, 0.0, 0.01, 0.4)], (0.6, 0.0), 6, 2),
    ("a wall closing the stage", box + [("x", 1.0, 0.0, 0.01, 1.5)], (2.0, 0.0), 6, None),
    # a wall across at x = 1 with a central opening: 32 cm lets the 21.2 cm
    # robot through on the straight line, 18 cm does not
    ("a 32 cm opening", box + [("x1", 1.0, 0.455, 0.01, 0.59), ("x2", 1.0, -0.455, 0.01, 0.59)],
     (2.0, 0.0), 6, 4),
    ("an 18 cm opening", box + [("x1", 1.0, 0.42, 0.01, 0.66), ("x2", 1.0, -0.42, 0.01, 0.66)],
     (2.0, 0.0), 6, None),
    # maze2's inner walls: x = 0.5 (y -0.75..0) and x = 1.0 (y 0..0.75)
    ("maze2", box + [("a", 0.5, -0.375, 0.01, 0.75), ("b", 1.0, 0.375, 0.01, 0.75)], (2.0, 0.0), 6, 4),
]
bad = 0
for what, walls, goal, most, want in cases:
    got = moves(walls, goal, most)
    print(f"{what}: {got} moves")
    if got != want:
        print(f"  FAIL: want {want}")
        bad += 1
# grid corridors of 1 m cells, from (0.5, 0.5): a 3 x 1 m corridor to a goal
# at (2.5, 0.5) is 2 m, 1.8 m to drive: 4 moves; round the end of a wall
# from (1, 0) to (1, 1) to (1.5, 0.5) the way passes x = 1 above y = 1.106,
# 0.79 m from the start and 0.59 m from the goal's edge: 2 moves each side,
# 4 (3 would cut the corner); a 2 x 2 m box with nothing inside reaches
# (1.5, 1.5) in 3 (1.21 m of diagonal to drive)
def grid(size, inner, goal, most=20):
    walls = gm.outer_walls(size) + [("w",) + w for w in inner]
    return gm.moves_needed(walls, (0.5, 0.5), goal, 0.0, size, 0.0, size, most)
grid_cases = [
    ("3 m corridor", lambda: gm.moves_needed(
        [("n", 1.5, 1.0, 3.01, 0.01), ("s", 1.5, 0.0, 3.01, 0.01), ("w", 0.0, 0.5, 0.01, 1.0),
         ("e", 3.0, 0.5, 0.01, 1.0)], (0.5, 0.5), (2.5, 0.5), 0.0, 3.0, 0.0, 1.0, 20), 4),
    ("round a 1 m wall", lambda: grid(2.0, [(1.0, 0.5, 0.01, 1.0)], (1.5, 0.5)), 4),
    ("open 2 m box", lambda: grid(2.0, [], (1.5, 1.5)), 3),
]
for what, count, want in grid_cases:
    got = count()
    print(f"{what}: {got} moves")
    if got != want:
        print(f"  FAIL: want {want}")
        bad += 1
sys.exit(1 if bad else 0)
PY

# the same seed writes the same bytes
python3 "$gen" --seed 7 -o "$tmp/a.world"
python3 "$gen" --seed 7 > "$tmp/b.world"
cmp "$tmp/a.world" "$tmp/b.world"

check_set() {  # DIR MOST: every world needs at most MOST moves and loads
  local dir=$1 most=$2 n=0
  for w in "$dir"/*.world; do
    m=$(sed -n 's/.*reached in \([0-9]\) moves of at most 0.5 m.*/\1/p' "$w")
    [ -n "$m" ] && [ "$m" -le "$most" ] || { echo "FAIL: $w needs '$m' moves, want <= $most"; exit 1; }
    walls=$("$bin" world --world "$w" | grep -c '^obstacle .*wall')
    [ "$walls" -ge 6 ] && [ "$walls" -le 7 ] || { echo "FAIL: $w loads $walls walls"; exit 1; }
    n=$((n + 1))
  done
  [ "$n" -eq 2 ] || { echo "FAIL: $n worlds in $dir"; exit 1; }
  echo "$dir: $n worlds, at most $most moves each"
}
python3 "$gen" --set "$tmp/set" --count 2 --first-seed 1000 > "$tmp/list"
[ "$(wc -l < "$tmp/list")" -eq 2 ]
check_set "$tmp/set" 4
python3 "$gen" --set "$tmp/set5" --count 2 --first-seed 1000 --max-moves 5 > /dev/null
check_set "$tmp/set5" 5

# grid mazes that need N moves: the comment says N, a recount of the walls
# as written says N (and N - 1 moves do not reach), the world loads with
# every wall, and a seed writes the same bytes
grid_check() {  # SIZE MOVES SEED
  local w="$tmp/grid-$1-$2-$3.world"
  python3 "$gen" --kind grid --size "$1" --moves "$2" --seed "$3" -o "$w"
  grep -q "reached in $2 moves of at most 0.5 m" "$w" || { echo "FAIL: $w: $(sed -n 3p "$w")"; exit 1; }
  python3 - "$gen" "$w" "$1" "$2" <<'PY'
import importlib.machinery, importlib.util, re, sys
loader = importlib.machinery.SourceFileLoader("gen_maze", sys.argv[1])
gm = importlib.util.module_from_spec(importlib.util.spec_from_loader("gen_maze", loader))
loader.exec_module(gm)
text = open(sys.argv[2]).read()
size, want = float(sys.argv[3]), int(sys.argv[4])
walls = []
for m in re.finditer(r'<model name="(\w+)">.*?<pose>(\S+) (\S+) .*?<size>(\S+) (\S+) ', text, re.S):
    walls.append((m[1], float(m[2]), float(m[3]), float(m[4]), float(m[5])))
assert len(walls) == 4 + 2 * int(size) * (int(size) - 1) - (int(size) ** 2 - 1), len(walls)
start, goal = (0.5, 0.5), (size - 0.5, size - 0.5)
got = gm.moves_needed(walls, start, goal, 0.0, size, 0.0, size, want)
assert got == want, (got, want)
assert gm.moves_needed(walls, start, goal, 0.0, size, 0.0, size, want - 1) is None
print(f"{sys.argv[2]}: {len(walls)} walls, {got} moves, not {want - 1}")
PY
  walls=$("$bin" world --world "$w" | grep -c '^obstacle .*wall')
  local want=$(( 4 + 2 * $1 * ($1 - 1) - ($1 * $1 - 1) ))
  [ "$walls" -eq "$want" ] || { echo "FAIL: $w loads $walls walls, want $want"; exit 1; }
}
grid_check 3 6 1
grid_check 4 12 1
python3 "$gen" --kind grid --size 4 --moves 12 --seed 1 | cmp - "$tmp/grid-4-12-1.world"

for bad in "--max-moves 0" "--max-moves 7" "--kind tree" "--moves 12" "--kind grid --moves 0" \
  "--kind grid --size 3 --cell 2 --moves 6"; do
  set +e
  python3 "$gen" $bad -o "$tmp/bad.world" 2> "$tmp/err"
  rc=$?
  set -e
  [ "$rc" -eq 2 ] || { echo "FAIL: gen-maze $bad exited $rc, want 2"; exit 1; }
  [ ! -e "$tmp/bad.world" ] || { echo "FAIL: gen-maze $bad wrote a world"; exit 1; }
done
echo "gen_maze: ok"
