#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <string_view>

/// Number formatting for CSV rows straight into a writer's buffer (AtomicFileWriter::Reserve):
/// no allocation per value. Each function writes at `p` and returns the end of what it wrote.
namespace armsim::sim {

/// The longest text any one of the writers below produces, bytes.
constexpr std::size_t kMaxCsvField = 25;

/// "nan", "inf" or "-inf".
char* WriteNonFinite(char* p, double x);
/// Shortest text that reads back as exactly x.
char* WriteShortest(char* p, double x);
/// x with `decimals` (≤ 10) digits after the point; values too large for that (|x|·10^decimals
/// ≥ 1e15) fall back to the shortest form.
char* WriteFixed(char* p, double x, int decimals);
/// `s` as it is.
char* WriteText(char* p, std::string_view s);
/// ",w,x,y,z" of q with w ≥ 0 (q and −q are the same rotation), scalar first, 9 decimals.
char* WriteQuatWxyz(char* p, const Eigen::Quaterniond& q);

}  // namespace armsim::sim
