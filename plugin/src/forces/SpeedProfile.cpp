#include "flexmech/forces/SpeedProfile.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace flexmech {

PiecewiseLinear::PiecewiseLinear(std::vector<double> x, std::vector<double> y, const std::string& what)
    : x_(std::move(x)), y_(std::move(y)) {
  std::ostringstream o;
  if (x_.size() != y_.size()) {
    o << what << ": " << x_.size() << " abscissae but " << y_.size() << " values (one per row)";
    throw std::invalid_argument(o.str());
  }
  if (x_.size() < 2) {
    o << what << ": needs at least two rows (got " << x_.size() << "); a constant needs no table";
    throw std::invalid_argument(o.str());
  }
  for (size_t i = 0; i < x_.size(); ++i) {
    if (!std::isfinite(x_[i]) || !std::isfinite(y_[i])) {
      o << what << ": row " << i << " is not finite";
      throw std::invalid_argument(o.str());
    }
    if (i > 0 && !(x_[i] > x_[i - 1])) {
      o << what << ": abscissae must increase strictly (row " << i << ": " << x_[i] << " after " << x_[i - 1] << ")";
      throw std::invalid_argument(o.str());
    }
  }
}

int PiecewiseLinear::findSegment(double x) const {
  if (x_.empty() || x < x_.front() || x >= x_.back()) return -1;
  // upper_bound: the first row beyond x, so a row itself starts its segment (right-sided).
  return static_cast<int>(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin()) - 1;
}

double PiecewiseLinear::calcValue(double x) const {
  if (x_.empty()) return 0;
  if (x <= x_.front()) return y_.front();
  if (x >= x_.back()) return y_.back();
  const int i = findSegment(x);
  return y_[i] + (y_[i + 1] - y_[i]) * (x - x_[i]) / (x_[i + 1] - x_[i]);
}

double PiecewiseLinear::calcSlope(double x) const {
  const int i = findSegment(x);
  if (i < 0) return 0;
  return (y_[i + 1] - y_[i]) / (x_[i + 1] - x_[i]);
}

}  // namespace flexmech
