// The node bodies' mobilizer (plugin/src/bodies/NodeMobilizer.h) against the
// FunctionBased mobilizer it replaces: same q, same kinematics, same dynamics.
#include <gtest/gtest.h>

#include <array>
#include <random>

#include "../plugin/src/bodies/NodeMobilizer.h"

namespace {

// A chain of three node bodies on Ground (so that H dot of a moving parent
// enters), each with an offset mass centre and a full inertia, under gravity
// and a spring on every coordinate: built with either mobilizer.
struct Chain {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  std::vector<SimTK::MobilizedBody> bodies;
  Chain(const std::array<bool, 6>& carried, bool custom) {
    SimTK::Force::Gravity(forces, matter, SimTK::Vec3(0.3, -9.81, 1.1));
    const SimTK::Body::Rigid body(SimTK::MassProperties(1.7, SimTK::Vec3(0.02, -0.01, 0.03),
                                                        SimTK::Inertia(0.011, 0.013, 0.017, 0.001, -0.002, 0.0015)));
    const SimTK::Transform X_PF(SimTK::Rotation(0.3, SimTK::ZAxis) * SimTK::Rotation(-0.2, SimTK::XAxis),
                                SimTK::Vec3(0.1, 0.02, -0.03));
    const SimTK::Transform X_BM(SimTK::Rotation(0.1, SimTK::YAxis), SimTK::Vec3(-0.01, 0.02, 0.005));
    SimTK::MobilizedBody parent = matter.updGround();
    for (int i = 0; i < 3; ++i) {
      SimTK::MobilizedBody b;
      if (custom) {
        b = flexmech::detail::makeNodeMobilizer(parent, X_PF, body, X_BM, carried);
      } else {
        std::vector<const SimTK::Function*> f;
        std::vector<std::vector<int>> args;
        int n = 0;
        for (bool c : carried) {
          f.push_back(c ? static_cast<SimTK::Function*>(new SimTK::Function::Linear(SimTK::Vector(SimTK::Vec2(1, 0))))
                        : new SimTK::Function::Constant(0.0, 0));
          args.push_back(c ? std::vector<int>{n++} : std::vector<int>{});
        }
        b = SimTK::MobilizedBody::FunctionBased(parent, X_PF, body, X_BM, n, f, args);
      }
      bodies.push_back(b);
      parent = b;
    }
  }
};

void expectSame(const std::array<bool, 6>& carried) {
  Chain a(carried, false), b(carried, true);
  SimTK::State sa = a.system.realizeTopology(), sb = b.system.realizeTopology();
  a.system.realizeModel(sa);
  b.system.realizeModel(sb);
  ASSERT_EQ(sa.getNQ(), sb.getNQ());
  ASSERT_EQ(sa.getNU(), sb.getNU());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> r(-0.6, 0.6);
  for (int trial = 0; trial < 5; ++trial) {
    for (int i = 0; i < sa.getNQ(); ++i) sa.updQ()[i] = sb.updQ()[i] = r(rng);
    for (int i = 0; i < sa.getNU(); ++i) sa.updU()[i] = sb.updU()[i] = 10 * r(rng);
    a.system.realize(sa, SimTK::Stage::Acceleration);
    b.system.realize(sb, SimTK::Stage::Acceleration);
    for (size_t k = 0; k < a.bodies.size(); ++k) {
      const SimTK::Transform Xa = a.bodies[k].getBodyTransform(sa), Xb = b.bodies[k].getBodyTransform(sb);
      EXPECT_LT((Xa.p() - Xb.p()).norm(), 1e-14);
      EXPECT_LT((Xa.R().asMat33() - Xb.R().asMat33()).norm(), 1e-14);
      const SimTK::SpatialVec Va = a.bodies[k].getBodyVelocity(sa), Vb = b.bodies[k].getBodyVelocity(sb);
      EXPECT_LT((Va[0] - Vb[0]).norm() + (Va[1] - Vb[1]).norm(), 1e-12);
      const SimTK::SpatialVec Aa = a.bodies[k].getBodyAcceleration(sa), Ab = b.bodies[k].getBodyAcceleration(sb);
      EXPECT_LT((Aa[0] - Ab[0]).norm() + (Aa[1] - Ab[1]).norm(), 1e-9 * (1 + Aa[0].norm() + Aa[1].norm()));
    }
    const SimTK::Vector da = sa.getUDot(), db = sb.getUDot();
    EXPECT_LT((da - db).normInf(), 1e-9 * (1 + da.normInf()));
    // The fitting functions invert the kinematics: q and u back from X_FM and V_FM.
    SimTK::State sc = sb;
    const SimTK::MobilizedBody& last = b.bodies.back();
    const SimTK::Transform X_FM = last.getMobilizerTransform(sb);
    const SimTK::SpatialVec V_FM = last.getMobilizerVelocity(sb);
    last.setQToFitTransform(sc, X_FM);
    b.system.realize(sc, SimTK::Stage::Position);
    last.setUToFitVelocity(sc, V_FM);
    for (int i = 0; i < last.getNumQ(sb); ++i) {
      EXPECT_NEAR(last.getOneQ(sc, SimTK::MobilizerQIndex(i)), last.getOneQ(sb, SimTK::MobilizerQIndex(i)), 1e-12);
      EXPECT_NEAR(last.getOneU(sc, SimTK::MobilizerUIndex(i)), last.getOneU(sb, SimTK::MobilizerUIndex(i)), 1e-10);
    }
  }
}

}  // namespace

// The three subsets flexmech uses: the shaft's lateral-torsion and lateral-only nodes and the rod's nodes.
TEST(NodeMobilizer, ShaftLateralTorsionEqualsFunctionBased) { expectSame({true, true, true, true, true, false}); }
TEST(NodeMobilizer, ShaftLateralOnlyEqualsFunctionBased) { expectSame({true, true, false, true, true, false}); }
TEST(NodeMobilizer, RodNodeEqualsFunctionBased) { expectSame({true, true, false, true, true, true}); }
TEST(NodeMobilizer, AllSixEqualFunctionBased) { expectSame({true, true, true, true, true, true}); }
