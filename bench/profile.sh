#!/usr/bin/env bash
# Where an optimiser run's CPU goes: perf samples of the whole process tree
# (parent and pool workers), each put in the first category whose function
# is on its call chain, from the leaf up, in the order of the table below,
# and the kernel's share split into page faults (copy-on-write or not),
# fork and other system calls. At 250 samples per CPU second a category's
# samples / 250 are its CPU seconds.
#
# usage: bench/profile.sh MICROGA_BINARY [MICROGA ARGS...]
#   e.g. bench/profile.sh build/microga --world maze2.world --seed 1 --jobs 2 --algorithm paper
# Needs perf and a binary with frame information (-g); ODE's own frames are
# unwound with DWARF call graphs. MICROGA_PREFIX_REUSE passes through.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
bin=$1
shift
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export MICROGA_WORLD_PATH=${MICROGA_WORLD_PATH:-$repo/worlds}
perf record -q -F 250 --call-graph dwarf,8192 -o "$work/perf.data" -- \
  "$bin" "$@" --quiet --out "$work/run" > /dev/null 2> "$work/perf.err" ||
  { cat "$work/perf.err" >&2; exit 1; }
cat > "$work/split.py" <<'PY'
import collections, re, sys
# (category, function name prefixes): the first one found on the chain wins
order = [("fork", ("_Fork", "kernel_clone")),
         ("exit", ("do_exit", "exit_mmap", "do_group_exit")),
         ("ODE step (dWorldStep)", ("dWorldStep", "dWorldQuickStep")),
         ("collision (dSpaceCollide2, near callback)", ("dSpaceCollide2", "nearCallback")),
         ("building / destroying the ODE world", ("buildSim", "destroySim")),
         ("snapshot capture / restore", ("mgSnapshot_", "saveSnapshot")),
         ("prefix cache and its wire", ("mgPrefix",)),
         ("state log write / read", ("mgStatelog", "mgSim_logHeader", "finish")),
         ("the rest of the stepping loop", ("runPlan",)),
         ("socket, poll", ("mgWire", "__poll", "poll")),
         ("dynamic linking", ("_dl_",))]
kernel = [("page faults, copy-on-write", lambda f: "asm_exc_page_fault" in f and "do_wp_page" in f),
          ("page faults, other", lambda f: "asm_exc_page_fault" in f),
          ("fork system call", lambda f: "kernel_clone" in f),
          ("other system calls", lambda f: "do_syscall_64" in f)]
cat, ker, roles = collections.Counter(), collections.Counter(), collections.Counter()
parent = None
def flush(pid, frames):
    global parent
    if pid is None:
        return
    parent = pid if parent is None else parent
    role = "parent" if pid == parent else "worker"
    roles[role] += 1
    names = [f.split("+")[0] for f in frames]
    name = next((c for c, keys in order if any(n.startswith(keys) for n in names)), "other")
    cat[(role, name)] += 1
    fs = set(names)
    ker[(role, next((k for k, test in kernel if test(fs)), "user space"))] += 1
pid, frames = None, []
for line in sys.stdin:
    if not line.strip():
        flush(pid, frames); pid, frames = None, []
    elif not line[0].isspace():
        flush(pid, frames); pid, frames = int(line.split()[1]), []
    else:
        p = line.split(None, 1)
        if len(p) == 2:
            frames.append(p[1].split(" (")[0].strip())
flush(pid, frames)
n = sum(roles.values())
print(f"{n} samples ({n / 250:.1f} CPU s): parent {100 * roles['parent'] / n:.1f}%, "
      f"workers {100 * roles['worker'] / n:.1f}%\n")
print("| process | where | share of CPU | CPU s |")
print("|---|---|---|---|")
for (role, name), c in sorted(cat.items(), key=lambda x: -x[1]):
    print(f"| {role} | {name} | {100 * c / n:.1f}% | {c / 250:.2f} |")
print("\n| process | kernel or user | share of CPU |")
print("|---|---|---|")
for (role, name), c in sorted(ker.items()):
    print(f"| {role} | {name} | {100 * c / n:.1f}% |")
PY
perf script -i "$work/perf.data" -F comm,pid,ip,sym 2> /dev/null | python3 "$work/split.py"
python3 - "$work/run/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"\nrun: {s['evaluations']} evaluations, {s['simulations']} simulations, "
      f"{s['simulated_steps']:,} steps simulated, {s['reused_steps']:,} reused")
PY
