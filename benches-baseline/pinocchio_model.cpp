// Native (C++) timing of the same Pinocchio model as pinocchio_model.py, without the Python
// binding overhead: crba + computeCoriolisMatrix + computeGeneralizedGravity at the state of
// mobman's `full_model` bench. The model (q = x, y, θ, φ1, φ2, q1..q5; platform and wheel
// inertias included) is built exactly as in pinocchio_model.py, which checks it against the
// reference file; this program prints M's (0,0), (2,2) and (5,5) entries and D as a sanity check.
//
// Header-only build against the headers of the PyPI `pin` wheel and Debian's Eigen; see
// README.md beside this file. Not run by CI.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>

namespace pin = pinocchio;
using Vec3 = Eigen::Vector3d;

static pin::Inertia inertia(double m, const Vec3 &com, const Vec3 &diag) {
  return pin::Inertia(m, com, diag.asDiagonal().toDenseMatrix());
}

int main(int argc, char **argv) {
  // Options: --no-wheels (nv = 8), --number N (calls per repeat), --repeat R, --only-all (time
  // only the three calls together, e.g. for an instruction count under callgrind).
  bool wheels = true, only_all = false;
  int number = 200000, repeat = 15;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--no-wheels") wheels = false;
    else if (a == "--only-all") only_all = true;
    else if (a == "--number" && i + 1 < argc) number = std::atoi(argv[++i]);
    else if (a == "--repeat" && i + 1 < argc) repeat = std::atoi(argv[++i]);
    else { std::fprintf(stderr, "unknown argument %s\n", a.c_str()); return 2; }
  }
  // docs/model.md, Platform, The arm defaults.
  const double m_p = 42.0, m_k = 2.38, i_z = 5.0, i_zz = 0.15, r = 0.127, c = 0.387,
               a_f = 0.365, a_r = 0.365;
  const double m_t = m_p + 4 * m_k;
  const double i_p = i_z + 4 * i_zz + m_k * (2 * (a_f * a_f + c * c) + 2 * (a_r * a_r + c * c));
  const double i_w = 0.5 * m_k * r * r;
  const double l1 = 1.0, l2 = 1.0, l3 = 0.5, m1 = 3.0, m2 = 2.0, m3 = 1.0, m4 = 1.0;
  const double bx = 0.5, by = 0.3, bz = 0.3;

  pin::Model model;
  model.gravity.linear(Vec3(0, 0, -9.81));
  const pin::SE3 eye = pin::SE3::Identity();
  auto at = [](double x, double y, double z) { return pin::SE3(Eigen::Matrix3d::Identity(), Vec3(x, y, z)); };
  const Vec3 minus_y(0, -1, 0);

  auto jx = model.addJoint(0, pin::JointModelPX(), eye, "x");
  auto jy = model.addJoint(jx, pin::JointModelPY(), eye, "y");
  auto jth = model.addJoint(jy, pin::JointModelRZ(), eye, "theta");
  model.appendBodyToJoint(jth, inertia(m_t, Vec3::Zero(), Vec3(0, 0, i_p)), eye);
  if (wheels) {
    for (const char *name : {"phi1", "phi2"}) {
      auto jw = model.addJoint(jth, pin::JointModelRY(), eye, name);
      model.appendBodyToJoint(jw, inertia(0.0, Vec3::Zero(), Vec3(0, i_w, 0)), eye);
    }
  }
  auto j1 = model.addJoint(jth, pin::JointModelRZ(), at(0, 0, 0), "q1");
  model.appendBodyToJoint(j1, inertia(m1, Vec3(0, 0, l1 / 2), Vec3(m1 * l1 * l1 / 12, m1 * l1 * l1 / 12, 0)), eye);
  auto j2 = model.addJoint(j1, pin::JointModelRevoluteUnaligned(minus_y), at(0, 0, l1), "q2");
  model.appendBodyToJoint(j2, inertia(m2, Vec3(l2 / 2, 0, 0), Vec3(0, m2 * l2 * l2 / 12, m2 * l2 * l2 / 12)), eye);
  auto j3 = model.addJoint(j2, pin::JointModelRevoluteUnaligned(minus_y), at(l2, 0, 0), "q3");
  model.appendBodyToJoint(j3, inertia(m3, Vec3(l3 / 2, 0, 0), Vec3(0, m3 * l3 * l3 / 12, m3 * l3 * l3 / 12)), eye);
  auto j4 = model.addJoint(j3, pin::JointModelRevoluteUnaligned(minus_y), at(l3, 0, 0), "q4");
  auto j5 = model.addJoint(j4, pin::JointModelRX(), eye, "q5");
  model.appendBodyToJoint(
      j5, inertia(m4, Vec3(bx / 2, 0, 0), m4 / 12 * Vec3(by * by + bz * bz, bx * bx + bz * bz, bx * bx + by * by)), eye);
  pin::Data data(model);

  // The state of crates/mobman-dynamics/benches/dynamics.rs: q, and q̇ = (G η, q̇_r).
  const double q10[10] = {0.5, -0.5, 0.3, 0.0, 0.0, 0.2, 0.6, -0.4, 0.3, 0.1};
  const double w[8] = {0.3, 0.7, 0.2, 0.5, -0.4, 0.6, 0.3, 1.0};
  const double th = q10[2], ct = std::cos(th), st = std::sin(th);
  double dq10[10] = {ct * (w[0] + w[1]) - st * w[2], st * (w[0] + w[1]) + ct * w[2],
                     (w[1] - w[0]) / c, 2 / r * w[0], 2 / r * w[1], w[3], w[4], w[5], w[6], w[7]};
  Eigen::VectorXd q(model.nq), dq(model.nv);
  for (int i = 0, k = 0; i < 10; ++i) {
    if (!wheels && (i == 3 || i == 4)) continue;
    q[k] = q10[i];
    dq[k] = dq10[i];
    ++k;
  }

  pin::crba(model, data, q);
  pin::computeGeneralizedGravity(model, data, q);
  const int i5 = wheels ? 5 : 3;
  std::printf("Pinocchio %s (C++, header-only), nv = %d: M00 = %.12f M22 = %.12f M55 = %.12f\n",
              PINOCCHIO_VERSION, model.nv, data.M(0, 0), data.M(2, 2), data.M(i5, i5));
  std::printf("D = ");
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
    sink += data.M(0, 0) + data.C(1, 2) + data.g[i5];
  });
  if (only_all) {
    std::printf("(sink %g)\n", sink);
    return 0;
  }
  time_it("crba", [&] { pin::crba(model, data, q); sink += data.M(0, 0); });
  time_it("computeCoriolisMatrix", [&] { pin::computeCoriolisMatrix(model, data, q, dq); sink += data.C(1, 2); });
  time_it("computeGeneralizedGravity", [&] { pin::computeGeneralizedGravity(model, data, q); sink += data.g[i5]; });
  std::printf("(sink %g)\n", sink);
  return 0;
}
