// Fuzz target: scenario files (config/scenarios/*.yaml, sim::ParseScenario). Refused with a
// message, or accepted with what the parser documents (plank indices in range and unique).

#include <algorithm>
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "fuzz/fuzz_util.h"
#include "sim/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace surefoot;
  try {
    const sim::Scenario scenario = sim::ParseScenario(
        std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
    if (const auto* planks = std::get_if<sim::PlankFieldSpec>(&scenario.terrain.field)) {
      std::vector<int> missing = planks->missing;
      std::sort(missing.begin(), missing.end());
      if (std::adjacent_find(missing.begin(), missing.end()) != missing.end()) std::abort();
      for (const int index : missing) {
        if (index < 0 || index >= 2 * planks->rows) std::abort();
      }
    }
  } catch (const std::exception& error) {
    fuzz::CheckRefusal(error);
  }
  return 0;
}
