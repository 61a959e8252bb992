// libFuzzer target: sweep files (sim::LoadSweep), which also load their base scenario once per
// axis value and per variant. The input is written to <tmp>/sweeps/sweep.yaml beside links to
// every entry of the repository's scenarios/ folder, so that `base: ../paper_square.yaml` (as
// in scenarios/sweeps/*.yaml, the seed corpus) resolves. Any input must give a sweep or a
// one-line error naming a file (docs/fuzzing.md).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>

#include "fuzz_input.h"
#include "sim/sweep/sweep.h"

namespace fs = std::filesystem;

namespace {

/// Links every entry of the repository's scenarios/ folder but sweeps/ into `dir`.
bool LinkScenarios(const std::string& dir) {
  for (const fs::directory_entry& e : fs::directory_iterator(ARMSIM_SOURCE_DIR "/scenarios")) {
    if (e.path().filename() == "sweeps") continue;
    fs::create_symlink(e.path(), fs::path(dir) / e.path().filename());
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const armsim::fuzz::InputFile input("sweeps/sweep.yaml");
  static const bool linked = LinkScenarios(input.dir());
  (void)linked;
  input.Write(data, size);
  try {
    (void)armsim::sim::LoadSweep(input.path());
  } catch (const std::exception& e) {
    // the message names the sweep file, or the base scenario where the base is what fails
    const std::string what = e.what();
    if (what.find(input.dir()) == std::string::npos) armsim::fuzz::CheckMessage(what, input.path());
    armsim::fuzz::CheckMessage(what, input.dir());
  }
  return 0;
}
