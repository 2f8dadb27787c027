// Fuzz target: URDF (model::RobotModel::LoadFromString over urdfdom and tinyxml2). Deep nesting,
// long chains, bad numbers: refused with a message naming the source, never a crash.

#include <cstdint>
#include <exception>
#include <string_view>

#include "fuzz/fuzz_util.h"
#include "model/robot_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace surefoot;
  try {
    model::RobotModel::LoadFromString(std::string_view(reinterpret_cast<const char*>(data), size),
                                      "fuzz.urdf");
  } catch (const std::exception& error) {
    fuzz::CheckRefusal(error);
  }
  return 0;
}
