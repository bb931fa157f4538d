#include "flexmech/bodies/RodCenterline.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace flexmech {
namespace {

// Bending shape functions of Eq. (8) with their first and second derivatives in s.
struct Cubic {
  double N[4], d[4], dd[4];    // Nv1..Nv4
  double G[4], Gd[4], Gdd[4];  // NG1..NG4
};

Cubic cubic(double a, double l, double phi) {
  const double k = 1 / (1 + phi), il = 1 / l, il2 = il * il;
  Cubic c;
  c.N[0] = k * (2 * a * a * a - 3 * a * a + 1 + phi * (1 - a));
  c.d[0] = k * (6 * a * a - 6 * a - phi) * il;
  c.dd[0] = k * (12 * a - 6) * il2;
  c.N[1] = k * l * (a * a * a - 2 * a * a + a + phi / 2 * (a - a * a));
  c.d[1] = k * (3 * a * a - 4 * a + 1 + phi / 2 * (1 - 2 * a));
  c.dd[1] = k * (6 * a - 4 - phi) * il;
  c.N[2] = k * (-2 * a * a * a + 3 * a * a + phi * a);
  c.d[2] = k * (-6 * a * a + 6 * a + phi) * il;
  c.dd[2] = k * (-12 * a + 6) * il2;
  c.N[3] = k * l * (a * a * a - a * a + phi / 2 * (a * a - a));
  c.d[3] = k * (3 * a * a - 2 * a + phi / 2 * (2 * a - 1));
  c.dd[3] = k * (6 * a - 2 + phi) * il;
  c.G[0] = k * 6 * (a * a - a) * il;
  c.Gd[0] = k * 6 * (2 * a - 1) * il2;
  c.Gdd[0] = k * 12 * il2 * il;
  c.G[1] = k * (3 * a * a - 4 * a + 1 + phi * (1 - a));
  c.Gd[1] = k * (6 * a - 4 - phi) * il;
  c.Gdd[1] = k * 6 * il2;
  c.G[2] = k * 6 * (a - a * a) * il;
  c.Gd[2] = k * 6 * (1 - 2 * a) * il2;
  c.Gdd[2] = -k * 12 * il2 * il;
  c.G[3] = k * (3 * a * a - 2 * a + phi * a);
  c.Gd[3] = k * (6 * a - 2 + phi) * il;
  c.Gdd[3] = k * 6 * il2;
  return c;
}

}  // namespace

RodCenterline::RodCenterline(std::vector<double> stations, std::vector<BeamProperties> elements, double smoothing)
    : stations_(std::move(stations)), elements_(std::move(elements)), smoothing_(smoothing) {
  if (stations_.size() < 2) throw std::invalid_argument("RodCenterline: at least two stations are needed");
  if (elements_.size() + 1 != stations_.size())
    throw std::invalid_argument("RodCenterline: " + std::to_string(stations_.size()) + " stations need " +
                                std::to_string(stations_.size() - 1) + " element properties (got " +
                                std::to_string(elements_.size()) + ")");
  for (size_t i = 1; i < stations_.size(); ++i)
    if (!(stations_[i] > stations_[i - 1]))
      throw std::invalid_argument("RodCenterline: stations must increase (station " + std::to_string(i) + ")");
  if (!(smoothing_ >= 0 && smoothing_ <= 0.5))
    throw std::invalid_argument(
        "RodCenterline: smoothing must be in [0, 0.5] of the shorter "
        "neighbouring element (got " +
        std::to_string(smoothing_) + ")");
}

void RodCenterline::addElement(int e, double s, double W, double dW, double ddW, CenterlineSample& out) const {
  const double x0 = stations_[e], l = stations_[e + 1] - x0, a = (s - x0) / l;
  const BeamProperties& p = elements_[e];
  auto add = [&](int field, int node, int dof, double n, double d, double dd) {
    if (n == 0 && d == 0 && dd == 0) return;
    out.terms[field].push_back({node, dof, n * W, d * W + n * dW, dd * W + 2 * d * dW + n * ddW});
  };
  const int n1 = e, n2 = e + 1;
  // u: linear.
  add(CenterlineSample::U, n1, Ux, 1 - a, -1 / l, 0);
  add(CenterlineSample::U, n2, Ux, a, 1 / l, 0);
  // v with gamma (x-y plane).
  const Cubic cv = cubic(a, l, p.calcPhiXY(l));
  add(CenterlineSample::V, n1, Uy, cv.N[0], cv.d[0], cv.dd[0]);
  add(CenterlineSample::V, n1, Rz, cv.N[1], cv.d[1], cv.dd[1]);
  add(CenterlineSample::V, n2, Uy, cv.N[2], cv.d[2], cv.dd[2]);
  add(CenterlineSample::V, n2, Rz, cv.N[3], cv.d[3], cv.dd[3]);
  // w and beta (x-z plane): w = Nv1 w1 - Nv2 b1 + Nv3 w2 - Nv4 b2,
  // beta = -NG1 w1 + NG2 b1 - NG3 w2 + NG4 b2.
  const Cubic cw = cubic(a, l, p.calcPhiXZ(l));
  add(CenterlineSample::W, n1, Uz, cw.N[0], cw.d[0], cw.dd[0]);
  add(CenterlineSample::W, n1, Ry, -cw.N[1], -cw.d[1], -cw.dd[1]);
  add(CenterlineSample::W, n2, Uz, cw.N[2], cw.d[2], cw.dd[2]);
  add(CenterlineSample::W, n2, Ry, -cw.N[3], -cw.d[3], -cw.dd[3]);
  add(CenterlineSample::Beta, n1, Uz, -cw.G[0], -cw.Gd[0], -cw.Gdd[0]);
  add(CenterlineSample::Beta, n1, Ry, cw.G[1], cw.Gd[1], cw.Gdd[1]);
  add(CenterlineSample::Beta, n2, Uz, -cw.G[2], -cw.Gd[2], -cw.Gdd[2]);
  add(CenterlineSample::Beta, n2, Ry, cw.G[3], cw.Gd[3], cw.Gdd[3]);
}

CenterlineSample RodCenterline::sample(double s) const {
  const int ne = static_cast<int>(elements_.size());
  s = std::clamp(s, stations_.front(), stations_.back());
  CenterlineSample out;
  for (auto& t : out.terms) t.reserve(16);
  // Inside a smoothing window around an interior node?
  if (smoothing_ > 0) {
    const auto it = std::lower_bound(stations_.begin(), stations_.end(), s);
    for (int n : {static_cast<int>(it - stations_.begin()) - 1, static_cast<int>(it - stations_.begin())}) {
      if (n < 1 || n > ne - 1) continue;
      const double delta = smoothing_ * std::min(stations_[n] - stations_[n - 1], stations_[n + 1] - stations_[n]);
      if (std::abs(s - stations_[n]) >= delta) continue;
      const double h = 2 * delta, t = (s - stations_[n] + delta) / h;
      const double w = t * t * t * (10 - 15 * t + 6 * t * t);
      const double dw = 30 * t * t * (1 - t) * (1 - t) / h;
      const double ddw = 60 * t * (1 - t) * (1 - 2 * t) / (h * h);
      addElement(n - 1, s, 1 - w, -dw, -ddw, out);
      addElement(n, s, w, dw, ddw, out);
      out.element = n - 1;
      return out;
    }
  }
  int e = static_cast<int>(std::upper_bound(stations_.begin(), stations_.end(), s) - stations_.begin()) - 1;
  e = std::clamp(e, 0, ne - 1);
  addElement(e, s, 1, 0, 0, out);
  out.element = e;
  return out;
}

double RodCenterline::value(const std::vector<CenterlineTerm>& terms, const Eigen::MatrixXd& q, int order) {
  double f = 0;
  for (const CenterlineTerm& t : terms) f += (order == 0 ? t.n : order == 1 ? t.ds : t.dss) * q(t.node, t.dof);
  return f;
}

}  // namespace flexmech
