#include "tracker/param_error.h"

#include <cmath>
#include <sstream>
#include <utility>

namespace armsim::tracker {
namespace {

std::string Message(const std::string& params, const std::string& field,
                    const std::string& requirement, const std::optional<double>& got) {
  std::ostringstream out;
  out << params << '.' << field << ' ' << requirement;
  if (got) out << " (got " << *got << ')';
  return out.str();
}

}  // namespace

ParamError::ParamError(std::string params, std::string field, std::string requirement,
                       std::optional<double> got)
    : std::invalid_argument(Message(params, field, requirement, got)),
      params_(std::move(params)),
      field_(std::move(field)),
      requirement_(std::move(requirement)),
      got_(got) {}

ParamError ParamError::Within(const std::string& outer_params, const std::string& member) const {
  return ParamError(outer_params, member + "." + field_, requirement_, got_);
}

std::string ParamError::leaf() const {
  const auto dot = field_.rfind('.');
  return dot == std::string::npos ? field_ : field_.substr(dot + 1);
}

void ParamCheck::Require(bool ok, const char* field, const std::string& requirement,
                         std::optional<double> got) const {
  if (!ok) throw ParamError(params_, field, requirement, got);
}

void ParamCheck::Finite(const char* field, double value) const {
  Require(std::isfinite(value), field, "must be finite", value);
}

void ParamCheck::Positive(const char* field, double value) const {
  Require(value > 0.0, field, "must be > 0", value);
  Finite(field, value);
}

void ParamCheck::NonNegative(const char* field, double value) const {
  Require(value >= 0.0, field, "must be >= 0", value);
  Finite(field, value);
}

void ParamCheck::NotNaN(const char* field, double value) const {
  Require(!std::isnan(value), field, "must not be NaN");
}

void ParamCheck::InOpen(const char* field, double value, double lo, double hi,
                        const char* interval) const {
  Require(value > lo && value < hi, field, std::string("must be in ") + interval, value);
}

void ParamCheck::InClosed(const char* field, double value, double lo, double hi,
                          const char* interval) const {
  Require(value >= lo && value <= hi, field, std::string("must be in ") + interval, value);
}

void ParamCheck::AtLeast(const char* field, long long value, long long min) const {
  Require(value >= min, field, "must be >= " + std::to_string(min), static_cast<double>(value));
}

}  // namespace armsim::tracker
