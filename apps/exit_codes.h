#pragma once

/// The exit status of every `armsim` command (docs/errors.md).
namespace armsim::apps {

constexpr int kOk = 0;
/// run / regress / sweep: an expectation missed (or a sweep run failed); calibrate: the solver
/// diverged (nothing written; poses too few to fit are bad input, kBadInput).
constexpr int kExpectFailed = 1;
constexpr int kNoCalibration = 1;
/// Bad input: a scenario, an option, a file (one line on stderr names file, line and field).
constexpr int kBadInput = 2;
/// An output could not be written (nothing half-written is left).
constexpr int kOutputFailed = 3;
/// sweep: incomplete (runs missing from a merge, or interrupted by SIGINT/SIGTERM: --resume).
constexpr int kIncomplete = 4;
/// sweep: kRunsFailed + n when n runs failed (n capped at 63), each recorded with its message.
constexpr int kRunsFailed = 64;

}  // namespace armsim::apps
