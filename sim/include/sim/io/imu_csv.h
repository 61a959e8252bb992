#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "tracker/imu_sample.h"

/// Reading IMU recordings (and BROAD-style orientation references) from CSV, the edge where files
/// become tracker types. A file or stream is read in bounded windows of whole lines
/// (sim/io/chunked_reader.h: the header is checked first, memory does not grow with the input, a
/// line over 64 KiB is refused) and parsed in place, with no allocation per row; numbers come out
/// bit-identical to std::from_chars (a fast path for plain decimals, from_chars itself for the
/// rest).
namespace armsim::sim {

/// Columns are found by header name, in any order; other columns are ignored. Each field takes
/// either armsim's name (as `armsim run` writes imu_*.csv) or the short name of the BROAD
/// recordings (../shared/data/broad/*.csv); units are the same in both:
///   time        t_s          | t             s
///   angular rate gyr_x_radps… | gx, gy, gz    rad/s, sensor frame
///   specific force acc_x_mps2… | ax, ay, az   m/s² (+g up at rest)
///   field       mag_x_uT…     | mx, my, mz    µT
/// How a user's recording is written when it is not armsim's own CSV: the `--time-unit` and
/// `--columns` options of track, allan and calibrate.
struct RecordingFormat {
  /// Seconds per unit of the time column (1e-3 for milliseconds): t_s is the column times this.
  /// The column is still read and checked as written.
  double time_unit_s = 1.0;
  /// armsim's column name (t_s, gyr_x_radps, ...) → the name the file's header gives it; such a
  /// column is found by that name only. Others keep the usual names.
  std::map<std::string, std::string> columns;
};

struct ImuCsvOptions {
  /// When false, the three magnetometer columns may be missing (mag_uT is then zero).
  /// Default true: a tracker run needs them.
  bool require_mag = true;
  /// When true, NaN or ±Inf in a sensor column (gyro, accelerometer, magnetometer) is not an
  /// error: the sample keeps that value (the filters ignore non-finite samples) and the row is
  /// counted in ImuCsvReport. The time column must be finite either way. Default false (strict).
  bool allow_nonfinite = false;
  RecordingFormat format;  ///< time unit and column names (default: armsim's)
};

/// `--columns` text, "t_s=Time,gyr_x_radps=GyroX,..." (armsim's names or the short ones as keys)
/// as RecordingFormat::columns. Throws InputError for an unknown or repeated key or a missing name.
std::map<std::string, std::string> ParseColumnMap(const std::string& spec);

/// What the reader saw besides the samples (ReadImuCsv's optional out-parameter).
struct ImuCsvReport {
  std::size_t nonfinite_rows = 0;        ///< rows with a NaN/Inf sensor value (allow_nonfinite)
  std::size_t first_nonfinite_line = 0;  ///< file line of the first such row; 0: none
  std::string first_nonfinite_column;    ///< its first non-finite column's header name
  std::vector<std::uint32_t> lines;  ///< file line (1-based) of each returned sample (ReadImuCsv)
  bool short_names = false;          ///< the header used BROAD's short names
};

/// Reads every data row of the IMU CSV at `path`. Blank lines are skipped, CRLF line ends and
/// spaces around fields are accepted. Throws std::runtime_error with one line,
/// "FILE:LINE: column 'NAME': what" (or "FILE:LINE: what", "FILE: what" where no column or line
/// applies), for: a file that cannot be opened, an empty file or one without data rows, a missing
/// or repeated required column, a row whose column count differs from the header's, a value that
/// is not a number or is NaN/Inf (unless options.allow_nonfinite; never for the time), and a time
/// that does not increase (going back or repeated).
std::vector<tracker::ImuSample> ReadImuCsv(const std::string& path,
                                           const ImuCsvOptions& options = {},
                                           ImuCsvReport* report = nullptr);

/// ReadImuCsv without the vector: each row goes to `on_sample(sample, file line)` as soon as it
/// is parsed, in file order. Same checks and errors, but an error in a later row comes after the
/// earlier rows were delivered; `report` (if given) is complete when it returns, except `lines`
/// (left empty), and report->short_names is already set for the first row. `on_reserve(rows)`,
/// if given, is called once before the first row with an upper estimate of the row count.
void ForEachImuSample(const std::string& path, const ImuCsvOptions& options, ImuCsvReport* report,
                      const std::function<void(const tracker::ImuSample&, std::size_t)>& on_sample,
                      const std::function<void(std::size_t)>& on_reserve = {});

/// One row of an orientation reference in BROAD's format.
struct ReferenceRow {
  double t_s = 0.0;
  double wxyz[4] = {0.0, 0.0, 0.0, 0.0};  ///< sensor → world, scalar first; NaN: no reference
  bool movement = false;                  ///< the `movement` column is 1
};
struct ReferenceCsv {
  std::vector<ReferenceRow> rows;
  std::vector<std::uint32_t> lines;  ///< file line (1-based) of each row
};

/// Reads a reference CSV `t,qw,qx,qy,qz,movement` (time also as `t_s`; other columns ignored).
/// The quaternion may be NaN (the reference was lost there); `movement` must be 0 or 1; times must
/// be finite and increase. Errors as ReadImuCsv's.
ReferenceCsv ReadReferenceCsv(const std::string& path);

/// Asks the kernel to back [data, data + bytes) with transparent huge pages where it can (a
/// large buffer then costs a few hundred page faults instead of tens of thousands). A hint: no
/// effect on small buffers, other systems or when refused.
void AdviseHugePages(const void* data, std::size_t bytes);

/// A unit the values cannot be in (docs/errors.md, "wrong units"): the reader checks syntax, this
/// checks plausibility.
struct ImuUnitsError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Plausibility of a recording's units, sample by sample: a gyro in deg/s or an accelerometer in
/// g (or mg) cannot be tracked or calibrated, and both are refused. Add() sees every sample in
/// order and throws at the first |ω| above 35 "rad/s" (≈ 2000°/s, which no arm sustains) held
/// for 0.1 s and 3 samples. Finish() throws when the median |a| over the recording is outside
/// 5…20 m/s², naming g or mg where the median fits them; and, for a gyro in deg/s on slow motion,
/// when in over 2/3 of at least 10 decided slow turns (the accelerometer's gravity direction
/// turning 2° within 1 s with |a| steady to 5 %) the gyro read as deg/s predicts the new direction
/// to within half the turn and at least twice as well as read as rad/s. Messages name the file, the
/// line (for the fast gyro) and the columns, in the header's own names.
class ImuUnitsCheck {
 public:
  /// `short_names` is read when a message is made: ForEachImuSample sets it on the first row.
  ImuUnitsCheck(std::string path, const bool* short_names)
      : path_(std::move(path)), short_(short_names) {}
  void Reserve(std::size_t rows);
  void Add(const tracker::ImuSample& s, std::size_t line);
  void Finish();

 private:
  void Turns(const tracker::ImuSample& s);
  void FinishAccel();
  void FinishTurns();
  std::string path_;
  const bool* short_;
  std::size_t run_ = 0, run_line_ = 0;
  double run_t_ = 0.0, peak_ = 0.0;
  std::vector<float> norms2_;  // |a|² of every finite sample, for the median
  // the slow turn under way: where the accelerometer's direction started, the gyro's turn since
  bool turn_open_ = false;
  Eigen::Vector3d turn_dir_ = Eigen::Vector3d::UnitZ();
  Eigen::Quaterniond turn_q_ = Eigen::Quaterniond::Identity();      // the gyro read as rad/s
  Eigen::Quaterniond turn_q_deg_ = Eigen::Quaterniond::Identity();  // … read as deg/s
  double turn_norm_ = 0.0, turn_t_ = 0.0, turn_last_t_ = 0.0;
  std::size_t turns_ = 0, votes_deg_ = 0, votes_rad_ = 0;  // turns counted up to 4096
};

/// ImuUnitsCheck over a recording ReadImuCsv read whole (`report` gives the file lines).
void CheckImuUnits(const std::string& path, const std::vector<tracker::ImuSample>& samples,
                   const ImuCsvReport& report);

/// Sample rate, Hz, from the median time step of `samples` (robust to a few dropped samples or
/// stamps off the grid). Requires at least two samples with increasing time (as ReadImuCsv
/// guarantees); returns 0 otherwise.
double MedianRateHz(const std::vector<tracker::ImuSample>& samples);

}  // namespace armsim::sim
