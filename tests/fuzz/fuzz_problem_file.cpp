// libFuzzer target: the problem-file reader, with every task's goal, must refuse any input with
// InputError, never crash, hang or throw anything else.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/input_error.h"
#include "tasks/goals.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    nr::readProblemText(std::string(reinterpret_cast<const char*>(data), size),
                        "fuzz/problem.json");
  } catch (const nr::InputError&) {
  }
  return 0;
}
