#!/usr/bin/env bash
# The exported program and the simulation are one model of the robot: the
# shipped calibration's ramps are the simulated Tuk-Tuk's (model.sdf's
# maxAcceleration and maxYawAcceleration), and on the README tour's plan
# (maze2, seed 7: tests/data/export/maze2-seed7.plan) the exported motion,
# every command's ramps included, lasts within 15 % of the simulated plan
# (measured: 7.43 s against 8.27 s; without the ramps it was 2.20 s), the
# program's settle after each command covers that command's ramp down, and
# the whole program is no shorter than the simulation.
set -euo pipefail
bin=$1
src=$2
plan=$src/tests/data/export/maze2-seed7.plan
tmp=$(mktemp -d)
trap 'rm -rf -- "$tmp"' EXIT
"$bin" replay --world maze2.world --plan "$plan" --json > "$tmp/sim.json"
"$bin" export --plan "$plan" --format json > "$tmp/export.json"
python3 - "$tmp/sim.json" "$tmp/export.json" "$src" <<'PYEOF'
import json, math, re, sys
sim = json.load(open(sys.argv[1]))
ex = json.load(open(sys.argv[2]))
src = sys.argv[3]
cal = ex["calibration"]
model = open(f"{src}/worlds/models/tuktuk/model.sdf").read()
acc = float(re.search(r"<maxAcceleration>([0-9.]+)<", model).group(1))          # m/s^2
yaw_acc = float(re.search(r"<maxYawAcceleration>([0-9.]+)<", model).group(1))  # rad/s^2
assert abs(cal["advance_accel_cm_s2"] - acc * 100) < 1e-9, (cal, acc)
assert abs(cal["turn_accel_deg_s2"] - math.degrees(yaw_acc)) < 1e-9, (cal, yaw_acc)

sim_s, motion_s, script_s = sim["sim_seconds"], ex["motion_duration_s"], ex["script_duration_s"]
bound = 0.15
assert abs(motion_s - sim_s) <= bound * sim_s, f"exported motion {motion_s:.3f} s, simulated {sim_s:.3f} s"
assert script_s >= sim_s, (script_s, sim_s)
# each command's ramp down (the time it keeps moving once its hold ends) fits in the settle
for c in ex["commands"]:
    if c["duration_s"] == 0:
        continue
    v, a = ((cal["advance_speed_cm_s"], cal["advance_accel_cm_s2"]) if c["type"] == "advance"
            else (cal["turn_rate_deg_s"], cal["turn_accel_deg_s2"]))
    ramp_down = min(v, a * c["duration_s"]) / a
    assert ramp_down <= ex["settle_s"] + 1e-12, (c, ramp_down, ex["settle_s"])
    # the hold covers the command's distance under symmetric ramps
    d = abs(c.get("centimetres", c.get("degrees")))
    t = c["duration_s"]
    covered = v * t if a * t >= v else a * t * t
    assert abs(covered - d) < 1e-9 * max(1, d), (c, covered)
print(f"export_sim_time: ok (motion {motion_s:.3f} s, simulated {sim_s:.3f} s, "
      f"program {script_s:.3f} s)")
PYEOF
