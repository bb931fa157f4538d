#pragma once
// Input checks shared by the element layer: each names the quantity, where it
// belongs and the value found, so that a bad scene reads as a clear message.
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace flexmech::detail {

inline std::string formatValue(double value) {
  std::ostringstream out;
  out.precision(12);
  out << value;
  return out.str();
}

/// Throws std::invalid_argument "<where>: <what> must be positive and finite (got v)".
inline void requirePositive(double value, const std::string& what, const std::string& where) {
  if (!(value > 0) || !std::isfinite(value))
    throw std::invalid_argument(where + ": " + what + " must be positive and finite (got " + formatValue(value) + ")");
}

/// As requirePositive, but +infinity is allowed (a rigid limit).
inline void requirePositiveOrInfinite(double value, const std::string& what, const std::string& where) {
  if (!(value > 0) || std::isnan(value))
    throw std::invalid_argument(where + ": " + what + " must be positive (got " + formatValue(value) + ")");
}

inline void requireNonNegative(double value, const std::string& what, const std::string& where) {
  if (!(value >= 0) || !std::isfinite(value))
    throw std::invalid_argument(where + ": " + what + " must be zero or positive and finite (got " +
                                formatValue(value) + ")");
}

}  // namespace flexmech::detail
