// sim/analysis/allan_report.h: the Allan analysis of a recording's six inertial axes — the white
// density read back from synthetic white noise of known density, the axes' names and units,
// allan.csv and allan_fit.json — and the file front end's errors and rate note.
#include "sim/analysis/allan_report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "../test_util.h"
#include "sim/io/errors.h"
#include "sim/io/imu_csv.h"

namespace armsim::sim {
namespace {
namespace fs = std::filesystem;

constexpr double kRateHz = 100.0;
constexpr double kDurationS = 200.0;
constexpr double kGyroDensity = 1e-3;   // N, rad/s/√Hz
constexpr double kAccelDensity = 4e-3;  // N, m/s²/√Hz
constexpr double kGravity = 9.81;       // m/s², on acc_z: a constant offset leaves σ(τ) alone
// relative, fitted N vs the simulated one: 20 000 samples, and the fit spans the whole −½ line,
// so the estimate's relative standard deviation is a few % at most; 10 % is several of them
constexpr double kWhiteDensityTol = 0.10;
constexpr double kCsvRoundTripTol = 1e-12;  // relative: written shortest-exact, read by stod

/// White noise on every axis, discrete σ = N·√rate, from a fixed seed; acc_z carries gravity.
std::vector<tracker::ImuSample> WhiteNoiseSamples(double duration_s, double rate_hz,
                                                  std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> w;
  const auto n = static_cast<std::size_t>(std::llround(duration_s * rate_hz));
  const double gyr_sigma = kGyroDensity * std::sqrt(rate_hz);
  const double acc_sigma = kAccelDensity * std::sqrt(rate_hz);
  std::vector<tracker::ImuSample> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    v[i].t_s = static_cast<double>(i) / rate_hz;
    for (int a = 0; a < 3; ++a) v[i].gyr_radps[a] = gyr_sigma * w(rng);
    for (int a = 0; a < 3; ++a) v[i].acc_mps2[a] = acc_sigma * w(rng);
    v[i].acc_mps2.z() += kGravity;
  }
  return v;
}

/// One analysis for the suite: 200 s at 100 Hz (the analysis is O(n) per τ: fast).
const AllanResult& WhiteNoiseResult() {
  static const AllanResult r = AnalyseImuAllan(WhiteNoiseSamples(kDurationS, kRateHz, 42), kRateHz);
  return r;
}

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(s);
  while (std::getline(in, field, sep)) out.push_back(field);
  return out;
}

TEST(AnalyseImuAllan, RecordsTheRecordsShape) {
  const AllanResult& r = WhiteNoiseResult();
  EXPECT_EQ(r.n_samples, 20000u);
  EXPECT_NEAR(r.duration_s, kDurationS - 1.0 / kRateHz, 1e-9);  // first to last sample
  EXPECT_EQ(r.rate_hz, kRateHz);
  EXPECT_FALSE(r.rate_from_option);
  EXPECT_EQ(r.points_per_decade, 10);
  EXPECT_TRUE(r.notes.empty());
}

TEST(AnalyseImuAllan, SixAxesNamedWithTheirUnits) {
  const AllanResult& r = WhiteNoiseResult();
  const char* names[] = {"gyr_x", "gyr_y", "gyr_z", "acc_x", "acc_y", "acc_z"};
  ASSERT_EQ(r.axes.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(r.axes[i].name, names[i]);
    EXPECT_EQ(r.axes[i].unit, i < 3 ? "radps" : "mps2") << names[i];
    // every axis on the same τ
    EXPECT_EQ(r.axes[i].curve.tau_s, r.axes[0].curve.tau_s) << names[i];
  }
  EXPECT_FALSE(r.axes[0].curve.tau_s.empty());
  EXPECT_NEAR(r.axes[0].curve.tau_s.front(), 1.0 / kRateHz, 1e-15);  // m = 1
}

TEST(AnalyseImuAllan, WhiteDensityOfWhiteNoise) {
  const AllanResult& r = WhiteNoiseResult();
  ASSERT_EQ(r.axes.size(), 6u);
  EXPECT_NEAR(r.axes[0].fit.white_density, kGyroDensity, kWhiteDensityTol * kGyroDensity);
  EXPECT_FALSE(r.axes[0].fit.white_density_is_bound);
  for (std::size_t i = 0; i < 6; ++i) {
    const double n = i < 3 ? kGyroDensity : kAccelDensity;
    EXPECT_NEAR(r.axes[i].fit.white_density, n, kWhiteDensityTol * n) << r.axes[i].name;
  }
}

TEST(AnalyseImuAllan, RefusesTooFewSamplesOrABadRate) {
  const std::vector<tracker::ImuSample> two = WhiteNoiseSamples(0.02, kRateHz, 1);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_THROW(AnalyseImuAllan(two, kRateHz), std::invalid_argument);
  const std::vector<tracker::ImuSample> some = WhiteNoiseSamples(1.0, kRateHz, 1);
  EXPECT_THROW(AnalyseImuAllan(some, 0.0), std::invalid_argument);
  EXPECT_THROW(AnalyseImuAllan(some, std::nan("")), std::invalid_argument);
}

TEST(AllanCsv, HeaderAndOneRowPerTau) {
  const AllanResult& r = WhiteNoiseResult();
  const std::vector<std::string> lines = Split(AllanCsv(r), '\n');
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0], "tau_s,gyr_x_radps,gyr_y_radps,gyr_z_radps,acc_x_mps2,acc_y_mps2,acc_z_mps2");
  const std::vector<double>& tau = r.axes[0].curve.tau_s;
  ASSERT_EQ(lines.size(), 1 + tau.size());
  for (std::size_t i = 0; i < tau.size(); ++i) {
    const std::vector<std::string> f = Split(lines[1 + i], ',');
    ASSERT_EQ(f.size(), 7u) << lines[1 + i];
    EXPECT_NEAR(std::stod(f[0]), tau[i], kCsvRoundTripTol * tau[i]);
    EXPECT_NEAR(std::stod(f[1]), r.axes[0].curve.adev[i],
                kCsvRoundTripTol * r.axes[0].curve.adev[i]);
  }
}

TEST(AllanFitJson, ParsesWithTheAxesAndUnitsInTheKeys) {
  const AllanResult& r = WhiteNoiseResult();
  const nlohmann::json j = nlohmann::json::parse(AllanFitJson(r));
  EXPECT_EQ(j["n_samples"].get<std::size_t>(), 20000u);
  EXPECT_EQ(j["rate_source"].get<std::string>(), "median time step");
  ASSERT_TRUE(j["axes"].contains("gyr_x"));
  const nlohmann::json& gx = j["axes"]["gyr_x"];
  ASSERT_TRUE(gx.contains("white_density_radps_per_rthz")) << gx.dump();
  EXPECT_DOUBLE_EQ(gx["white_density_radps_per_rthz"].get<double>(), r.axes[0].fit.white_density);
  EXPECT_TRUE(gx.contains("bias_instability_radps"));
  EXPECT_TRUE(gx.contains("random_walk_radps_per_rts"));
  const nlohmann::json& az = j["axes"]["acc_z"];
  EXPECT_TRUE(az.contains("white_density_mps2_per_rthz")) << az.dump();
  EXPECT_FALSE(az.contains("white_density_radps_per_rthz"));
  EXPECT_EQ(j["axes"].size(), 6u);
  EXPECT_TRUE(j["notes"].is_array());
}

TEST(AllanFitJson, NonFiniteIsNull) {
  AllanResult r;
  r.rate_hz = std::nan("");
  AllanAxis a;
  a.name = "gyr_x";
  a.unit = "radps";
  a.fit.white_density = std::nan("");
  r.axes.push_back(a);
  const nlohmann::json j = nlohmann::json::parse(AllanFitJson(r));
  EXPECT_TRUE(j["rate_hz"].is_null());
  EXPECT_TRUE(j["axes"]["gyr_x"]["white_density_radps_per_rthz"].is_null());
}

/// A scratch folder per test, removed afterwards.
class AllanFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("armsim_allan_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  /// An IMU CSV (no magnetometer) of `rows` white-noise samples at 100 Hz.
  std::string WriteCsv(const std::string& name, std::size_t rows) const {
    const fs::path p = dir_ / name;
    std::ofstream out(p);
    out << "t_s,gyr_x_radps,gyr_y_radps,gyr_z_radps,acc_x_mps2,acc_y_mps2,acc_z_mps2\n";
    const std::vector<tracker::ImuSample> v =
        WhiteNoiseSamples(static_cast<double>(rows) / kRateHz, kRateHz, 7);
    char buf[256];
    for (const tracker::ImuSample& s : v) {
      std::snprintf(buf, sizeof buf, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", s.t_s, s.gyr_radps.x(),
                    s.gyr_radps.y(), s.gyr_radps.z(), s.acc_mps2.x(), s.acc_mps2.y(),
                    s.acc_mps2.z());
      out << buf;
    }
    return p.string();
  }
  fs::path dir_;
};

TEST_F(AllanFileTest, MissingFileIsAnInputError) {
  EXPECT_THROW(AnalyseImuAllanFile((dir_ / "no_such.csv").string(), std::nullopt, 10), InputError);
}

TEST_F(AllanFileTest, FiveRowsAreTooFew) {
  const std::string csv = WriteCsv("five.csv", 5);
  try {
    AnalyseImuAllanFile(csv, std::nullopt, 10);
    FAIL() << "no InputError for 5 rows";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("only 5 samples"), std::string::npos) << e.what();
  }
}

TEST_F(AllanFileTest, RateFromTheFileHasNoNotes) {
  const std::string csv = WriteCsv("rec.csv", 200);
  const AllanResult r = AnalyseImuAllanFile(csv, std::nullopt, 10);
  EXPECT_EQ(r.input_path, csv);
  EXPECT_EQ(r.n_samples, 200u);
  EXPECT_NEAR(r.rate_hz, kRateHz, 1e-6 * kRateHz);  // 1 / the median step, written to 1 µs
  EXPECT_FALSE(r.rate_from_option);
  EXPECT_TRUE(r.notes.empty()) << r.notes.front();
  EXPECT_EQ(r.axes.size(), 6u);
  // the same rate given: still no note
  const AllanResult same = AnalyseImuAllanFile(csv, kRateHz, 10);
  EXPECT_TRUE(same.rate_from_option);
  EXPECT_TRUE(same.notes.empty()) << same.notes.front();
}

TEST_F(AllanFileTest, RateTwoPercentOffTheFilesAddsANote) {
  const std::string csv = WriteCsv("rec.csv", 200);
  const AllanResult r = AnalyseImuAllanFile(csv, 1.02 * kRateHz, 10);
  EXPECT_TRUE(r.rate_from_option);
  EXPECT_EQ(r.rate_hz, 1.02 * kRateHz);  // analysed at the rate given
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("differs from the CSV's median rate"), std::string::npos) << r.notes[0];
  EXPECT_NE(r.notes[0].find("--rate 102 Hz"), std::string::npos) << r.notes[0];
}

TEST_F(AllanFileTest, StreamedFileGivesTheInMemoryAnalysis) {
  // the file is read as a stream and analysed an axis at a time: the same curves and fits as
  // the analysis of the samples held whole
  const std::string csv = WriteCsv("rec.csv", 3000);
  const AllanResult streamed = AnalyseImuAllanFile(csv, std::nullopt, 10);
  const AllanResult held =
      AnalyseImuAllan(ReadImuCsv(csv, ImuCsvOptions{false, false, {}}), streamed.rate_hz, 10);
  ASSERT_EQ(streamed.axes.size(), held.axes.size());
  EXPECT_EQ(AllanCsv(streamed), AllanCsv(held));
  for (std::size_t k = 0; k < held.axes.size(); ++k) {
    EXPECT_EQ(streamed.axes[k].fit.white_density, held.axes[k].fit.white_density);
    EXPECT_EQ(streamed.axes[k].fit.bias_instability, held.axes[k].fit.bias_instability);
  }
  EXPECT_EQ(streamed.n_samples, 3000u);
  EXPECT_TRUE(streamed.warnings.empty());
}

TEST_F(AllanFileTest, AGapIsAWarningNamingItsLine) {
  const std::string csv = WriteCsv("rec.csv", 300);
  std::vector<std::string> lines = testing::ReadLines(csv);
  for (std::size_t i = 150; i < lines.size(); ++i) {  // line 151 on: 1e6 s later
    const std::size_t comma = lines[i].find(',');
    lines[i] = std::to_string(std::stod(lines[i].substr(0, comma)) + 1e6) + lines[i].substr(comma);
  }
  {
    std::ofstream out(csv);
    for (const std::string& l : lines) out << l << '\n';
  }
  std::size_t rows_seen = 0;
  const AllanResult r = AnalyseImuAllanFile(
      csv, std::nullopt, 10, [&](std::size_t rows, const std::string&) { rows_seen = rows; });
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("rec.csv:151: 1 gap in time"), std::string::npos) << r.warnings[0];
  EXPECT_NE(r.warnings[0].find("the largest 1e+06 s"), std::string::npos) << r.warnings[0];
  EXPECT_EQ(rows_seen, 300u);  // the last call: the axes, with the rows read
}

TEST_F(AllanFileTest, AMovingRecordingIsAWarning) {
  // the white-noise recording, still: no warning; then tilted 5° about x after half of it
  const std::string csv = WriteCsv("rec.csv", 2000);
  EXPECT_TRUE(AnalyseImuAllanFile(csv, std::nullopt, 10).warnings.empty());
  std::vector<std::string> lines = testing::ReadLines(csv);
  const double c = std::cos(5.0 * std::numbers::pi / 180.0),
               s = std::sin(5.0 * std::numbers::pi / 180.0);
  for (std::size_t i = 1001; i < lines.size(); ++i) {
    std::vector<std::string> f = testing::Split(lines[i]);
    const double ay = std::stod(f[5]), az = std::stod(f[6]);
    f[5] = std::to_string(c * ay - s * az);
    f[6] = std::to_string(s * ay + c * az);
    std::string row = f[0];
    for (std::size_t k = 1; k < f.size(); ++k) row += "," + f[k];
    lines[i] = row;
  }
  {
    std::ofstream out(csv);
    for (const std::string& l : lines) out << l << '\n';
  }
  const AllanResult r = AnalyseImuAllanFile(csv, std::nullopt, 10);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("not a still recording"), std::string::npos) << r.warnings[0];
  EXPECT_NE(r.warnings[0].find("turns up to 2.5"), std::string::npos) << r.warnings[0];
}

}  // namespace
}  // namespace armsim::sim
