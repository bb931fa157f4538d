#pragma once
/** @file
A piecewise-linear table y(x) through rows (x_i, y_i), x strictly increasing:

    y(x) = y_i + (y_{i+1} - y_i) (x - x_i) / (x_{i+1} - x_i)    for x_i <= x <= x_{i+1}
    y(x) = y_0 for x < x_0,   y(x) = y_{n-1} for x > x_{n-1}     (held, not extrapolated)

Two uses (Drive.h):
  - a speed profile Omega(t) [rad/s] of a prescribed-speed drive (a run-up, a
    coast-down, any table of (t, speed); a linear ramp is two rows);
  - a motor's torque-speed curve T(Omega) [N m].

The slope dy/dx is piecewise constant and jumps at the rows: a prescribed speed
profile has a piecewise-constant angular acceleration, so the drive torque jumps
where the profile kinks (as a real speed controller's set-point ramp would make
it, idealised). At a row the slope is the one of the segment that starts there
(right-sided); held ends have slope 0.

Pure data: no Simbody part is needed.
*/
#include <string>
#include <vector>

namespace flexmech {

class PiecewiseLinear {
 public:
  PiecewiseLinear() = default;
  /// Throws std::invalid_argument (naming `what`, e.g. "speed profile") for fewer
  /// than two rows, sizes that differ, a non-finite value, or x not strictly
  /// increasing (the message gives the first offending row).
  PiecewiseLinear(std::vector<double> x, std::vector<double> y, const std::string& what = "table");
  int getNumRows() const { return static_cast<int>(x_.size()); }
  const std::vector<double>& getX() const { return x_; }
  const std::vector<double>& getY() const { return y_; }
  double calcValue(double x) const;
  /// dy/dx, right-sided at the rows, 0 outside the table.
  double calcSlope(double x) const;

 private:
  /// The segment [x_i, x_{i+1}) holding x, or -1 outside [x_0, x_{n-1}).
  int findSegment(double x) const;
  std::vector<double> x_, y_;
};

}  // namespace flexmech
