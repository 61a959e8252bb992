#pragma once

#include <optional>
#include <stdexcept>
#include <string>

/// The one error every `…Params::Validate()` of the library throws, and the checks that throw it.
namespace armsim::tracker {

/// A parameter outside its valid set. Carries the field so that a caller (a scenario reader, a
/// command line) can name its own key for it without reading the text. what() has one format:
/// "<Params>.<field> <requirement>[ (got <value>)]", e.g.
/// "QuatFilterParams.mag_norm_tol must be in (0, 1) (got 1.5)"; a nested field is a dotted path
/// from the outermost struct ("ArmTrackerParams.upper.tilt_noise_rad must be > 0 (got 0)").
class ParamError : public std::invalid_argument {
 public:
  ParamError(std::string params, std::string field, std::string requirement,
             std::optional<double> got = std::nullopt);

  const std::string& params() const { return params_; }            ///< "QuatFilterParams"
  const std::string& field() const { return field_; }              ///< "upper.tilt_noise_rad"
  const std::string& requirement() const { return requirement_; }  ///< "must be > 0"
  const std::optional<double>& got() const { return got_; }        ///< the offending value

  /// The same error seen from an enclosing struct: field becomes "<member>.<field>".
  ParamError Within(const std::string& outer_params, const std::string& member) const;

  /// The field's last component ("tilt_noise_rad" for "upper.tilt_noise_rad").
  std::string leaf() const;

 private:
  std::string params_, field_, requirement_;
  std::optional<double> got_;
};

/// The checks of one `Validate()`: each throws ParamError naming `params` and the field.
class ParamCheck {
 public:
  explicit ParamCheck(const char* params) : params_(params) {}

  /// Throws unless `ok`; `got` is quoted when given.
  void Require(bool ok, const char* field, const std::string& requirement,
               std::optional<double> got = std::nullopt) const;
  void Finite(const char* field, double value) const;       ///< finite
  void Positive(const char* field, double value) const;     ///< finite and > 0
  void NonNegative(const char* field, double value) const;  ///< finite and ≥ 0
  void NotNaN(const char* field, double value) const;       ///< not NaN (±∞ allowed)
  /// lo < value < hi (finite); `interval` is how the message writes it, e.g. "(0, 1)".
  void InOpen(const char* field, double value, double lo, double hi, const char* interval) const;
  /// lo ≤ value ≤ hi (finite); `interval` as above, e.g. "[0, 1]".
  void InClosed(const char* field, double value, double lo, double hi, const char* interval) const;
  /// value ≥ min for a count.
  void AtLeast(const char* field, long long value, long long min) const;

  /// Validates a member struct and rethrows its ParamError as a field of this one.
  template <typename Member>
  void Nested(const char* member, const Member& m) const {
    try {
      m.Validate();
    } catch (const ParamError& e) {
      throw e.Within(params_, member);
    }
  }

 private:
  const char* params_;
};

}  // namespace armsim::tracker
