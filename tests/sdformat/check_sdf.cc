// Loads SDF files with the official SDFormat parser (libsdformat 12) and
// prints what it found in the line format below, so a test can compare it
// with `microga world --json`. Exits 1 when the parser reports any error.
//
//   model NAME                           one per model (nested: A::B)
//   collision MODEL/LINK/NAME SHAPE ...  box X Y Z | cylinder R L |
//                                        sphere R | plane NX NY NZ
//   light NAME                           world lights, included ones too
//
// Links without collisions are not printed: microga keeps no record of
// them for static models (the goal's link carries only a visual).
//
// usage: check_sdf FILE MODEL_DIR...   (model://NAME -> MODEL_DIR/NAME)
#include <sdf/sdf.hh>

#include <cstdio>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace {

bool isDir(const std::string &path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// the same "%.9g" both sides: microga's JSON carries every digit
std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v == 0.0 ? 0.0 : v);
  return buf;
}

bool printShape(const sdf::Geometry *g, std::string &out) {
  switch (g->Type()) {
  case sdf::GeometryType::BOX: {
    const auto s = g->BoxShape()->Size();
    out = "box " + num(s.X()) + " " + num(s.Y()) + " " + num(s.Z());
    return true;
  }
  case sdf::GeometryType::CYLINDER:
    out = "cylinder " + num(g->CylinderShape()->Radius()) + " " +
          num(g->CylinderShape()->Length());
    return true;
  case sdf::GeometryType::SPHERE:
    out = "sphere " + num(g->SphereShape()->Radius());
    return true;
  case sdf::GeometryType::PLANE: {
    const auto n = g->PlaneShape()->Normal();
    out = "plane " + num(n.X()) + " " + num(n.Y()) + " " + num(n.Z());
    return true;
  }
  default:
    return false;
  }
}

int printModel(const sdf::Model *m, const std::string &prefix) {
  const std::string name = prefix + m->Name();
  std::printf("model %s\n", name.c_str());
  int bad = 0;
  for (uint64_t l = 0; l < m->LinkCount(); l++) {
    const sdf::Link *link = m->LinkByIndex(l);
    for (uint64_t c = 0; c < link->CollisionCount(); c++) {
      const sdf::Collision *col = link->CollisionByIndex(c);
      std::string shape;
      if (!printShape(col->Geom(), shape)) {
        std::fprintf(stderr, "check_sdf: %s/%s/%s: a shape microga does not read\n",
                     name.c_str(), link->Name().c_str(), col->Name().c_str());
        bad = 1;
        continue;
      }
      std::printf("collision %s/%s/%s %s\n", name.c_str(), link->Name().c_str(),
                  col->Name().c_str(), shape.c_str());
    }
  }
  for (uint64_t n = 0; n < m->ModelCount(); n++)
    bad |= printModel(m->ModelByIndex(n), name + "::");
  return bad;
}

}  // namespace

int main(int argc, char **argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: check_sdf FILE MODEL_DIR...\n");
    return 2;
  }
  std::vector<std::string> dirs(argv + 2, argv + argc);
  sdf::ParserConfig config;
  config.SetFindCallback([dirs](const std::string &uri) -> std::string {
    const std::string scheme = "model://";
    if (uri.compare(0, scheme.size(), scheme) != 0) return "";
    const std::string rest = uri.substr(scheme.size());
    for (const auto &d : dirs)
      if (isDir(d + "/" + rest.substr(0, rest.find('/')))) return d + "/" + rest;
    return "";
  });
  sdf::Root root;
  const sdf::Errors errors = root.Load(argv[1], config);
  for (const auto &e : errors) std::fprintf(stderr, "check_sdf: %s: %s\n", argv[1], e.Message().c_str());
  if (!errors.empty()) {
    std::fprintf(stderr, "check_sdf: %s: %zu errors\n", argv[1], errors.size());
    return 1;
  }
  int bad = 0;
  if (root.Model()) bad |= printModel(root.Model(), "");
  for (uint64_t w = 0; w < root.WorldCount(); w++) {
    const sdf::World *world = root.WorldByIndex(w);
    for (uint64_t m = 0; m < world->ModelCount(); m++) bad |= printModel(world->ModelByIndex(m), "");
    for (uint64_t l = 0; l < world->LightCount(); l++)
      std::printf("light %s\n", world->LightByIndex(l)->Name().c_str());
  }
  return bad;
}
