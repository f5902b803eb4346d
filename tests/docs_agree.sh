#!/usr/bin/env bash
# What the documents say about the shipped files matches the files: each
# world's header comment gives the physics step its <max_step_size> has;
# every shipped world is in docs/worlds.md's table and the man page's
# --world list; worlds.md gives the inner-wall counts scripts/gen-maze draws;
# the README's account of scripts/test names each stage that script runs;
# the man page's ENVIRONMENT lists exactly the MICROGA_ variables src/ reads.
set -euo pipefail
src=$2
python3 - "$src" <<'EOF'
import glob, os, re, sys
src = sys.argv[1]
errors = []
worlds_md = open(f"{src}/docs/worlds.md").read()
page = open(f"{src}/docs/microga.1").read().replace("\\-", "-")
for path in sorted(glob.glob(f"{src}/worlds/*.world")):
    name = os.path.basename(path)
    text = open(path).read()
    step = re.search(r"<max_step_size>\s*([0-9.]+)\s*</max_step_size>", text)
    said = re.search(r"step ([0-9.]+) s", text.split("-->", 1)[0])
    if step and said and float(step.group(1)) != float(said.group(1)):
        errors.append(f"{name}: the comment says a {said.group(1)} s step, "
                      f"<max_step_size> is {step.group(1)}")
    if not re.search(rf"^\| `{re.escape(name)}` \|", worlds_md, re.M):
        errors.append(f"{name} is not in docs/worlds.md's table of shipped worlds")
    if name not in page:
        errors.append(f"{name} is not in the man page")

gen = open(f"{src}/scripts/gen-maze").read()
counts = sorted(set(int(c) for c in re.search(r"count = rng\.choice\(\[([0-9, ]+)\]\)", gen)
                    .group(1).split(",")))
phrase = " or ".join(str(c) for c in counts) + " inner walls"
if phrase not in " ".join(worlds_md.split()):
    errors.append(f"docs/worlds.md does not say gen-maze's '{phrase}'")

script = open(f"{src}/scripts/test").read()
readme = " ".join(open(f"{src}/README.md").read().split())
stages = {"cppcheck": "cppcheck", "MICROGA_SANITIZE=ON": "AddressSanitizer",
          "MICROGA_MPI=ON": "MPI"}
for command, word in stages.items():
    if command in script and word not in readme:
        errors.append(f"scripts/test runs {command}, the README does not say {word}")
# the man page's ENVIRONMENT names every MICROGA_ variable the sources
# read ("MICROGA_X" as a string: getenv's argument or a list of them), and
# no variable that none reads
env = re.search(r"^\.SH ENVIRONMENT\n(.*?)^\.SH ", page, re.M | re.S)
listed = set(re.findall(r"^\.B[R]? (MICROGA_[A-Z_]+)", env.group(1), re.M)) if env else set()
read = set()
for path in glob.glob(f"{src}/src/**/*.c", recursive=True):
    read |= set(re.findall(r'"(MICROGA_[A-Z_]+)"', open(path).read()))
if not read:
    errors.append("no MICROGA_ variable found in src/ (the search is broken)")
for v in sorted(read - listed):
    errors.append(f"src/ reads {v}, the man page's ENVIRONMENT does not list it")
for v in sorted(listed - read):
    errors.append(f"the man page's ENVIRONMENT lists {v}, nothing in src/ reads it")
for e in errors:
    print("FAIL:", e)
sys.exit(1 if errors else 0)
EOF
echo "docs_agree: ok"
