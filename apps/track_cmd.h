#pragma once

#include <CLI/CLI.hpp>
#include <string>

/// `armsim track`: runs the tracker on real recordings (docs/track.md).
/// - One IMU: `armsim track --imu FILE.csv [--frame enu|ned] [--filter quat|euler|euler_paper]
///   [--calibration CAL.json] [--reference REF.csv [--score-json FILE]] [--offline
///   [--offline-heading forward|smoothed]] -o OUT.csv` writes the orientation sensor → world per
///   sample, `t_s,qw,qx,qy,qz,flags`, and with a reference scores it with BROAD's metric.
/// - Two IMUs on an arm: `armsim track --upper U.csv --fore F.csv -o DIR [--upper-length M
///   --fore-length M] [--calibration-upper CAL --calibration-fore CAL]` runs tracker::TrackArm and
///   writes DIR/arm.csv (joint positions in NED relative to the shoulder, elbow angles, segment
///   orientations).
namespace armsim::apps {

struct TrackCliState {
  CLI::App* command = nullptr;
  // one IMU
  std::string imu_path;
  std::string frame = "enu";
  std::string filter;  ///< empty: the default, DefaultTrackFilter()
  std::string calibration_path;
  std::string reference_path;
  std::string score_json_path;  ///< default: <OUT stem>.score.json beside OUT
  bool offline = false;         ///< --offline: the quat filter smoothed over the whole recording
  std::string offline_heading = "forward";  ///< --offline-heading forward|smoothed
  // arm
  std::string upper_path, fore_path;
  std::string calibration_upper_path, calibration_fore_path;
  double upper_length_m = 0.30, fore_length_m = 0.30;
  std::string variant = "armsim";  ///< the arm's tracker: a scenario's tracker.variant
  // both
  std::string out_path;  ///< OUT.csv (one IMU) or DIR (arm)
  bool quiet = false;
  std::string time_unit = "s";                 ///< --time-unit, both modes
  std::string columns;                         ///< --columns, both modes
  std::string gyro_samples = "interval_mean";  ///< --gyro-samples, both modes (quat filter)
  std::string mag_delay = "0";  ///< --mag-delay: "estimate" or a fixed delay in seconds
  // the options, to tell which were given (mode checks)
  CLI::Option *opt_imu = nullptr, *opt_frame = nullptr, *opt_filter = nullptr,
              *opt_calibration = nullptr, *opt_reference = nullptr, *opt_score_json = nullptr,
              *opt_upper = nullptr, *opt_fore = nullptr, *opt_cal_upper = nullptr,
              *opt_cal_fore = nullptr, *opt_upper_length = nullptr, *opt_fore_length = nullptr,
              *opt_variant = nullptr, *opt_offline = nullptr, *opt_offline_heading = nullptr;
};

void AddTrackCommand(CLI::App& app, TrackCliState& state);
/// Exit status: 0 done, 2 bad input (options, a CSV, a calibration, units, time order),
/// 3 an output could not be written.
int RunTrack(const TrackCliState& state);

/// The filter `armsim track` uses without --filter: "quat" (tracker::QuatFilter).
const char* DefaultTrackFilter();

}  // namespace armsim::apps
