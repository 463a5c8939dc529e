// libFuzzer target: the problem-file reader must refuse any input with InputError, never crash,
// hang or throw anything else.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/input_error.h"
#include "io/problem_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    nr::parseProblem(std::string(reinterpret_cast<const char*>(data), size), "fuzz/problem.json",
                     148);
  } catch (const nr::InputError&) {
  }
  return 0;
}
