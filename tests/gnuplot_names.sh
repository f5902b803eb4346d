#!/usr/bin/env bash
# Names never run as gnuplot commands, and still draw: a newline in a
# single-quoted gnuplot string would start a command line of its own
# (gnuplot reading a script goes on after an error; '!cmd' runs a shell),
# a backquote runs a command inside a double-quoted one, and gnuplot 5.4
# misreads doubled quotes. `microga batch` with such world names or --out,
# and scripts/plot-convergence with such run directories, titles and -o,
# must draw the PNG and run nothing. Without gnuplot the test is skipped
# (exit 77).
# usage: gnuplot_names.sh MICROGA SOURCE_DIR
set -euo pipefail
if ! command -v gnuplot >/dev/null 2>&1; then
  echo "SKIP: gnuplot is not installed" >&2
  exit 77
fi
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
fail() { echo "FAIL: $*" >&2; exit 1; }
cd "$tmp"
is_png() { [[ "$(head -c 4 "$1" 2>/dev/null | tail -c 3)" == PNG ]]; }
pwned() { compgen -G 'PWN*' >/dev/null; }
batch() { "$bin" batch --seeds 1 --generations 1 --moves 3 --robust 0 --jobs 1 --quiet "$@"; }

# each in a world name, so in a panel's title and in its run directory's path
names=($'x\n!touch PWNED1\n' $'x\r!touch PWNED2\r' "q'!touch PWNED3 #" "q''''!touch PWNED4 #"
  'b`touch PWNED5`' 'd"!touch PWNED6 #' 'm@x $y\z ^_{}')
for k in "${!names[@]}"; do
  name=${names[$k]}
  cp "$src/worlds/obstacle1.world" "$name.world"
  st=0
  batch --worlds "$name.world" --out "b$k" 2>err.txt || st=$?
  ! pwned || fail "world name $k ran a shell command through gnuplot"
  [[ $st -eq 0 ]] || fail "batch of world $k: $(cat err.txt)"
  is_png "b$k/convergence.png" || fail "no convergence.png for world name $k: $(cat err.txt)"
done
# a newline in --out only
mkdir -p $'o\n!touch PWNED7\n'
cp "$src/worlds/obstacle1.world" plain.world
batch --worlds plain.world --out $'o\n!touch PWNED7\n/b' 2>err.txt || fail "batch: $(cat err.txt)"
! pwned || fail "an --out path ran a shell command through gnuplot"
is_png $'o\n!touch PWNED7\n/b/convergence.png' || fail "no convergence.png under a hostile --out"

# scripts/plot-convergence: a run directory, a title, an output path
plot=$src/scripts/plot-convergence
run=$(ls -d b0/microga/*)
for k in "${!names[@]}"; do
  dir="pc${names[$k]//\//_}"
  mkdir -p "$dir"
  cp "$run"/convergence.csv "$run"/summary.json "$dir/"
  st=0
  "$plot" "$dir" -o "$dir/c.png" --title "t${names[$k]}" 2>err.txt || st=$?
  ! pwned || fail "plot-convergence ran a command from name $k"
  [[ $st -eq 0 ]] || fail "plot-convergence with name $k: $(cat err.txt)"
  is_png "$dir/c.png" || fail "plot-convergence drew nothing for name $k"
done
echo "gnuplot_names: all checks passed"
