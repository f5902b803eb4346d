// A peer planner that never simulates: OMPL's RRT* on the plane for a disc
// of the robot's bounding radius, turned into a turn/advance plan.
//
//   1. RRT* (ompl::geometric::RRTstar) on R^2, one run of --iterations per
//      clearance weight w in --weights; the objective is path length
//      + w * integral of 1 / (clearance + 1 cm) ds (a MultiOptimization-
//      Objective of OMPL's PathLengthOptimizationObjective and a
//      StateCostIntegralObjective with motion cost interpolation).
//   2. Every path's vertices (long segments split every --split m), the
//      start and the goal become the nodes of a visibility graph. For a
//      margin m, an edge is a straight leg whose disc keeps m clear of every
//      obstacle; it costs ceil(length / 50 cm) moves. Dijkstra finds the
//      fewest moves; a binary search finds the largest m (capped at
//      --max-margin) whose fewest moves fit --moves.
//   3. Random nudges of single interior vertices, each kept when the legs'
//      smallest clearance grows and the moves still fit, widen the margin.
//   4. Each leg is one turn (the heading change, wrapped to +-180 deg) and
//      ceil(L / 50 cm) equal advances, with exact 0 deg turns between them.
//
// Input: the scene ompl_world.py writes (one item a line, see there).
// Output: the plan (`turn DEG` / `advance CM`, microga's plan format) on
// --plan FILE, and one JSON line on stdout: moves, margin_m, length_m,
// solved runs, seconds.
//
// usage: ompl_peer --scene FILE --plan FILE [--moves 6] [--seed 1]
//                  [--iterations 20000] [--weights 1,0.3,0.1,0.03,0]
//                  [--max-margin 0.15] [--nudges 4000] [--split 0.25]
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/objectives/StateCostIntegralObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <queue>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

constexpr double kMoveM = 0.5;            // the longest advance (m)
constexpr double kClearanceEpsM = 0.01;   // the 1 cm in 1 / (clearance + 1 cm)
constexpr double kGoalThresholdM = 0.02;  // RRT* ends this near the goal centre
constexpr double kCheckM = 0.005;         // the smallest step of a leg's check
constexpr double kMotionCheckM = 0.01;    // RRT*'s motion check step: far under a wall's band
constexpr double kBoundsPadM = 0.5;       // room round the obstacles (an open stage's way round)
constexpr double kNudgeM = 0.05;          // a nudge moves a vertex at most this far

struct P2 {
  double x, y;
};

struct Item {
  enum Kind { BOX, DISC, HALFPLANE } kind;
  double a, b, c, d, e;  // box: cx cy hx hy yaw; disc: cx cy r; halfplane: px py nx ny
};

struct Scene {
  double radius = 0, start_yaw = 0, tolerance = 0;
  P2 start{0, 0}, goal{0, 0};
  std::vector<Item> items;
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};  // the obstacles' extent
};

[[noreturn]] void die(const std::string &msg) {
  std::fprintf(stderr, "ompl_peer: %s\n", msg.c_str());
  std::exit(1);
}

void grow(Scene &s, double x, double y, double r) {
  s.lo[0] = std::min(s.lo[0], x - r), s.hi[0] = std::max(s.hi[0], x + r);
  s.lo[1] = std::min(s.lo[1], y - r), s.hi[1] = std::max(s.hi[1], y + r);
}

Scene readScene(const std::string &path) {
  std::ifstream in(path);
  if (!in) die("cannot read " + path);
  Scene s;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    n++;
    std::istringstream ls(line);
    std::string kind;
    if (!(ls >> kind)) continue;
    Item it{};
    bool ok = true;
    if (kind == "radius") ok = bool(ls >> s.radius);
    else if (kind == "start") ok = bool(ls >> s.start.x >> s.start.y >> s.start_yaw);
    else if (kind == "goal") ok = bool(ls >> s.goal.x >> s.goal.y >> s.tolerance);
    else if (kind == "box") {
      it.kind = Item::BOX;
      ok = bool(ls >> it.a >> it.b >> it.c >> it.d >> it.e);
      if (ok) s.items.push_back(it), grow(s, it.a, it.b, std::hypot(it.c, it.d));
    } else if (kind == "disc") {
      it.kind = Item::DISC;
      ok = bool(ls >> it.a >> it.b >> it.c);
      if (ok) s.items.push_back(it), grow(s, it.a, it.b, it.c);
    } else if (kind == "halfplane") {
      it.kind = Item::HALFPLANE;
      ok = bool(ls >> it.a >> it.b >> it.c >> it.d);
      if (ok) s.items.push_back(it);
    } else ok = false;
    if (!ok) die(path + ":" + std::to_string(n) + ": cannot read \"" + line + "\"");
  }
  if (!(s.radius > 0)) die(path + ": no robot radius");
  grow(s, s.start.x, s.start.y, 0), grow(s, s.goal.x, s.goal.y, 0);
  return s;
}

// distance (m) from (x, y) to an item's footprint, 0 inside
double itemDistance(const Item &it, double x, double y) {
  switch (it.kind) {
    case Item::BOX: {
      double dx = x - it.a, dy = y - it.b, c = std::cos(it.e), s = std::sin(it.e);
      double u = std::fabs(c * dx + s * dy) - it.c, v = std::fabs(-s * dx + c * dy) - it.d;
      return std::hypot(std::max(u, 0.0), std::max(v, 0.0));
    }
    case Item::DISC: return std::max(std::hypot(x - it.a, y - it.b) - it.c, 0.0);
    case Item::HALFPLANE: return std::max((x - it.a) * it.c + (y - it.b) * it.d, 0.0);
  }
  return 1e300;
}

// the disc's clearance (m) at (x, y): nearest footprint minus the radius
double clearance(const Scene &s, double x, double y) {
  double d = 1e300;
  for (const Item &it : s.items) d = std::min(d, itemDistance(it, x, y));
  return d - s.radius;
}

// 1 when the disc keeps margin clear along a -> b (the distance is
// 1-Lipschitz, so each step may be as long as the spare clearance)
bool legClear(const Scene &s, P2 a, P2 b, double margin) {
  double len = std::hypot(b.x - a.x, b.y - a.y), t = 0;
  for (;;) {
    double c = clearance(s, a.x + (b.x - a.x) * t / std::max(len, 1e-12),
                         a.y + (b.y - a.y) * t / std::max(len, 1e-12));
    if (c < margin) return false;
    if (t >= len) return true;
    t = std::min(len, t + std::max(c - margin, kCheckM));
  }
}

// the smallest clearance (m) along a -> b, sampled every kCheckM
double legClearance(const Scene &s, P2 a, P2 b) {
  double len = std::hypot(b.x - a.x, b.y - a.y), m = 1e300;
  int n = std::max(1, int(std::ceil(len / kCheckM)));
  for (int k = 0; k <= n; k++)
    m = std::min(m, clearance(s, a.x + (b.x - a.x) * k / n, a.y + (b.y - a.y) * k / n));
  return m;
}

int legMoves(double len) { return std::max(1, int(std::ceil(len / kMoveM - 1e-9))); }

class DiscChecker : public ob::StateValidityChecker {
 public:
  DiscChecker(const ob::SpaceInformationPtr &si, const Scene &s) : ob::StateValidityChecker(si), s_(s) {
    specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
  }
  bool isValid(const ob::State *st) const override { return clearance(st) > 0; }
  double clearance(const ob::State *st) const override {
    const auto *v = st->as<ob::RealVectorStateSpace::StateType>();
    return ::clearance(s_, v->values[0], v->values[1]);
  }

 private:
  const Scene &s_;
};

class ClearanceCost : public ob::StateCostIntegralObjective {
 public:
  explicit ClearanceCost(const ob::SpaceInformationPtr &si) : ob::StateCostIntegralObjective(si, true) {}
  ob::Cost stateCost(const ob::State *st) const override {
    double c = std::max(si_->getStateValidityChecker()->clearance(st), 0.0);
    return ob::Cost(1.0 / (c + kClearanceEpsM));
  }
};

// one RRT* run; the path's vertices, or none when it found no exact solution
std::vector<P2> plan(const Scene &s, double w, unsigned iterations) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  double pad = s.radius + kBoundsPadM;
  for (int k = 0; k < 2; k++) bounds.setLow(k, s.lo[k] - pad), bounds.setHigh(k, s.hi[k] + pad);
  space->setBounds(bounds);
  og::SimpleSetup ss(space);
  auto si = ss.getSpaceInformation();
  ss.setStateValidityChecker(std::make_shared<DiscChecker>(si, s));
  double extent = std::max(s.hi[0] - s.lo[0], s.hi[1] - s.lo[1]) + 2 * pad;
  si->setStateValidityCheckingResolution(kMotionCheckM / extent);
  ob::ScopedState<> start(space), goal(space);
  start[0] = s.start.x, start[1] = s.start.y, goal[0] = s.goal.x, goal[1] = s.goal.y;
  ss.setStartAndGoalStates(start, goal, kGoalThresholdM);
  auto length = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  if (w > 0) {
    auto multi = std::make_shared<ob::MultiOptimizationObjective>(si);
    multi->addObjective(length, 1.0);
    multi->addObjective(std::make_shared<ClearanceCost>(si), w);
    ss.setOptimizationObjective(multi);
  } else {
    ss.setOptimizationObjective(length);
  }
  auto rrt = std::make_shared<og::RRTstar>(si);
  ss.setPlanner(rrt);
  ss.setup();
  const og::RRTstar *p = rrt.get();
  ob::PlannerStatus st = ss.solve(ob::PlannerTerminationCondition(
      [p, iterations] { return p->numIterations() >= iterations; }));
  std::vector<P2> pts;
  if (st != ob::PlannerStatus::EXACT_SOLUTION) return pts;
  for (const ob::State *q : ss.getSolutionPath().getStates()) {
    const auto *v = q->as<ob::RealVectorStateSpace::StateType>();
    pts.push_back({v->values[0], v->values[1]});
  }
  return pts;
}

// the fewest moves start (node 0) -> goal (node 1) along legs clear by margin;
// the nodes of the way into way; INT_MAX when none
int fewestMoves(const Scene &s, const std::vector<P2> &nodes, double margin, std::vector<int> &way) {
  size_t n = nodes.size();
  std::vector<std::pair<int, double>> best(n, {std::numeric_limits<int>::max(), 1e300});
  std::vector<int> from(n, -1);
  std::vector<char> done(n, 0);
  using Key = std::pair<std::pair<int, double>, int>;
  std::priority_queue<Key, std::vector<Key>, std::greater<Key>> heap;
  best[0] = {0, 0.0};
  heap.push({best[0], 0});
  while (!heap.empty()) {
    Key k = heap.top();
    heap.pop();
    int u = k.second;
    if (done[u]) continue;
    done[u] = 1;
    if (u == 1) break;
    for (size_t v = 0; v < n; v++) {
      if (done[v]) continue;
      double len = std::hypot(nodes[v].x - nodes[u].x, nodes[v].y - nodes[u].y);
      std::pair<int, double> c{best[u].first + legMoves(len), best[u].second + len};
      if (c < best[v] && legClear(s, nodes[u], nodes[v], margin)) {
        best[v] = c, from[v] = u;
        heap.push({c, int(v)});
      }
    }
  }
  way.clear();
  if (!done[1]) return std::numeric_limits<int>::max();
  for (int v = 1; v >= 0; v = from[v]) way.insert(way.begin(), v);
  return best[1].first;
}

int polylineMoves(const std::vector<P2> &v) {
  int m = 0;
  for (size_t i = 0; i + 1 < v.size(); i++) m += legMoves(std::hypot(v[i + 1].x - v[i].x, v[i + 1].y - v[i].y));
  return m;
}

double polylineClearance(const Scene &s, const std::vector<P2> &v) {
  double m = 1e300;
  for (size_t i = 0; i + 1 < v.size(); i++) m = std::min(m, legClearance(s, v[i], v[i + 1]));
  return m;
}

// hill climbing on the smallest leg clearance by nudging one interior vertex
void nudge(const Scene &s, std::vector<P2> &v, int budget, int tries, unsigned seed) {
  if (v.size() < 3) return;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> leg(v.size() - 1);
  for (size_t i = 0; i + 1 < v.size(); i++) leg[i] = legClearance(s, v[i], v[i + 1]);
  for (int t = 0; t < tries; t++) {
    size_t i = 1 + rng() % (v.size() - 2);
    P2 old = v[i];
    double dx, dy;
    do dx = u(rng), dy = u(rng);
    while (dx * dx + dy * dy > 1.0);
    v[i] = {old.x + kNudgeM * dx, old.y + kNudgeM * dy};
    double a = legClearance(s, v[i - 1], v[i]), b = legClearance(s, v[i], v[i + 1]);
    double before = *std::min_element(leg.begin(), leg.end());
    double local_before = std::min(leg[i - 1], leg[i]), local_after = std::min(a, b);
    double after = before;
    if (local_after < before) after = local_after;
    else if (local_before <= before) {  // this vertex held the bottleneck: recompute
      after = std::min(a, b);
      for (size_t k = 0; k < leg.size(); k++)
        if (k != i - 1 && k != i) after = std::min(after, leg[k]);
    }
    bool better = after > before || (after == before && local_after > local_before);
    if (better && polylineMoves(v) <= budget) leg[i - 1] = a, leg[i] = b;
    else v[i] = old;
  }
}

void writePlan(const std::string &path, const std::vector<P2> &v, double yaw) {
  FILE *fp = std::fopen(path.c_str(), "w");
  if (!fp) die("cannot write " + path);
  std::fprintf(fp, "# OMPL peer: RRT* + fewest-moves polyline, %zu legs\n", v.size() - 1);
  double heading = yaw;
  for (size_t i = 0; i + 1 < v.size(); i++) {
    double dx = v[i + 1].x - v[i].x, dy = v[i + 1].y - v[i].y, len = std::hypot(dx, dy);
    double want = std::atan2(dy, dx);
    double turn = std::remainder(want - heading, 2 * M_PI) * 180.0 / M_PI;
    int k = legMoves(len);
    for (int j = 0; j < k; j++)
      std::fprintf(fp, "turn %.6f\nadvance %.6f\n", j == 0 ? turn : 0.0, len / k * 100.0);
    heading = want;
  }
  std::fclose(fp);
}

}  // namespace

int main(int argc, char **argv) {
  std::string scene_path, plan_path, weights = "1,0.3,0.1,0.03,0";
  int moves = 6, nudges = 4000;
  unsigned seed = 1, iterations = 20000;
  double max_margin = 0.15, split = 0.25;
  for (int i = 1; i < argc; i++) {
    std::string a = argv[i];
    if (i + 1 >= argc) die("missing value after " + a);
    std::string v = argv[++i];
    if (a == "--scene") scene_path = v;
    else if (a == "--plan") plan_path = v;
    else if (a == "--moves") moves = std::atoi(v.c_str());
    else if (a == "--seed") seed = unsigned(std::strtoul(v.c_str(), nullptr, 10));
    else if (a == "--iterations") iterations = unsigned(std::strtoul(v.c_str(), nullptr, 10));
    else if (a == "--weights") weights = v;
    else if (a == "--max-margin") max_margin = std::atof(v.c_str());
    else if (a == "--nudges") nudges = std::atoi(v.c_str());
    else if (a == "--split") split = std::atof(v.c_str());
    else die("unknown option " + a);
  }
  if (scene_path.empty() || plan_path.empty() || moves < 1 || !(split > 0))
    die("usage: ompl_peer --scene FILE --plan FILE [--moves N] [--seed S] ...");
  auto t0 = std::chrono::steady_clock::now();
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ompl::RNG::setSeed(seed);
  Scene s = readScene(scene_path);

  std::vector<P2> nodes{s.start, s.goal};
  int solved = 0, runs = 0;
  std::stringstream ws(weights);
  for (std::string item; std::getline(ws, item, ',');) {
    runs++;
    std::vector<P2> path = plan(s, std::atof(item.c_str()), iterations);
    if (path.empty()) continue;
    solved++;
    for (size_t i = 0; i + 1 < path.size(); i++) {
      P2 a = path[i], b = path[i + 1];
      int k = std::max(1, int(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / split)));
      for (int j = (i == 0 ? 1 : 0); j < k; j++)
        nodes.push_back({a.x + (b.x - a.x) * j / k, a.y + (b.y - a.y) * j / k});
    }
  }
  if (!solved) die("no RRT* run reached the goal");

  // the largest margin whose fewest moves fit the budget
  std::vector<int> way;
  double lo = 0, hi = max_margin;
  int best_moves = fewestMoves(s, nodes, lo, way);
  std::vector<int> best_way = way;
  if (best_moves <= moves && fewestMoves(s, nodes, hi, way) <= moves) {
    lo = hi, best_way = way;
  } else if (best_moves <= moves) {
    for (int it = 0; it < 14; it++) {
      double mid = (lo + hi) / 2;
      if (fewestMoves(s, nodes, mid, way) <= moves) lo = mid, best_way = way;
      else hi = mid;
    }
  }
  if (best_way.empty()) die("no polyline over the paths' points reaches the goal");
  std::vector<P2> poly;
  for (int k : best_way) poly.push_back(nodes[k]);
  int used = polylineMoves(poly);
  if (used <= moves) nudge(s, poly, moves, nudges, seed);
  double margin = polylineClearance(s, poly), length = 0;
  for (size_t i = 0; i + 1 < poly.size(); i++)
    length += std::hypot(poly[i + 1].x - poly[i].x, poly[i + 1].y - poly[i].y);
  writePlan(plan_path, poly, s.start_yaw);
  double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "{\"moves\":%d,\"budget\":%d,\"fits\":%s,\"margin_m\":%.4f,\"length_m\":%.4f,\"legs\":%zu,"
      "\"nodes\":%zu,\"solved_runs\":%d,\"runs\":%d,\"seconds\":%.2f}\n",
      polylineMoves(poly), moves, polylineMoves(poly) <= moves ? "true" : "false", margin, length,
      poly.size() - 1, nodes.size(), solved, runs, secs);
  return 0;
}
