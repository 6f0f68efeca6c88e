// ConstraintStateWorker (the daemon's analysis thread): the loop's side of the handoff
// allocates nothing and the worker only ever sees whole snapshots, every one offered is
// analysed or counted as replaced; and its result is the slip library's own, called here
// directly on the same grasp, and the closed form's for a pinch that spins.
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "dexhand/rt/constraint_state_worker.hpp"
#include "dexhand/slip/contact_type.hpp"

namespace dexhand {
namespace {

using slip::GraspPrediction;
using slip::GraspSnapshot;

// Results the worker's callback collected (its thread), waited for with a generous bound
// (a stall of this host is 10-140 ms; nothing here is timed).
struct Results {
  std::mutex m;
  std::condition_variable cv;
  std::vector<GraspSnapshot> snapshots;
  std::vector<GraspPrediction> predictions;
  bool torn = false;

  ConstraintStateWorker::Publish callback() {
    return [this](const GraspSnapshot& s, const GraspPrediction& p, double) {
      std::lock_guard<std::mutex> lock(m);
      // Every field of the handoff test's snapshots is made from its seq.
      const auto x = static_cast<double>(s.state_seq);
      if (s.grip != x || s.com != Eigen::Vector3d(x, -x, 2 * x) || s.utime != 3 * s.state_seq) torn = true;
      snapshots.push_back(s);
      predictions.push_back(p);
      cv.notify_all();
    };
  }
  bool wait_for(std::size_t n) {
    std::unique_lock<std::mutex> lock(m);
    return cv.wait_for(lock, std::chrono::seconds(60), [&] { return predictions.size() >= n; });
  }
};

TEST(ConstraintStateWorker, LoopSideAllocatesNothingAndEverySnapshotIsTakenWholeOrCounted) {
  Results r;
  ConstraintStateWorker worker(slip::PredictionSettings{}, 1000.0, r.callback());
  worker.start();
  constexpr std::int64_t kN = 50000;
  GraspSnapshot s;
  s.num_contacts = 1;  // no grasp: the worker's analysis is quick, the handoff is the test
  const long before = counted_allocations();
  {
    const ThreadAllocationScope counting;  // this thread only: the worker may allocate
    for (std::int64_t i = 0; i < kN; ++i) {
      const auto x = static_cast<double>(i);
      s.state_seq = i;
      s.utime = 3 * i;
      s.grip = x;
      s.com = Eigen::Vector3d(x, -x, 2 * x);
      worker.offer_from_rt(s);
    }
  }
  EXPECT_EQ(counted_allocations() - before, 0) << "offer_from_rt allocated";
  worker.stop();
  worker.run_once();  // the last one, if the thread had not taken it
  std::lock_guard<std::mutex> lock(r.m);
  EXPECT_FALSE(r.torn);
  ASSERT_FALSE(r.snapshots.empty());
  for (std::size_t i = 1; i < r.snapshots.size(); ++i) {
    ASSERT_GT(r.snapshots[i].state_seq, r.snapshots[i - 1].state_seq);
  }
  EXPECT_EQ(r.snapshots.back().state_seq, kN - 1);  // the newest is never lost
  // Taken (analysed: no grasp) or replaced by a newer one: each offered snapshot, once.
  EXPECT_EQ(worker.no_grasp() + worker.overwritten(), kN);
  EXPECT_EQ(worker.analysed() + worker.failed(), 0);
  for (const auto& p : r.predictions) EXPECT_EQ(p.status, GraspPrediction::Status::kNoGrasp);
}

// A pinch as the can's in controlled_pinch: two tips on a line along palm x, normals along
// it, the centre of mass 10 mm off the line horizontally (palm y), gravity -z. The
// weight's moment about the line, M = -0.01 m g (about +x), is split equally by the equal
// twist stiffnesses (eq. 5.9); each contact's twisting limit is c F (beta F^(4/3), eq.
// 6.17), its tangential load m g / 2 against mu F. So at F = 5 N (c F = 1.25e-3 < |M| / 2
// = 4.9e-3, m g / 2 = 0.49 N < mu F = 2.5 N) the tips twist and stick (state [2, 2]:
// point contacts with friction) and the can spins about the line in the sense of M; at
// F = 30 N (c F = 7.5e-3 > |M| / 2) it is held ([1, 1]: soft fingers).
GraspSnapshot pinch(double force) {
  GraspSnapshot s;
  s.state_seq = 7;
  s.num_contacts = 2;
  s.finger = {0, 2, 0, 0};
  s.point[0] = Eigen::Vector3d(0.02, 0.06, 0.08);
  s.point[1] = Eigen::Vector3d(0.09, 0.06, 0.08);
  s.inward_normal[0] = Eigen::Vector3d::UnitX();  // into the object: the thumb pushes +x
  s.inward_normal[1] = -Eigen::Vector3d::UnitX();
  s.normal_force = {force, force, 0.0, 0.0};
  s.com = Eigen::Vector3d(0.055, 0.07, 0.08);
  s.mass = 0.1;
  s.gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
  return s;
}

slip::PredictionSettings can_settings() {
  slip::PredictionSettings p;
  p.mu = 0.5;
  p.twisting_coefficient = 2.5e-4;
  return p;
}

// The library called directly on \p s's grasp, built here: the pinch frame of a line
// along palm x is palm axes at the midpoint.
struct Direct {
  slip::ConstraintState state;
  slip::StateMotion motion;
};
Direct direct_pinch(const GraspSnapshot& s, const slip::PredictionSettings& p) {
  const double half = 0.5 * (s.point[1] - s.point[0]).norm();
  const Eigen::Vector3d mid = 0.5 * (s.point[0] + s.point[1]);
  slip::FingertipStiffness k;
  k << p.tangential_stiffness, p.tangential_stiffness, p.normal_stiffness, 0, 0, p.twist_stiffness;
  slip::SlipGrasp g;
  std::vector<Wrench> gw;
  for (int i = 0; i < 2; ++i) {
    const double sign = i == 0 ? -1.0 : 1.0;
    const double F = s.normal_force[static_cast<std::size_t>(i)];
    g.contacts.push_back(slip::make_slip_contact(Eigen::Vector3d(sign * half, 0, 0),
                                                 Eigen::Vector3d(sign, 0, 0), k, p.mu,
                                                 p.twisting_coefficient / std::cbrt(F)));
    gw.push_back(make_wrench(Eigen::Vector3d(0, 0, -F), Eigen::Vector3d::Zero()));
  }
  const Eigen::Vector3d f = s.mass * s.gravity;
  const Wrench load = make_wrench(f, (s.com - mid).cross(f));
  Direct d;
  d.state = slip::constraint_state(g, gw, load);
  d.motion = slip::state_motion(g, d.state, load);
  return d;
}

TEST(ConstraintStateWorker, PinchResultIsTheLibrarysAndTheClosedForms) {
  Results r;
  const slip::PredictionSettings settings = can_settings();
  ConstraintStateWorker worker(settings, 50.0, r.callback());
  worker.start();
  const GraspSnapshot spin = pinch(5.0), held = pinch(30.0);
  worker.offer_from_rt(spin);
  ASSERT_TRUE(r.wait_for(1));
  worker.offer_from_rt(held);
  ASSERT_TRUE(r.wait_for(2));
  worker.stop();
  std::lock_guard<std::mutex> lock(r.m);
  const GraspPrediction& ps = r.predictions[0];
  const GraspPrediction& ph = r.predictions[1];
  EXPECT_EQ(worker.analysed(), 2);

  // The library directly.
  const Direct ds = direct_pinch(spin, settings), dh = direct_pinch(held, settings);
  ASSERT_EQ(ps.status, GraspPrediction::Status::kAnalysed) << ps.error;
  EXPECT_TRUE(ps.pinch_frame);
  EXPECT_EQ(ps.code, slip::constraint_state_code(ds.state));
  EXPECT_EQ(ps.outcome, ds.motion.outcome);
  EXPECT_EQ(ph.code, slip::constraint_state_code(dh.state));
  EXPECT_EQ(ph.outcome, dh.motion.outcome);
  // The frame is palm axes at the midpoint: the library's twist is at the midpoint; the
  // worker's at the COM, v_com = v_mid + w x (com - mid).
  const Eigen::Vector3d mid = 0.5 * (spin.point[0] + spin.point[1]);
  Twist at_com;
  at_com << ds.motion.twist.head<3>() + ds.motion.twist.tail<3>().cross(spin.com - mid),
      ds.motion.twist.tail<3>();
  EXPECT_LT((ps.twist - at_com.normalized()).norm(), 1e-12);

  // The closed form.
  EXPECT_EQ(ps.code, 22);
  EXPECT_EQ(ps.outcome, slip::SlipOutcome::kUniqueTwist);
  EXPECT_EQ(ph.code, 11);
  EXPECT_EQ(ph.outcome, slip::SlipOutcome::kHeld);
  // The spin: about the line (x), in the sense of M (-x), the COM moving on a circle
  // about the line: v_com parallel to w x (com - mid) = -x x (0, 0.01, 0) = (0, 0, -0.01).
  const Eigen::Vector3d w = ps.twist.tail<3>(), v = ps.twist.head<3>();
  EXPECT_LT((w.normalized() - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-9) << ps.twist.transpose();
  EXPECT_LT((v - w.cross(spin.com - mid)).norm(), 1e-9) << ps.twist.transpose();
  EXPECT_LT(v.z(), 0.0);  // the COM falls
}

TEST(ConstraintStateWorker, ThreeContactsInPalmAxesAtTheComAreTheLibrarys) {
  // Three tips around a block (thumb -y face, index and middle +y face), the COM between.
  GraspSnapshot s;
  s.num_contacts = 3;
  s.finger = {0, 1, 2, 0};
  s.point[0] = Eigen::Vector3d(0.05, 0.03, 0.09);
  s.point[1] = Eigen::Vector3d(0.035, 0.07, 0.09);
  s.point[2] = Eigen::Vector3d(0.065, 0.07, 0.09);
  s.inward_normal[0] = Eigen::Vector3d::UnitY();
  s.inward_normal[1] = -Eigen::Vector3d::UnitY();
  s.inward_normal[2] = -Eigen::Vector3d::UnitY();
  s.com = Eigen::Vector3d(0.05, 0.05, 0.085);
  s.mass = 0.1404;
  s.gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
  const slip::PredictionSettings settings;  // the block's mu 0.6, c 2.8e-4 m
  for (const double F : {0.3, 2.0}) {
    s.normal_force = {2 * F, F, F, 0.0};
    const GraspPrediction p = slip::predict_constraint_state(s, settings);
    ASSERT_EQ(p.status, GraspPrediction::Status::kAnalysed) << p.error;
    EXPECT_FALSE(p.pinch_frame);
    // Directly: points from the COM, outward normals, beta = c / F^(1/3).
    slip::FingertipStiffness k;
    k << 1000.0, 1000.0, 2000.0, 0.0, 0.0, 0.05;
    slip::SlipGrasp g;
    std::vector<Wrench> gw;
    for (int i = 0; i < 3; ++i) {
      const auto j = static_cast<std::size_t>(i);
      g.contacts.push_back(slip::make_slip_contact(s.point[j] - s.com, -s.inward_normal[j], k, 0.6,
                                                   2.8e-4 / std::cbrt(s.normal_force[j])));
      gw.push_back(make_wrench(Eigen::Vector3d(0, 0, -s.normal_force[j]), Eigen::Vector3d::Zero()));
    }
    const Wrench load = make_wrench(s.mass * s.gravity, Eigen::Vector3d::Zero());
    const slip::ConstraintState st = slip::constraint_state(g, gw, load);
    const slip::StateMotion mo = slip::state_motion(g, st, load);
    EXPECT_EQ(p.code, slip::constraint_state_code(st)) << "F " << F;
    EXPECT_EQ(p.outcome, mo.outcome) << "F " << F;
    if (mo.outcome == slip::SlipOutcome::kUniqueTwist) {
      EXPECT_LT((p.twist - mo.twist).norm(), 1e-12);
    }
    // Closed form at F = 0.3 N: the friction of all three tips, mu (2F + F + F) = 0.72 N,
    // is less than the weight, 1.377 N, so no state holds the block.
    if (F == 0.3) {
      EXPECT_NE(p.outcome, slip::SlipOutcome::kHeld) << p.code;
    }
  }
  // Bad input is refused with its name, not analysed.
  s.inward_normal[1] = Eigen::Vector3d(0.0, std::nan(""), 0.0);
  const GraspPrediction bad = slip::predict_constraint_state(s, settings);
  EXPECT_EQ(bad.status, GraspPrediction::Status::kFailed);
  EXPECT_NE(bad.error.find("contact 1 (finger 1) normal"), std::string::npos) << bad.error;
}

}  // namespace
}  // namespace dexhand
