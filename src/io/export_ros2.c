/* `microga export --format ros2`: a Python rclpy node for any ROS 2 robot
 * that takes geometry_msgs/Twist on cmd_vel (a TurtleBot3, a Pioneer with
 * a ROS driver, a Gazebo robot under gazebo_ros_diff_drive).
 *
 *   python3 plan.py [--topic cmd_vel] [--linear M_S] [--angular RAD_S]
 *                   [--settle S] [--rate HZ] [ROS arguments]
 *
 * The plan is open loop like the Tuk-Tuk programs: each turn is a spin at
 * --angular for |angle| / angular seconds, each advance a drive at --linear
 * for distance / linear seconds, republished at --rate Hz (drivers that stop
 * on a command timeout keep going), then a zero twist and --settle seconds
 * of rest. The defaults are the calibration's speeds at its percentages.
 * The end of the plan, Ctrl-C and SIGTERM all publish a zero twist before
 * the node shuts down. Names from the export info reach only '#' comments,
 * as printable ASCII; the plan is numbers. */
#include "export_int.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "microga/common.h"

#define MG_ROS2_RATE_HZ 20.0 /* twist republish rate: well inside a 0.5 s driver timeout */

/* s as a printable-ASCII comment: anything else becomes '?' */
static void asciiComment(const char *s, char *out, size_t size) {
  size_t n = 0;
  for (; s && *s && n + 1 < size; s++) {
    unsigned char c = (unsigned char)*s;
    out[n++] = c >= 0x20 && c < 0x7f ? (char)c : '?';
  }
  out[n] = '\0';
}

/* the shortest %g that reads back to the same double (Python reads it alike) */
static const char *num(double v, char buf[32]) {
  for (int digits = 15; digits <= 17; digits++) {
    snprintf(buf, 32, "%.*g", digits, v);
    if (strtod(buf, NULL) == v) break;
  }
  return buf;
}

static void header(const mgPlan *plan, const mgExportInfo *info, const mgCalibration *cal,
                   double m_s, double rad_s, FILE *fp) {
  char safe[4200], a[32], b[32];
  fprintf(fp, "#!/usr/bin/env python3\n"
              "# ROS 2 (rclpy) program: drives a microga plan of %d commands on a\n"
              "# geometry_msgs/Twist topic, open loop, each command timed from its speed.\n",
          plan->n);
  asciiComment(info->version ? info->version : MICROGA_VERSION, safe, sizeof safe);
  fprintf(fp, "# exported by microga %s\n", safe);
  if (info->world) {
    asciiComment(info->world, safe, sizeof safe);
    fprintf(fp, "# world: %s\n", safe);
  }
  if (info->has_seed) fprintf(fp, "# seed: %llu\n", (unsigned long long)info->seed);
  if (info->chromosome) {
    asciiComment(info->chromosome, safe, sizeof safe);
    fprintf(fp, "# chromosome: %s\n", safe);
  }
  if (info->has_prediction)
    fprintf(fp, "# predicted final pose (simulation): x %.4f m, y %.4f m, yaw %.2f deg%s\n",
            info->final_x_m, info->final_y_m, info->final_yaw_deg,
            info->collided ? " (touched an obstacle)" : "");
  if (info->has_spread)
    fprintf(fp, "# under the robot's spread (simulation): %.1f %% of %ld executions reached the goal\n",
            100 * info->spread_success_rate, info->spread_samples);
  asciiComment(cal->source, safe, sizeof safe);
  fprintf(fp, "# default speeds from the calibration %s:\n"
              "#   advance at %d %% = %s m/s, turn at %d %% = %s rad/s\n"
              "# Measure your robot and export again with --calibration, or pass\n"
              "# --linear / --angular.\n"
              "#\n"
              "# usage: python3 plan.py [--topic cmd_vel] [--linear M_S] [--angular RAD_S]\n"
              "#                        [--settle S] [--rate HZ] [ROS arguments]\n",
          safe, cal->advance_percent, num(m_s, a), cal->turn_percent, num(rad_s, b));
}

/* the Python after the plan table: argument parsing, the timed loop, stopping */
static const char *const kRos2Body =
    "\n"
    "\n"
    "def parse_args(argv):\n"
    "    p = argparse.ArgumentParser(description='Drive a microga plan on a Twist topic.')\n"
    "    p.add_argument('--topic', default=TOPIC, help='Twist topic (default %(default)s)')\n"
    "    p.add_argument('--linear', type=float, default=LINEAR_M_S,\n"
    "                   help='advance speed, m/s (default %(default)s)')\n"
    "    p.add_argument('--angular', type=float, default=ANGULAR_RAD_S,\n"
    "                   help='turn rate, rad/s (default %(default)s)')\n"
    "    p.add_argument('--settle', type=float, default=SETTLE_S,\n"
    "                   help='rest after each command, s (default %(default)s)')\n"
    "    p.add_argument('--rate', type=float, default=RATE_HZ,\n"
    "                   help='twist republish rate, Hz (default %(default)s)')\n"
    "    args, ros_args = p.parse_known_args(argv)\n"
    "    for name in ('linear', 'angular', 'rate'):\n"
    "        v = getattr(args, name)\n"
    "        if not (math.isfinite(v) and v > 0):\n"
    "            p.error('--%s must be a positive number' % name)\n"
    "    if not (math.isfinite(args.settle) and args.settle >= 0):\n"
    "        p.error('--settle must not be negative')\n"
    "    return args, ros_args\n"
    "\n"
    "\n"
    "def steps(args):\n"
    "    \"\"\"(command text, linear m/s, angular rad/s, seconds) for each command\"\"\"\n"
    "    for kind, value in PLAN:\n"
    "        if kind == 'turn':\n"
    "            rad = math.radians(value)\n"
    "            yield ('turn %g' % value, 0.0, math.copysign(args.angular, rad),\n"
    "                   abs(rad) / args.angular)\n"
    "        else:\n"
    "            yield ('advance %g' % value, args.linear, 0.0, value / 100.0 / args.linear)\n"
    "\n"
    "\n"
    "def main(argv=None):\n"
    "    args, ros_args = parse_args(sys.argv[1:] if argv is None else argv)\n"
    "    # SIGTERM ends the plan as Ctrl-C does: with a zero twist\n"
    "    signal.signal(signal.SIGTERM, lambda signum, frame: (_ for _ in ()).throw(KeyboardInterrupt))\n"
    "    try:  # keep rclpy's own SIGINT handler out: the stop must still be published\n"
    "        from rclpy.signals import SignalHandlerOptions\n"
    "        rclpy.init(args=ros_args, signal_handler_options=SignalHandlerOptions.NO)\n"
    "    except ImportError:\n"
    "        rclpy.init(args=ros_args)\n"
    "    node = rclpy.create_node('microga_plan')\n"
    "    pub = node.create_publisher(Twist, args.topic, 10)\n"
    "\n"
    "    def send(v, w):\n"
    "        t = Twist()\n"
    "        t.linear.x = float(v)\n"
    "        t.angular.z = float(w)\n"
    "        pub.publish(t)\n"
    "\n"
    "    code = 0\n"
    "    try:\n"
    "        for i, (text, v, w, seconds) in enumerate(steps(args)):\n"
    "            node.get_logger().info('command %d of %d: %s (%.3f s)' % (i + 1, len(PLAN), text, seconds))\n"
    "            end = time.monotonic() + seconds\n"
    "            while seconds > 0:\n"
    "                left = end - time.monotonic()\n"
    "                if left <= 0:\n"
    "                    break\n"
    "                send(v, w)\n"
    "                time.sleep(min(left, 1.0 / args.rate))\n"
    "            send(0.0, 0.0)\n"
    "            time.sleep(args.settle)\n"
    "    except KeyboardInterrupt:\n"
    "        print('plan: interrupted: stopping', file=sys.stderr)\n"
    "        code = 130\n"
    "    finally:\n"
    "        send(0.0, 0.0)\n"
    "        node.destroy_node()\n"
    "        rclpy.shutdown()\n"
    "    return code\n"
    "\n"
    "\n"
    "if __name__ == '__main__':\n"
    "    sys.exit(main())\n";

void mgExport_writeRos2(const mgPlan *plan, const mgExportInfo *info, const mgCalibration *cal,
                        FILE *fp) {
  double cm_s = 0, deg_s = 0;
  if (mgCalibration_speedCmS(cal, cal->advance_percent, &cm_s, NULL) != 0) cm_s = 0;
  if (mgCalibration_turnDegS(cal, cal->turn_percent, &deg_s, NULL) != 0) deg_s = 0;
  double m_s = cm_s / 100.0, rad_s = deg_s * MG_RAD_PER_DEG;
  char a[32];
  header(plan, info, cal, m_s, rad_s, fp);
  fputs("import argparse\n"
        "import math\n"
        "import signal\n"
        "import sys\n"
        "import time\n"
        "\n"
        "import rclpy\n"
        "from geometry_msgs.msg import Twist\n"
        "\n"
        "TOPIC = 'cmd_vel'\n",
        fp);
  fprintf(fp, "LINEAR_M_S = %s  # advance speed\n", num(m_s, a));
  fprintf(fp, "ANGULAR_RAD_S = %s  # turn rate\n", num(rad_s, a));
  fprintf(fp, "SETTLE_S = %s  # rest after each command\n", num(cal->settle_s, a));
  fprintf(fp, "RATE_HZ = %s  # twist republish rate\n", num(MG_ROS2_RATE_HZ, a));
  fputs("\n# the plan: ('turn', degrees, + = counter-clockwise) or ('advance', centimetres)\n"
        "PLAN = [\n",
        fp);
  for (int i = 0; i < plan->n; i++) {
    const mgCommand *c = &plan->cmd[i];
    fprintf(fp, "    ('%s', %s),\n", c->type == MG_CMD_TURN ? "turn" : "advance", num(c->value, a));
  }
  fputs("]", fp);
  fputs(kRos2Body, fp);
}
