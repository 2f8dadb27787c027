#include "sim/eval/terrain_json.h"

#include <sstream>

#include "sim/eval/json.h"

namespace surefoot::sim {
namespace {

const char* KindOf(dGeomID geom) {
  const unsigned long category = dGeomGetCategoryBits(geom) & kTerrainCategoryMask;
  if (category & kTerrainPlankCategory) return "plank";
  if (category & kTerrainRockCategory) return "rock";
  if (category & kTerrainFoamCategory) return "foam";
  return "static";
}

// 9 significant digits: micrometres over the course, exact enough for plots and the rigid-ground
// test, and readable.
constexpr int kDigits = 9;

std::string Triple(const dReal* v) {
  std::string out = "[";
  for (int i = 0; i < 3; ++i) out.append(i ? ", " : "").append(JsonNumber(v[i], kDigits));
  return out.append("]");
}

}  // namespace

void WriteTerrainJson(const Terrain& terrain, const std::string& scenario, std::uint64_t seed,
                      const std::filesystem::path& path) {
  std::ostringstream boxes;
  std::ostringstream spheres;
  int box_count = 0;
  int sphere_count = 0;
  for (dGeomID geom : terrain.geoms()) {
    const int geom_class = dGeomGetClass(geom);
    if (geom_class == dBoxClass) {
      dVector3 size;
      dGeomBoxGetLengths(geom, size);
      const dReal* R = dGeomGetRotation(geom);  // 3 x 4, row major
      boxes << (box_count++ ? ",\n    " : "\n    ") << "{\"kind\": " << JsonString(KindOf(geom))
            << ", \"centre\": " << Triple(dGeomGetPosition(geom)) << ", \"size\": " << Triple(size)
            << ", \"R_WG\": [" << Triple(R) << ", " << Triple(R + 4) << ", " << Triple(R + 8)
            << "]}";
    } else if (geom_class == dSphereClass) {
      spheres << (sphere_count++ ? ",\n    " : "\n    ")
              << "{\"kind\": " << JsonString(KindOf(geom))
              << ", \"centre\": " << Triple(dGeomGetPosition(geom))
              << ", \"radius\": " << JsonNumber(dGeomSphereGetRadius(geom), kDigits) << "}";
    }
    // The ground plane (the only other class a terrain makes) is implied.
  }
  std::ostringstream json;
  json << "{\n  \"scenario\": " << JsonString(scenario) << ",\n  \"seed\": " << seed
       << ",\n  \"boxes\": [" << boxes.str() << (box_count ? "\n  ],\n" : "],\n")
       << "  \"spheres\": [" << spheres.str() << (sphere_count ? "\n  ]\n" : "]\n") << "}\n";
  WriteTextFile(path, json.str());
}

}  // namespace surefoot::sim
