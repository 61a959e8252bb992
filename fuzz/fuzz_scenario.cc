// libFuzzer target: scenario files (sim::LoadScenario). Any input must give a Scenario or a
// one-line error naming the file; a crash, a sanitizer report, a hang or another message is a
// finding (docs/fuzzing.md).
#include <cstdint>
#include <exception>

#include "fuzz_input.h"
#include "sim/scenario/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const armsim::fuzz::InputFile input("scenario.yaml");
  input.Write(data, size);
  try {
    (void)armsim::sim::LoadScenario(input.path());
  } catch (const std::exception& e) {
    armsim::fuzz::CheckMessage(e.what(), input.path());
  }
  return 0;
}
