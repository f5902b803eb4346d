#!/usr/bin/env bash
# The three places a user reads the command line agree: every option in a
# subcommand's own `--help` synopsis is in that subcommand's lines of the
# top-level `microga --help` and of the man page's SYNOPSIS (batch's run
# options may stand as "[run options]"); --algorithms is optional in each;
# both the top-level help and the man page state the default budget with the
# numbers the run uses (include/microga/run.h, robust_policy.h); `--help` after other options
# prints the usage; batch --help describes its options and exit statuses;
# every key eval prints is documented.
set -euo pipefail
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf -- "$tmp"' EXIT

"$bin" --help > "$tmp/top.txt"
for sub in world replay eval export render batch; do
  "$bin" "$sub" --help > "$tmp/$sub.txt"
done
if command -v man > /dev/null; then
  LC_ALL=C MANWIDTH=80 man -l "$src/docs/microga.1" > "$tmp/page.txt" 2> /dev/null
else
  echo "note: no man (man-db); the man page's synopsis is not checked"
  : > "$tmp/page.txt"
fi

python3 - "$tmp" "$src" <<'EOF'
import re, sys
tmp, src = sys.argv[1], sys.argv[2]
read = lambda name: open(f"{tmp}/{name}").read()
errors = []

def options(text):
    return set(re.findall(r"(?<![A-Za-z0-9-])(--?[a-z][a-z-]*)", text))

def synopsis_of_sub(text):
    # a subcommand's own --help: its "usage:" line and the indented lines after it
    lines = text.splitlines()
    out = [lines[0]]
    for line in lines[1:]:
        if not line.startswith(" ") or line.lstrip().startswith("--") and "  " in line.strip():
            break
        out.append(line)
    # "(-o FILE is also --output FILE ...)": an alias, not a separate option
    return re.sub(r"\([^()]*is also[^()]*\)", "", "\n".join(out))

def blocks(text, starts, indent):
    # the lines of each "microga SUB" entry of a synopsis
    found, cur = {}, None
    for line in text.splitlines():
        m = re.match(r"^\s*microga (\S+)", line)
        if m and len(line) - len(line.lstrip()) <= indent:
            cur = m.group(1)
            found.setdefault(cur, "")
        elif not line.strip() or (len(line) - len(line.lstrip()) < indent - 2):
            cur = None
        if cur:
            found[cur] += line + "\n"
    return found

top = read("top.txt")
top_blocks = blocks(top.split("\n\n")[0], None, 2)
page = read("page.txt")
page_syn = ""
if page:
    m = re.search(r"\nSYNOPSIS\n(.*?)\n\S", page, re.S)
    page_syn = m.group(1)
page_blocks = {}
for line in page_syn.splitlines():
    m = re.match(r"^ {7}microga (\S+)", line)
    if m:
        cur = m.group(1)
        page_blocks.setdefault(cur, "")
    page_blocks[cur] += line + "\n"

run_options = {"--generations", "--cycle", "--moves", "--goal", "--tolerance",
               "--stop-at-goal", "--restart", "--robust"}
for sub in ["world", "replay", "eval", "export", "render", "batch"]:
    want = options(synopsis_of_sub(read(f"{sub}.txt")))
    for where, bl in [("microga --help", top_blocks), ("the man page's SYNOPSIS", page_blocks)]:
        if where.startswith("the man") and not page:
            continue
        have = bl.get(sub)
        if have is None:
            errors.append(f"{where} has no 'microga {sub}' entry")
            continue
        missing = want - options(have)
        if "run options" in have:
            missing -= run_options
        if missing:
            errors.append(f"{where}: microga {sub} lacks {' '.join(sorted(missing))}")

# --algorithms is optional (default microga) in every synopsis
for where, text in [("microga --help", top_blocks.get("batch", "")),
                    ("microga batch --help", read("batch.txt")),
                    ("the man page", page_blocks.get("batch", "[--algorithms") if page else "[--algorithms")]:
    if "[--algorithms" not in text.replace("\n", " "):
        errors.append(f"{where}: --algorithms is not shown as optional")

# the default budget, as the run defines it
run_h = open(f"{src}/include/microga/run.h").read()
policy_h = open(f"{src}/include/microga/robust_policy.h").read()
gens = int(re.search(r"#define MG_RUN_ROBUST_GENERATIONS (\d+)", run_h).group(1))
sims = int(re.search(r"#define MG_POLICY_SIMULATIONS (\d+)L?", policy_h).group(1))
per_move = int(re.search(r"#define MG_POLICY_PER_MOVE (\d+)L?", policy_h).group(1))
k = int(re.search(r"#define MG_RUN_ROBUST_DEFAULT (\d+)", run_h).group(1))
flat_page = " ".join(page.split())
for where, text in [("microga --help", " ".join(top.split())), ("the man page", flat_page)]:
    if where == "the man page" and not page:
        continue
    for phrase in [f"{gens} generations", f"{sims:,} simulations", f"{per_move:,} simulations a move",
                   f"--robust {k}"]:
        if phrase not in text:
            errors.append(f"{where} does not say the default budget's '{phrase}'")

# batch --help: a line per option and the exit statuses
batch = read("batch.txt")
for opt in ["--worlds", "--seeds", "--algorithms", "--out", "--jobs", "--quiet", "--expect",
            "--expect-reach"]:
    if not re.search(rf"^  {re.escape(opt)}\s", batch, re.M):
        errors.append(f"microga batch --help does not describe {opt}")
for status in ["0 done", "1 runtime failure", "2 usage error", "3 bad input file", "4 a regression"]:
    if status not in " ".join(batch.split()):
        errors.append(f"microga batch --help lacks exit status '{status}'")

for e in errors:
    print("FAIL:", e)
sys.exit(1 if errors else 0)
EOF

# --help after other options prints the usage for every subcommand (the
# optimiser's own parser: see the run's options)
for late in "world --world maze2.world" "replay --world maze2.world" "eval --world maze2.world" \
            "export --format text" "render --world maze2.world" "batch --worlds maze2.world"; do
  read -r -a args <<< "$late"
  "$bin" "${args[@]}" --help > "$tmp/late.txt" 2> "$tmp/late.err" ||
    { echo "FAIL: microga $late --help exits $?"; cat "$tmp/late.err"; exit 1; }
  grep -q "^usage: microga ${args[0]}" "$tmp/late.txt" || { echo "FAIL: microga $late --help"; exit 1; }
done
# every key eval prints is documented in the man page and docs/simulation.md
printf '%0144d\n' 0 | "$bin" eval --world maze2.world --jobs 1 > "$tmp/eval.json"
python3 - "$tmp/eval.json" "$src" <<'EOF'
import json, sys
# a key counts as documented where the page sets it in bold (.B/.BR lines)
keys = json.loads(open(sys.argv[1]).readline()).keys()
page = open(f"{sys.argv[2]}/docs/microga.1").read().replace("\\-", "-")
sim = open(f"{sys.argv[2]}/docs/simulation.md").read()
bold = {w for line in page.splitlines() if line.startswith(".B") for w in line.split()}
bad = [k for k in keys if k not in bold or f"`{k}`" not in sim]
if bad:
    sys.exit(f"FAIL: eval prints {', '.join(bad)}, undocumented in the man page or simulation.md")
EOF
echo "help_agree: ok"
