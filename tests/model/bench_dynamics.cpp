// bench_dynamics: the firmware model against KDL on the same URDF, the same states, in one
// run. Names: <what>/<implementation>. Report medians:
//   bench_dynamics --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
// Rnea/kdl is KDL's TreeIdSolver_RNE on the floating-base tree (six virtual joints, as in
// the tests); RneaFixedBase/kdl is the tree kdl_parser makes (fixed base), the peer of the
// README's performance table. Fk/kdl calls TreeFkSolverPos_recursive once per frame (KDL's tree API has no
// all-frames FK).
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "firmware/model/com.hpp"
#include "firmware/model/kinematics.hpp"
#include "firmware/model/rnea.hpp"
#include "firmware/model/zmp.hpp"
#include "tests/model/hrp2_fixture.hpp"
#include "tests/model/kdl_reference.hpp"

namespace walkreach::model::test {
namespace {

constexpr int kStateCount = 64;

struct Fixture {
  const Model& model = hrp2_model();
  std::unique_ptr<Data> data = std::make_unique<Data>();
  std::unique_ptr<KdlRobot> kdl = make_kdl_robot(hrp2_urdf_path());
  KDL::Tree fixed_tree;
  std::vector<State> states;
  std::vector<KDL::JntArray> kq, kqd, kqdd;          // floating-base tree
  std::vector<KDL::JntArray> fq, fqd, fqdd;          // fixed-base tree
  std::vector<std::string> frame_names;

  Fixture() {
    kdl_parser::treeFromFile(hrp2_urdf_path(), fixed_tree);
    std::mt19937_64 rng(7);
    std::map<std::string, int> fixed_index;
    for (const auto& [name, element] : fixed_tree.getSegments()) {
      const KDL::Segment& seg = GetTreeElementSegment(element);
      if (seg.getJoint().getType() != KDL::Joint::None) fixed_index[seg.getJoint().getName()] = GetTreeElementQNr(element);
    }
    for (int s = 0; s < kStateCount; ++s) {
      State st = random_state(model, rng);
      EulerBase b{};
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      for (int k = 0; k < 3; ++k) {
        b.x[k] = u(rng), b.xd[k] = 2 * u(rng), b.xdd[k] = 10 * u(rng);
        b.e[k] = 1.2 * u(rng), b.ed[k] = 2 * u(rng), b.edd[k] = 10 * u(rng);
      }
      euler_to_local(b, st.q, st.v, st.a);
      KDL::JntArray q(kdl->nq), qd(kdl->nq), qdd(kdl->nq), q2(fixed_tree.getNrOfJoints()),
          qd2(fixed_tree.getNrOfJoints()), qdd2(fixed_tree.getNrOfJoints());
      for (int k = 0; k < 3; ++k) {
        q(kdl->q_index.at(kVirtualJoints[k])) = b.x[k];
        qd(kdl->q_index.at(kVirtualJoints[k])) = b.xd[k];
        qdd(kdl->q_index.at(kVirtualJoints[k])) = b.xdd[k];
        q(kdl->q_index.at(kVirtualJoints[3 + k])) = b.e[k];
        qd(kdl->q_index.at(kVirtualJoints[3 + k])) = b.ed[k];
        qdd(kdl->q_index.at(kVirtualJoints[3 + k])) = b.edd[k];
      }
      for (int j = 0; j < model.n_joints; ++j) {
        const int k = kdl->q_index.at(model.joint_name[j + 1]);
        q(k) = st.q[7 + j], qd(k) = st.v[6 + j], qdd(k) = st.a[6 + j];
        const int f = fixed_index.at(model.joint_name[j + 1]);
        q2(f) = st.q[7 + j], qd2(f) = st.v[6 + j], qdd2(f) = st.a[6 + j];
      }
      states.push_back(st);
      kq.push_back(q), kqd.push_back(qd), kqdd.push_back(qdd);
      fq.push_back(q2), fqd.push_back(qd2), fqdd.push_back(qdd2);
    }
    for (int f = 0; f < model.n_frames; ++f) frame_names.push_back(model.frame_name[f]);
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void Rnea_walkreach(benchmark::State& bs) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : bs) {
    const State& s = f.states[i++ & (kStateCount - 1)];
    benchmark::DoNotOptimize(rnea(f.model, *f.data, s.q, s.v, s.a).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(Rnea_walkreach)->Name("Rnea/walkreach");

void Rnea_kdl(benchmark::State& bs) {
  Fixture& f = fixture();
  KDL::TreeIdSolver_RNE id(f.kdl->tree, KDL::Vector(0, 0, -9.81));
  KDL::JntArray tau(f.kdl->nq);
  KDL::WrenchMap none;
  int i = 0;
  for (auto _ : bs) {
    const int k = i++ & (kStateCount - 1);
    id.CartToJnt(f.kq[k], f.kqd[k], f.kqdd[k], none, tau);
    benchmark::DoNotOptimize(tau.data.data());
  }
}
BENCHMARK(Rnea_kdl)->Name("Rnea/kdl");

void RneaFixedBase_kdl(benchmark::State& bs) {
  Fixture& f = fixture();
  KDL::TreeIdSolver_RNE id(f.fixed_tree, KDL::Vector(0, 0, -9.81));
  KDL::JntArray tau(f.fixed_tree.getNrOfJoints());
  KDL::WrenchMap none;
  int i = 0;
  for (auto _ : bs) {
    const int k = i++ & (kStateCount - 1);
    id.CartToJnt(f.fq[k], f.fqd[k], f.fqdd[k], none, tau);
    benchmark::DoNotOptimize(tau.data.data());
  }
}
BENCHMARK(RneaFixedBase_kdl)->Name("RneaFixedBase/kdl");

void GravityTorques_walkreach(benchmark::State& bs) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : bs) {
    const State& s = f.states[i++ & (kStateCount - 1)];
    benchmark::DoNotOptimize(gravity_torques(f.model, *f.data, s.q).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(GravityTorques_walkreach)->Name("GravityTorques/walkreach");

void ComJacobian_walkreach(benchmark::State& bs) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : bs) {
    const State& s = f.states[i++ & (kStateCount - 1)];
    benchmark::DoNotOptimize(jacobian_center_of_mass(f.model, *f.data, s.q).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(ComJacobian_walkreach)->Name("ComJacobian/walkreach");

void Com_walkreach(benchmark::State& bs) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : bs) {
    const State& s = f.states[i++ & (kStateCount - 1)];
    benchmark::DoNotOptimize(center_of_mass(f.model, *f.data, s.q).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(Com_walkreach)->Name("Com/walkreach");

void CentroidalMomentum_walkreach(benchmark::State& bs) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : bs) {
    const State& s = f.states[i++ & (kStateCount - 1)];
    benchmark::DoNotOptimize(centroidal_momentum(f.model, *f.data, s.q, s.v).data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(CentroidalMomentum_walkreach)->Name("CentroidalMomentum/walkreach");

void Fk_walkreach(benchmark::State& bs) {
  Fixture& f = fixture();
  int i = 0;
  for (auto _ : bs) {
    const State& s = f.states[i++ & (kStateCount - 1)];
    forward_kinematics(f.model, *f.data, s.q);
    update_frame_placements(f.model, *f.data);
    benchmark::DoNotOptimize(f.data->opf[0].data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(Fk_walkreach)->Name("Fk/walkreach");

void Fk_kdl(benchmark::State& bs) {
  Fixture& f = fixture();
  KDL::TreeFkSolverPos_recursive fk(f.kdl->tree);
  KDL::Frame X;
  int i = 0;
  for (auto _ : bs) {
    const int k = i++ & (kStateCount - 1);
    for (const std::string& name : f.frame_names) {
      fk.JntToCart(f.kq[k], X, name);
      benchmark::DoNotOptimize(X.p.data);
    }
  }
}
BENCHMARK(Fk_kdl)->Name("Fk/kdl");

void FrameJacobian_walkreach(benchmark::State& bs) {  // FK + one sole Jacobian
  Fixture& f = fixture();
  const int sole = find_frame(f.model, "RLEG_SOLE");
  Matrix6x J;
  int i = 0;
  for (auto _ : bs) {
    const State& s = f.states[i++ & (kStateCount - 1)];
    forward_kinematics(f.model, *f.data, s.q);
    frame_jacobian(f.model, *f.data, sole, J);
    benchmark::DoNotOptimize(J.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(FrameJacobian_walkreach)->Name("FrameJacobian/walkreach");

void FrameJacobian_kdl(benchmark::State& bs) {
  Fixture& f = fixture();
  KDL::TreeJntToJacSolver jac(f.kdl->tree);
  KDL::Jacobian J(f.kdl->nq);
  int i = 0;
  for (auto _ : bs) {
    const int k = i++ & (kStateCount - 1);
    jac.JntToJac(f.kq[k], J, "RLEG_SOLE");
    benchmark::DoNotOptimize(J.data.data());
  }
}
BENCHMARK(FrameJacobian_kdl)->Name("FrameJacobian/kdl");

void Zmp_walkreach(benchmark::State& bs) {
  Fixture& f = fixture();
  Vector3 zmp;
  int i = 0;
  for (auto _ : bs) {
    const State& s = f.states[i++ & (kStateCount - 1)];
    benchmark::DoNotOptimize(multibody_zmp(f.model, *f.data, s.q, s.v, s.a, 0.0, zmp));
    benchmark::DoNotOptimize(zmp.data());
  }
}
BENCHMARK(Zmp_walkreach)->Name("Zmp/walkreach");

}  // namespace
}  // namespace walkreach::model::test

BENCHMARK_MAIN();
