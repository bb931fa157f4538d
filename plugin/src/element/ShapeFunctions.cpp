#include "flexmech/element/ShapeFunctions.h"

namespace flexmech {

BendingShape calcBendingShape(double a, double l, double phi) {
  const double d = 1 / (1 + phi);
  const double a2 = a * a, a3 = a2 * a;
  BendingShape s;
  s.Nv = {d * (2 * a3 - 3 * a2 + 1 + phi * (1 - a)), d * l * (a3 - 2 * a2 + a + 0.5 * phi * (a - a2)),
          d * (-2 * a3 + 3 * a2 + phi * a), d * l * (a3 - a2 + 0.5 * phi * (a2 - a))};
  // d/ds = (1/l) d/da
  s.dNv = {d * (6 * a2 - 6 * a - phi) / l, d * (3 * a2 - 4 * a + 1 + 0.5 * phi * (1 - 2 * a)),
           d * (-6 * a2 + 6 * a + phi) / l, d * (3 * a2 - 2 * a + 0.5 * phi * (2 * a - 1))};
  s.NG = {d * 6 * (a2 - a) / l, d * (3 * a2 - 4 * a + 1 + phi * (1 - a)), d * 6 * (a - a2) / l,
          d * (3 * a2 - 2 * a + phi * a)};
  s.dNG = {d * 6 * (2 * a - 1) / (l * l), d * (6 * a - 4 - phi) / l, d * 6 * (1 - 2 * a) / (l * l),
           d * (6 * a - 2 + phi) / l};
  return s;
}

LinearShape calcLinearShape(double a, double l) {
  LinearShape s;
  s.N = {1 - a, a};
  s.dN = {-1 / l, 1 / l};
  return s;
}

}  // namespace flexmech
