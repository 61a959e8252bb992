// libFuzzer target: IMU recordings (sim::ReadImuCsv, both the strict and the lenient reading)
// and orientation references (sim::ReadReferenceCsv). Any input must give samples or a
// one-line error naming the file (docs/fuzzing.md).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <exception>

#include "fuzz_input.h"
#include "sim/io/imu_csv.h"

namespace {

/// What the reader promises about what it returns: finite, increasing time.
void CheckSamples(const std::vector<armsim::tracker::ImuSample>& samples) {
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!std::isfinite(samples[i].t_s) || (i > 0 && !(samples[i].t_s > samples[i - 1].t_s)))
      std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const armsim::fuzz::InputFile input("imu.csv");
  input.Write(data, size);
  for (const bool lenient : {false, true}) {
    armsim::sim::ImuCsvOptions options;
    options.allow_nonfinite = lenient;
    options.require_mag = !lenient;
    try {
      armsim::sim::ImuCsvReport report;
      const auto samples = armsim::sim::ReadImuCsv(input.path(), options, &report);
      CheckSamples(samples);
      if (report.lines.size() != samples.size()) std::abort();
    } catch (const std::exception& e) {
      armsim::fuzz::CheckMessage(e.what(), input.path());
    }
  }
  try {
    (void)armsim::sim::ReadReferenceCsv(input.path());
  } catch (const std::exception& e) {
    armsim::fuzz::CheckMessage(e.what(), input.path());
  }
  return 0;
}
