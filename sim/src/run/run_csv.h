#pragma once

// Internal to armsim::sim: the run folder's CSV rows (imu_*.csv, timeseries.csv) and the
// streaming writer they go through, shared by the run (run.cc) and WriteRunOutputs
// (run_outputs.cc).
#include <cstddef>
#include <string>
#include <utility>

#include "sim/io/atomic_file.h"
#include "sim/io/output_folder.h"
#include "sim/motion/playback.h"
#include "tracker/arm_pipeline.h"
#include "tracker/imu_sample.h"

namespace armsim::sim::run_csv {

/// One imu_*.csv row (kImuCsvHeader's columns), shortest round-trip numbers.
void AppendImuRow(std::string& s, const tracker::ImuSample& x);
/// timeseries.csv's header line (with its newline) and one row: truth, estimate, errors, joints.
std::string TimeseriesHeader();
void AppendTimeseriesRow(std::string& s, const TruthSample& t, const tracker::ArmEstimate& e);

/// A CSV written a block of rows at a time into a staged writer (OutputFolder::Stage): a long
/// run's CSV is never held whole in memory (an hour at 25 Hz is ~60 MB of text), and it appears
/// in the folder only when the folder is published. Failures throw OutputError naming the file.
class CsvStream {
 public:
  CsvStream(AtomicFileWriter& w, std::string header) : w_(w), block_(std::move(header)) {}
  std::string& text() { return block_; }  ///< append a row, then call RowDone
  void RowDone() {
    if (block_.size() >= (1u << 16)) Flush();
  }
  /// the last rows written and the file closed (moved in by OutputFolder::Publish)
  void Finish() {
    Flush();
    w_.Close();
  }

 private:
  void Flush() {
    w_.Write(block_);
    block_.clear();
  }
  AtomicFileWriter& w_;
  std::string block_;
};

/// Writes `rows` rows through `append(text, i)` into the staged writer `w`.
template <typename AppendRow>
void WriteCsv(AtomicFileWriter& w, const std::string& header, std::size_t rows,
              AppendRow&& append) {
  CsvStream csv(w, header);
  for (std::size_t i = 0; i < rows; ++i) append(csv.text(), i), csv.RowDone();
  csv.Finish();
}

}  // namespace armsim::sim::run_csv
