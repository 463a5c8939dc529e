// libFuzzer target: the plan-file reader must refuse any input with InputError, never crash,
// hang or throw anything else.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/input_error.h"
#include "io/plan_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    nr::parsePlan(std::string(reinterpret_cast<const char*>(data), size), "fuzz/plan.json", 148);
  } catch (const nr::InputError&) {
  }
  return 0;
}
