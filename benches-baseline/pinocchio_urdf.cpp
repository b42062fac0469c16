// Native (C++) timing of Pinocchio on a URDF arm on the REX platform, for mobman's
// `urdf_full_model` bench: crba + computeCoriolisMatrix + computeGeneralizedGravity at the same
// state. The model is built as pinocchio_model.cpp builds the paper's robot (x, y prismatic, θ
// revolute carrying the platform's m_t and I_p, two wheel joints with I_w; --no-wheels drops
// them), with the URDF (Pinocchio's own parser) appended at the mount (0.1, 0, 0.3).
// Prints M(0,0) and g as a sanity check. Not run by CI; see README.md beside this file.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/model.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/parsers/urdf.hpp>

namespace pin = pinocchio;
using Vec3 = Eigen::Vector3d;

int main(int argc, char **argv) {
  std::string urdf = "robots/ur5.urdf";
  bool wheels = true;
  int number = 200000, repeat = 15;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--no-wheels") wheels = false;
    else if (a == "--urdf" && i + 1 < argc) urdf = argv[++i];
    else if (a == "--number" && i + 1 < argc) number = std::atoi(argv[++i]);
    else if (a == "--repeat" && i + 1 < argc) repeat = std::atoi(argv[++i]);
    else { std::fprintf(stderr, "unknown argument %s\n", a.c_str()); return 2; }
  }
  // docs/model.md, Platform defaults.
  const double m_p = 42.0, m_k = 2.38, i_z = 5.0, i_zz = 0.15, r = 0.127, c = 0.387,
               a_f = 0.365, a_r = 0.365;
  const double m_t = m_p + 4 * m_k;
  const double i_p = i_z + 4 * i_zz + m_k * (2 * (a_f * a_f + c * c) + 2 * (a_r * a_r + c * c));
  const double i_w = 0.5 * m_k * r * r;

  pin::Model arm;
  pin::urdf::buildModel(urdf, arm);
  pin::Model base;
  base.gravity.linear(Vec3(0, 0, -9.81));
  const pin::SE3 eye = pin::SE3::Identity();
  auto jx = base.addJoint(0, pin::JointModelPX(), eye, "x");
  auto jy = base.addJoint(jx, pin::JointModelPY(), eye, "y");
  auto jth = base.addJoint(jy, pin::JointModelRZ(), eye, "theta");
  base.appendBodyToJoint(jx, pin::Inertia::Zero(), eye);
  base.appendBodyToJoint(jy, pin::Inertia::Zero(), eye);
  base.appendBodyToJoint(jth, pin::Inertia(m_t, Vec3::Zero(), Vec3(0, 0, i_p).asDiagonal().toDenseMatrix()), eye);
  if (wheels) {
    for (const char *name : {"phi1", "phi2"}) {
      auto jw = base.addJoint(jth, pin::JointModelRY(), eye, name);
      base.appendBodyToJoint(jw, pin::Inertia(0.0, Vec3::Zero(), Vec3(0, i_w, 0).asDiagonal().toDenseMatrix()), eye);
    }
  }
  auto frame = base.addFrame(pin::Frame("platform", jth, 0, eye, pin::OP_FRAME));
  const pin::SE3 mount(Eigen::Matrix3d::Identity(), Vec3(0.1, 0.0, 0.3));
  pin::Model model;
  pin::appendModel(base, arm, frame, mount, model);
  model.gravity.linear(Vec3(0, 0, -9.81));
  pin::Data data(model);

  // The state of crates/urdf/benches/urdf_model.rs: q, and q̇ = (G η, q̇_r).
  const int n = model.nv - (wheels ? 5 : 3);
  std::vector<double> qa = {0.2, -1.1, 1.4, -1.7, -1.5, 0.4, 0.0};
  const double x = 0.5, y = -0.5, th = 0.3, w1 = 0.3, w2 = 0.7, w3 = 0.2;
  const double ct = std::cos(th), st = std::sin(th);
  std::vector<double> qf = {x, y, th}, vf = {ct * (w1 + w2) - st * w3, st * (w1 + w2) + ct * w3, (w2 - w1) / c};
  if (wheels) {
    qf.insert(qf.end(), {0.0, 0.0});
    vf.insert(vf.end(), {2 / r * w1, 2 / r * w2});
  }
  // w = (η1, η2, η3, q̇1..q̇6) = (0.3, 0.7, 0.2, 0.5, -0.4, 0.6, 0.3, 1.0, -0.8).
  const double dqa[7] = {0.5, -0.4, 0.6, 0.3, 1.0, -0.8, 0.0};
  Eigen::VectorXd q(model.nq), dq(model.nv);
  for (size_t i = 0; i < qf.size(); ++i) { q[i] = qf[i]; dq[i] = vf[i]; }
  for (int i = 0; i < n; ++i) { q[qf.size() + i] = qa[i]; dq[vf.size() + i] = dqa[i]; }
  if (model.nq != model.nv) { std::fprintf(stderr, "continuous joints: nq != nv, not handled\n"); return 2; }

  pin::crba(model, data, q);
  pin::computeGeneralizedGravity(model, data, q);
  std::printf("Pinocchio %s (C++), %s, nv = %d: M00 = %.12f\ng = ", PINOCCHIO_VERSION, urdf.c_str(), model.nv, data.M(0, 0));
  for (int i = 0; i < model.nv; ++i) std::printf("%.6f ", data.g[i]);
  std::printf("\n");

  auto time_it = [&](const char *name, auto &&fn) {
    std::vector<double> runs;
    for (int rep = 0; rep < repeat; ++rep) {
      auto t0 = std::chrono::steady_clock::now();
      for (int i = 0; i < number; ++i) fn();
      auto t1 = std::chrono::steady_clock::now();
      runs.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / number);
    }
    std::sort(runs.begin(), runs.end());
    std::printf("%-58s best %7.1f ns   median %7.1f ns\n", name, runs.front(), runs[runs.size() / 2]);
  };
  double sink = 0;
  time_it("crba + computeCoriolisMatrix + computeGeneralizedGravity", [&] {
    pin::crba(model, data, q);
    pin::computeCoriolisMatrix(model, data, q, dq);
    pin::computeGeneralizedGravity(model, data, q);
    sink += data.M(0, 0) + data.C(1, 2) + data.g[model.nv - 1];
  });
  time_it("crba", [&] { pin::crba(model, data, q); sink += data.M(0, 0); });
  time_it("computeCoriolisMatrix", [&] { pin::computeCoriolisMatrix(model, data, q, dq); sink += data.C(1, 2); });
  time_it("computeGeneralizedGravity", [&] { pin::computeGeneralizedGravity(model, data, q); sink += data.g[0]; });
  std::printf("(sink %g)\n", sink);
  return 0;
}
