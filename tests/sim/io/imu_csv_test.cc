// The CSV edge (sim/io/imu_csv.h): its own number parser gives exactly std::from_chars's doubles,
// the streaming reader the same samples as ReadImuCsv, lenient mode keeps NaN rows and counts
// them, and the reference reader's rules.
#include "sim/io/imu_csv.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/io/errors.h"

namespace armsim::sim {
namespace {

namespace fs = std::filesystem;

class ImuCsvTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("imu_csv_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  std::string Error(const std::string& path, const ImuCsvOptions& opt = {}) {
    try {
      ReadImuCsv(path, opt);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

const char* kHeader = "t,gx,gy,gz,ax,ay,az,mx,my,mz\n";

double FromChars(const std::string& text) {
  std::string_view s = text;
  if (s.size() > 1 && s.front() == '+') s.remove_prefix(1);
  double x = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
  EXPECT_EQ(r.ec, std::errc()) << text;
  return x;
}

// Numbers in the shapes real files have (and some they rarely have): every one must read back
// bit for bit as std::from_chars reads it.
TEST_F(ImuCsvTest, NumbersAreBitIdenticalToFromChars) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mag(-8.0, 4.0), sign(-1.0, 1.0);
  const char* formats[] = {"%.10g", "%.17g", "%.4f",  "%.12f", "%.3e", "%.16e",
                           "%.0f",  "%.19f", "%.22f", "%.25f", "%a"};
  std::string text = kHeader;
  std::vector<std::string> cells;
  int t = 0;
  for (int row = 0; row < 3000; ++row) {
    std::string line = std::to_string(t++);
    for (int k = 0; k < 9; ++k) {
      const double v = (sign(rng) < 0 ? -1.0 : 1.0) * std::pow(10.0, mag(rng));
      char buf[128];
      const char* fmt = formats[(row * 9 + k) % (sizeof formats / sizeof *formats)];
      if (std::strcmp(fmt, "%a") == 0) fmt = "%.6g";  // from_chars(general) takes no hex
      std::snprintf(buf, sizeof buf, fmt, v);
      std::string cell = buf;
      if ((row + k) % 13 == 0) cell = "+" + cell;
      if ((row + k) % 17 == 0) cell = " " + cell + " ";
      if ((row + k) % 29 == 0) cell = "0.0035";
      if ((row + k) % 31 == 0) cell = "-0";
      if ((row + k) % 37 == 0) cell = "123456789012345678901234";
      cells.push_back(cell);
      line += "," + cell;
    }
    text += line + ((row % 5 == 0) ? "\r\n" : "\n");
  }
  const auto samples = ReadImuCsv(Write("numbers.csv", text));
  ASSERT_EQ(samples.size(), 3000u);
  std::size_t c = 0;
  for (const auto& s : samples) {
    const double v[9] = {s.gyr_radps.x(), s.gyr_radps.y(), s.gyr_radps.z(),
                         s.acc_mps2.x(),  s.acc_mps2.y(),  s.acc_mps2.z(),
                         s.mag_uT.x(),    s.mag_uT.y(),    s.mag_uT.z()};
    for (double x : v) {
      std::string cell = cells[c++];
      while (!cell.empty() && cell.front() == ' ') cell.erase(0, 1);
      while (!cell.empty() && cell.back() == ' ') cell.pop_back();
      const double expected = FromChars(cell);
      ASSERT_EQ(std::memcmp(&x, &expected, sizeof x), 0) << cell << " read as " << x;
    }
  }
}

TEST_F(ImuCsvTest, StreamingReaderMatchesReadImuCsv) {
  std::string text =
      "t_s,gyr_x_radps,gyr_y_radps,gyr_z_radps,acc_x_mps2,acc_y_mps2,acc_z_mps2,"
      "mag_x_uT,mag_y_uT,mag_z_uT,extra\n";
  for (int i = 0; i < 500; ++i) {
    text += std::to_string(i * 0.01) + ",0.1,-0.2," + std::to_string(i) + ",0,0,9.81,20,0," +
            (i == 7 ? "nan" : "-40") + ",x\n";
    if (i == 100) text += "\n   \n";
  }
  const std::string path = Write("stream.csv", text);
  ImuCsvOptions opt;
  opt.allow_nonfinite = true;
  ImuCsvReport a, b;
  const auto all = ReadImuCsv(path, opt, &a);
  std::vector<tracker::ImuSample> streamed;
  std::vector<std::size_t> lines;
  ForEachImuSample(path, opt, &b, [&](const tracker::ImuSample& s, std::size_t line) {
    streamed.push_back(s);
    lines.push_back(line);
  });
  ASSERT_EQ(all.size(), 500u);
  ASSERT_EQ(streamed.size(), all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(streamed[i].t_s, all[i].t_s);
    EXPECT_EQ(streamed[i].gyr_radps, all[i].gyr_radps);
    EXPECT_EQ(streamed[i].acc_mps2, all[i].acc_mps2);
    EXPECT_EQ(lines[i], a.lines[i]);
  }
  EXPECT_EQ(a.lines[102], 106u);  // two blank lines after data line 101
  EXPECT_EQ(a.nonfinite_rows, 1u);
  EXPECT_EQ(a.first_nonfinite_line, 9u);
  EXPECT_EQ(a.first_nonfinite_column, "mag_z_uT");
  EXPECT_EQ(b.nonfinite_rows, 1u);
  EXPECT_EQ(b.first_nonfinite_line, 9u);
  EXPECT_TRUE(std::isnan(all[7].mag_uT.z()));
}

TEST_F(ImuCsvTest, StrictErrorsNameFileLineAndColumn) {
  const std::string good = std::string(kHeader) + "0,0,0,0,0,0,9.8,1,2,3\n";
  std::string p = Write("nan.csv", good + "0.1,0,nan,0,0,0,9.8,1,2,3\n");
  EXPECT_EQ(Error(p), p + ":3: column 'gy': 'nan' is not a finite number");
  ImuCsvOptions lenient;
  lenient.allow_nonfinite = true;
  EXPECT_EQ(Error(p, lenient), "");
  p = Write("tnan.csv", good + "nan,0,0,0,0,0,9.8,1,2,3\n");
  EXPECT_EQ(Error(p, lenient),
            p + ":3: column 't': 'nan' is not a finite number (a time must be finite)");
  p = Write("count.csv", good + "0.1,0,x,0,0,0,9.8,1,2\n");  // the count is reported first
  EXPECT_EQ(Error(p), p + ":3: expected 10 columns as in the header, found 9");
  p = Write("text.csv", good + "0.1,0,1.2.3,0,0,0,9.8,1,2,3\n");
  EXPECT_EQ(Error(p), p + ":3: column 'gy': '1.2.3' is not a number");
  p = Write("empty_cell.csv", good + "0.1,0, ,0,0,0,9.8,1,2,3\n");
  EXPECT_EQ(Error(p), p + ":3: column 'gy': empty value");
  p = Write("range.csv", good + "0.1,0,1e999,0,0,0,9.8,1,2,3\n");
  EXPECT_EQ(Error(p), p + ":3: column 'gy': '1e999' is out of range");
  p = Write("back.csv", good + "0,0,0,0,0,0,9.8,1,2,3\n");
  EXPECT_EQ(Error(p), p + ":3: column 't': time 0 s does not increase (line 2 has 0 s)");
  p = Write("header_only.csv", kHeader);
  EXPECT_EQ(Error(p), p + ":2: no data rows after the header");
  p = Write("empty.csv", "");
  EXPECT_NE(Error(p).find(p + ":1: empty file"), std::string::npos);
  p = Write("twice.csv", "t,gx,gy,gz,ax,ay,az,mx,my,mz,gx\n");
  EXPECT_EQ(Error(p), p + ":1: column 'gx': appears twice in the header (columns 2 and 11)");
  EXPECT_NE(Error((dir_ / "missing.csv").string()).find("cannot open: No such file"),
            std::string::npos);
}

TEST_F(ImuCsvTest, ColumnsMappedByTheirHeaderNames) {
  const auto map = ParseColumnMap("t=Time, gx=GX,gy=GY,gz=GZ,acc_x_mps2=AX,ay=AY,az=AZ");
  EXPECT_EQ(map.at("t_s"), "Time");  // keys: armsim's names, short ones accepted
  EXPECT_EQ(map.at("gyr_x_radps"), "GX");
  EXPECT_EQ(map.at("acc_x_mps2"), "AX");
  EXPECT_TRUE(ParseColumnMap("").empty());
  EXPECT_THROW(ParseColumnMap("gyro=GX"), InputError);
  EXPECT_THROW(ParseColumnMap("gx=GX,gyr_x_radps=G"), InputError);  // one column, twice
  EXPECT_THROW(ParseColumnMap("gx="), InputError);

  const std::string path = Write("own.csv",
                                 "Time,GX,GY,GZ,AX,AY,AZ,t\n"
                                 "0.00,0.1,0.2,0.3,0,0,9.8,99\n"
                                 "0.01,0.1,0.2,0.3,0,0,9.8,98\n");
  ImuCsvOptions opt;
  opt.require_mag = false;
  opt.format.columns = map;
  opt.format.time_unit_s = 1e-3;
  const auto samples = ReadImuCsv(path, opt);
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_EQ(samples[1].t_s, 0.01 * 1e-3);  // "Time", in ms, not the file's own "t" column
  EXPECT_EQ(samples[1].gyr_radps.y(), 0.2);
  EXPECT_EQ(samples[1].acc_mps2.z(), 9.8);
  opt.format.columns["t_s"] = "Zeit";
  try {
    ReadImuCsv(path, opt);
    FAIL() << "an absent mapped column was not refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("column 'Zeit': missing from the header (--columns "
                                         "t_s=Zeit)"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(ImuCsvTest, ReferenceRows) {
  const std::string p = Write("ref.csv",
                              "t,qw,qx,qy,qz,movement\n0,1,0,0,0,0\n0.5,nan,nan,nan,nan,1\n"
                              "1,0.5,0.5,0.5,0.5,1\n");
  const ReferenceCsv ref = ReadReferenceCsv(p);
  ASSERT_EQ(ref.rows.size(), 3u);
  EXPECT_FALSE(ref.rows[0].movement);
  EXPECT_TRUE(std::isnan(ref.rows[1].wxyz[0]));
  EXPECT_TRUE(ref.rows[2].movement);
  EXPECT_EQ(ref.lines[2], 4u);
  const std::string bad = Write("bad_ref.csv", "t,qw,qx,qy,qz,movement\n0,1,0,0,0,0.5\n");
  try {
    ReadReferenceCsv(bad);
    FAIL() << "movement 0.5 accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), bad + ":2: column 'movement': '0.5' must be 0 or 1");
  }
}

// A sensor turning slowly about a horizontal axis (20°/s, 100 Hz, 10 s), exact gravity: its gyro
// in rad/s passes, the same gyro in deg/s is refused although it never exceeds the fast check's
// 35 "rad/s"; a still recording cannot tell and passes. (The BROAD trials, real recordings in
// rad/s, are tracked by apps.broad and apps.broad_excerpt: no turn vote refuses them.)
std::vector<tracker::ImuSample> SlowTurn(double gyro_scale, double rate_deg_s) {
  std::vector<tracker::ImuSample> out;
  const double w = rate_deg_s * 3.14159265358979323846 / 180.0;
  for (int i = 0; i < 1000; ++i) {
    tracker::ImuSample x;
    x.t_s = 0.01 * i;
    const Eigen::Quaterniond q(Eigen::AngleAxisd(w * x.t_s, Eigen::Vector3d::UnitX()));
    x.gyr_radps = Eigen::Vector3d(w, 0.0, 0.0) * gyro_scale;
    x.acc_mps2 = q.conjugate() * Eigen::Vector3d(0.0, 0.0, -9.80665);  // specific force: up
    x.mag_uT = q.conjugate() * Eigen::Vector3d(20.0, 0.0, 45.0);
    out.push_back(x);
  }
  return out;
}

std::string UnitsMessage(const std::vector<tracker::ImuSample>& samples) {
  bool short_names = true;
  ImuUnitsCheck check("slow.csv", &short_names);
  try {
    for (std::size_t i = 0; i < samples.size(); ++i) check.Add(samples[i], i + 2);
    check.Finish();
  } catch (const ImuUnitsError& e) {
    return e.what();
  }
  return "";
}

TEST(ImuUnitsCheck, AGyroInDegreesPerSecondIsFoundOnSlowMotion) {
  EXPECT_EQ(UnitsMessage(SlowTurn(1.0, 20.0)), "");
  const std::string m = UnitsMessage(SlowTurn(180.0 / 3.14159265358979323846, 20.0));
  EXPECT_EQ(m.rfind("slow.csv: columns gx,gy,gz: in ", 0), 0u) << m;
  EXPECT_NE(m.find("slow turns the gyro read as deg/s predicts the accelerometer's gravity "
                   "direction better than read as rad/s"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("these look like deg/s"), std::string::npos) << m;
  EXPECT_EQ(UnitsMessage(SlowTurn(180.0 / 3.14159265358979323846, 0.0)), "");  // still: no turns
  // a 10 % scale error is still rad/s
  EXPECT_EQ(UnitsMessage(SlowTurn(1.1, 20.0)), "");
}

}  // namespace
}  // namespace armsim::sim
