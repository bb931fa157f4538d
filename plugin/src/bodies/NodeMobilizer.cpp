#include "NodeMobilizer.h"

#include <cmath>
#include <stdexcept>

namespace flexmech::detail {
namespace {

class NodeMobilizerImpl : public SimTK::MobilizedBody::Custom::Implementation {
 public:
  NodeMobilizerImpl(SimTK::SimbodyMatterSubsystem& matter, const std::array<bool, 6>& carried, int n)
      : Implementation(matter, n, n, 0), carried_(carried), n_(n) {
    for (int k = 0, i = 0; k < 6; ++k) slot_[k] = carried[k] ? i++ : -1;
  }
  Implementation* clone() const override { return new NodeMobilizerImpl(*this); }

  // The six Bushing coordinates from the carried ones (zero where not carried).
  void expand(const SimTK::Real* x, double out[6]) const {
    for (int k = 0; k < 6; ++k) out[k] = slot_[k] >= 0 ? x[slot_[k]] : 0.0;
  }
  SimTK::Transform calcMobilizerTransformFromQ(const SimTK::State&, int nq, const SimTK::Real* q) const override {
    check(nq);
    double a[6];
    expand(q, a);
    const SimTK::Rotation R(SimTK::BodyRotationSequence, a[0], SimTK::XAxis, a[1], SimTK::YAxis, a[2], SimTK::ZAxis);
    return {R, SimTK::Vec3(a[3], a[4], a[5])};
  }
  // The angular columns x, y1, z2 of H at the State's configuration.
  struct Axes {
    SimTK::Vec3 x, y1, z2;
  };
  Axes axes(const SimTK::State& s) const {
    const SimTK::Rotation R = getMobilizerTransform(s).R();
    // z2 = R z; y1 = Rx(a0) y = (0, cos a0, sin a0), and R z = (sin a1, -sin a0 cos a1,
    // cos a0 cos a1) gives it away from the Bushing's own singularity (cos a1 = 0).
    const SimTK::Vec3 z2(R.z());
    const double c1 = std::sqrt(z2[1] * z2[1] + z2[2] * z2[2]);
    return {SimTK::Vec3(1, 0, 0), SimTK::Vec3(0, z2[2] / c1, -z2[1] / c1), z2};
  }
  SimTK::SpatialVec multiplyByHMatrix(const SimTK::State& s, int nu, const SimTK::Real* u) const override {
    check(nu);
    double v[6];
    expand(u, v);
    const Axes a = axes(s);
    return {a.x * v[0] + a.y1 * v[1] + a.z2 * v[2], SimTK::Vec3(v[3], v[4], v[5])};
  }
  void multiplyByHTranspose(const SimTK::State& s, const SimTK::SpatialVec& F, int nu, SimTK::Real* f) const override {
    check(nu);
    const Axes a = axes(s);
    const double all[6] = {~a.x * F[0], ~a.y1 * F[0], ~a.z2 * F[0], F[1][0], F[1][1], F[1][2]};
    compress(all, f);
  }
  // H dot at the State's velocities. The angular rates come from the mobilizer's
  // angular velocity w = x r0 + y1 r1 + z2 r2 (already computed by Simbody), with
  // y1 = (0, c0, s0) and z2 = (s1, -s0 c1, c0 c1):
  //   r1 = c0 w_y + s0 w_z,   r2 = (c0 w_z - s0 w_y) / c1,   r0 = w_x - s1 r2
  // (r2 = 0 when a2 is not carried), which saves copying the speeds out of the State.
  Axes axesDot(const SimTK::State& s) const {
    const Axes a = axes(s);
    const SimTK::Vec3 w = getMobilizerVelocity(s)[0];
    const double c0 = a.y1[1], s0 = a.y1[2], c1 = c0 * a.z2[2] - s0 * a.z2[1];  // cos a1, signed
    const double r2 = carried_[2] ? (c0 * w[2] - s0 * w[1]) / c1 : 0.0;
    const double r1 = c0 * w[1] + s0 * w[2], r0 = w[0] - a.z2[0] * r2;
    const SimTK::Vec3 w1 = a.x * r0, w12 = w1 + a.y1 * r1;
    return {SimTK::Vec3(0), w1 % a.y1, w12 % a.z2};
  }
  SimTK::SpatialVec multiplyByHDotMatrix(const SimTK::State& s, int nu, const SimTK::Real* u) const override {
    check(nu);
    double v[6];
    expand(u, v);
    const Axes d = axesDot(s);
    return {d.y1 * v[1] + d.z2 * v[2], SimTK::Vec3(0)};
  }
  void multiplyByHDotTranspose(const SimTK::State& s, const SimTK::SpatialVec& F, int nu,
                               SimTK::Real* f) const override {
    check(nu);
    const Axes d = axesDot(s);
    const double all[6] = {0, ~d.y1 * F[0], ~d.z2 * F[0], 0, 0, 0};
    compress(all, f);
  }
  void setQToFitTransform(const SimTK::State&, const SimTK::Transform& X_FM, int nq, SimTK::Real* q) const override {
    check(nq);
    const SimTK::Vec3 angles = X_FM.R().convertRotationToBodyFixedXYZ();
    const double all[6] = {angles[0], angles[1], angles[2], X_FM.p()[0], X_FM.p()[1], X_FM.p()[2]};
    compress(all, q);
  }
  void setUToFitVelocity(const SimTK::State& s, const SimTK::SpatialVec& V_FM, int nu, SimTK::Real* u) const override {
    check(nu);
    // Least squares over the carried angular columns (normal equations, at most
    // 3 x 3, Gaussian elimination); the translations are read off directly.
    const Axes a = axes(s);
    const SimTK::Vec3 cols[3] = {a.x, a.y1, a.z2};
    int k[3], m = 0;
    for (int j = 0; j < 3; ++j)
      if (carried_[j]) k[m++] = j;
    double A[3][4] = {};
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < m; ++j) A[i][j] = ~cols[k[i]] * cols[k[j]];
      A[i][3] = ~cols[k[i]] * V_FM[0];
    }
    for (int i = 0; i < m; ++i)
      for (int r = i + 1; r < m; ++r) {
        const double f = A[r][i] / A[i][i];
        for (int c = i; c < 4; ++c) A[r][c] -= f * A[i][c];
      }
    double all[6] = {0, 0, 0, V_FM[1][0], V_FM[1][1], V_FM[1][2]};
    for (int i = m - 1; i >= 0; --i) {
      double v = A[i][3];
      for (int c = i + 1; c < m; ++c) v -= A[i][c] * all[k[c]];
      all[k[i]] = v / A[i][i];
    }
    compress(all, u);
  }

 private:
  void compress(const double all[6], SimTK::Real* out) const {
    for (int k = 0; k < 6; ++k)
      if (slot_[k] >= 0) out[slot_[k]] = all[k];
  }
  void check(int n) const {
    if (n != n_)
      throw std::logic_error("node mobilizer: called with " + std::to_string(n) + " coordinates, has " +
                             std::to_string(n_));
  }
  std::array<bool, 6> carried_;
  int slot_[6];
  int n_;
};

}  // namespace

SimTK::MobilizedBody makeNodeMobilizer(SimTK::MobilizedBody& parent, const SimTK::Transform& X_PF,
                                       const SimTK::Body& body, const SimTK::Transform& X_BM,
                                       const std::array<bool, 6>& carried) {
  int n = 0;
  for (bool c : carried) n += c;
  return SimTK::MobilizedBody::Custom(parent, new NodeMobilizerImpl(parent.updMatterSubsystem(), carried, n), X_PF,
                                      body, X_BM);
}

}  // namespace flexmech::detail
