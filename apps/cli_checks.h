#pragma once

#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdint>
#include <string>

#include "sim/io/imu_csv.h"
#include "sim/io/one_line.h"
#include "sim/io/recording_checks.h"

/// Validators for options whose plain CLI11 conversion would accept what it should not.
namespace armsim::apps {

/// A seed: a whole number 0 … 2^64 − 1 written in digits. CLI11 alone would wrap "-1" and
/// saturate "2^64" or "1e23" to 2^64 − 1, silently giving another run than the one asked for.
inline CLI::Validator SeedValidator() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        std::uint64_t v = 0;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (s.empty() || s.front() == '-' || s.front() == '+' ||
            ec == std::errc::invalid_argument || end != s.data() + s.size())
          return "a seed is a whole number 0 … 18446744073709551615 in digits, got " +
                 sim::Quoted(s);
        if (ec == std::errc::result_out_of_range)
          return "a seed is at most 18446744073709551615 (2^64 − 1), got " + sim::Quoted(s);
        return "";
      },
      "SEED");
}

/// --time-unit s|ms|us|ns: the unit of a recording's time column (sim::TimeUnitSeconds).
inline CLI::Option* AddTimeUnitOption(CLI::App* cmd, std::string& unit) {
  return cmd
      ->add_option("--time-unit", unit,
                   "Unit of the CSV's time column: s (default), ms, us or ns; a median step over "
                   "1 s is refused as a unit mistake")
      ->check(CLI::IsMember({"s", "ms", "us", "ns"}));
}

/// --columns COLUMN=NAME,...: a recording whose header names armsim's columns otherwise.
inline CLI::Option* AddColumnsOption(CLI::App* cmd, std::string& columns) {
  return cmd->add_option(
      "--columns", columns,
      "Header names of a recording's columns, COLUMN=NAME,... (COLUMN: t_s, gyr_x_radps, ..., "
      "mag_z_uT, or t, gx, ..., mz), e.g. t_s=Time,gyr_x_radps=GyroX");
}

/// The recording's format from --time-unit (checked by CLI11) and --columns (InputError).
inline sim::RecordingFormat FormatOf(const std::string& time_unit, const std::string& columns) {
  sim::RecordingFormat f;
  sim::TimeUnitSeconds(time_unit, f.time_unit_s);
  f.columns = sim::ParseColumnMap(columns);
  return f;
}

}  // namespace armsim::apps
