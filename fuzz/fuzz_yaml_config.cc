// Fuzz target: the configuration files (config/robot.yaml, config/controller.yaml through the
// validating YAML reader). A malformed input must be refused with an error that names what is
// wrong, never crash or hang; a robot.yaml that loads must satisfy the loader's documented
// checks.

#include <cmath>
#include <cstdint>
#include <exception>

#include "config/config_loader.h"
#include "config/yaml_reader.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace surefoot;
  const std::string& file = fuzz::ScratchFile("config.yaml");
  fuzz::WriteFile(file, data, size);
  try {
    const config::RobotConfig robot = config::LoadRobotConfig(file);
    for (const config::JointConfig& joint : robot.joints) {
      if (!(joint.lower < joint.upper) || !std::isfinite(joint.lower) || !std::isfinite(joint.upper)) {
        std::abort();  // accepted a joint range the loader says it refuses
      }
    }
  } catch (const std::exception& error) {
    fuzz::CheckRefusal(error);
  }
  try {
    config::LoadControllerConfig(file);
  } catch (const std::exception& error) {
    fuzz::CheckRefusal(error);
  }
  return 0;
}
