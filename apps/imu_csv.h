#pragma once

#include <string>
#include <vector>

#include "tracker/imu_sample.h"

/// Reading IMU recordings from CSV, the edge where files become tracker::ImuSample.
namespace armsim::apps {

/// Columns are found by header name, in any order; other columns are ignored. Each field takes
/// either armsim's name (as `armsim run` writes imu_*.csv) or the short name of the BROAD
/// recordings (../shared/data/broad/*.csv); units are the same in both:
///   time        t_s          | t             s
///   angular rate gyr_x_radps… | gx, gy, gz    rad/s, sensor frame
///   specific force acc_x_mps2… | ax, ay, az   m/s² (+g up at rest)
///   field       mag_x_uT…     | mx, my, mz    µT
struct ImuCsvOptions {
  /// When false, the three magnetometer columns may be missing (mag_uT is then zero).
  /// Default true: a tracker run needs them.
  bool require_mag = true;
};

/// Reads every data row of the IMU CSV at `path`. Blank lines are skipped, CRLF line ends and
/// spaces around fields are accepted. Throws std::runtime_error with one line,
/// "FILE:LINE: column 'NAME': what" (or "FILE:LINE: what", "FILE: what" where no column or line
/// applies), for: a file that cannot be opened, an empty file or one without data rows, a missing
/// or repeated required column, a row whose column count differs from the header's, a value that
/// is not a number or is NaN/Inf, and a time that does not increase.
std::vector<tracker::ImuSample> ReadImuCsv(const std::string& path,
                                           const ImuCsvOptions& options = {});

/// Sample rate, Hz, from the median time step of `samples` (robust to a few dropped samples or
/// stamps off the grid). Requires at least two samples with increasing time (as ReadImuCsv
/// guarantees); returns 0 otherwise.
double MedianRateHz(const std::vector<tracker::ImuSample>& samples);

}  // namespace armsim::apps
