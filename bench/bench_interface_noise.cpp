// The solid contact's noise at a hypervelocity interface (issue 12, docs/studies/failure_transition.md
// "Where the core is born"). A 2 mm AA6061-T6 plate, 10 mm in radius, strikes a 6 mm plate at
// 6.7 km/s with no lateral confinement. Until the release from the flyer's edge arrives, the exact
// solution near the axis is uniaxial strain: v_r = 0, and the interface moves at u_p = V/2.
// Everything else is the discretisation. At 0.3 us (the edge release has come about 2 mm in from
// r = 10 mm) it prints, per mesh size and contact dashpot:
// - the rms and largest |v_r| of the nodes within 0.5, 1 and 3 mm of the axis;
// - the rms of v_z - (-u_p) over the interface nodes within 3 mm.
// Asserts nothing.
//
//   bench_interface_noise [contact_damping values...]      (default: 0)
//   HVI_BENCH_PENALTY=s bench_interface_noise ...           (the contact penalty s instead of 0.4)
//   HVI_BENCH_CARRY=deg bench_interface_noise ...           (solver.contact_carry_angle_deg)
//   HVI_BENCH_CLOSING=f bench_interface_noise ...           (solver.contact_closing_fraction, 0.4)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "../tests/test_support.hpp"
#include "scene.hpp"
#include "simulation.hpp"

namespace {

// A uniform block of h-sized quads from the axis to r_max, z in [z0, z1] (mm).
hvi::PartSpec plate(const std::string& name, double r_max_mm, double z0_mm, double z1_mm, double h_mm) {
  return hvi::test::block(name, 0.0, r_max_mm, z0_mm, z1_mm, static_cast<int>(std::lround(r_max_mm / h_mm)),
                          static_cast<int>(std::lround((z1_mm - z0_mm) / h_mm)), hvi::EosKind::mie_gruneisen,
                          hvi::StrengthKind::mjc);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> dampings;
  for (int i = 1; i < argc; ++i) dampings.push_back(std::atof(argv[i]));
  if (dampings.empty()) dampings = {0.0};
  const double impact_speed = 6700.0, up = 0.5 * impact_speed, end_s = 0.3e-6;
  std::printf(
      "planar AA6061-T6 impact at %.0f m/s, no lateral confinement, state at %.2f us (exact: v_r = 0, "
      "interface v_z = -%.0f m/s)\n",
      impact_speed, end_s * 1e6, up);
  std::printf("%6s %8s %8s | %21s | %21s | %21s | %18s\n", "h_mm", "damping", "status", "r<0.5mm rms/max v_r",
              "r<1mm rms/max v_r", "r<3mm rms/max v_r", "interface rms dv_z");
  hvi::SolverSpec solver;  // the defaults, with the environment's overrides read once
  if (const char* p = std::getenv("HVI_BENCH_PENALTY")) solver.contact_penalty = std::atof(p);
  if (const char* c = std::getenv("HVI_BENCH_CARRY")) solver.contact_carry_angle_deg = std::atof(c);
  if (const char* c = std::getenv("HVI_BENCH_CLOSING")) solver.contact_closing_fraction = std::atof(c);
  for (double h_mm : {0.25, 0.125, 0.0625})
    for (double damping : dampings) {
      hvi::Scene scene;
      scene.name = "interface-noise";
      scene.time.relative_to_impact = false;
      scene.time.end = end_s;
      scene.output.hdf5 = false;
      scene.solver = solver;
      scene.solver.contact_damping = damping;
      hvi::PartSpec flyer = plate("flyer", 10.0, 0.0, 2.0, h_mm);
      flyer.velocity_z = -impact_speed;
      // the target is wider than the flyer, so its edge stays out of the first 0.3 us
      scene.parts = {flyer, plate("target", 14.0, -6.0, -0.005, h_mm)};
      hvi::Simulation sim(scene, {});
      const hvi::RunResult r = sim.run();
      const hvi::NodeStore& n = sim.state().nodes;
      std::printf("%6.4f %8.2f %8s", h_mm, damping, std::string(to_string(r.status)).c_str());
      for (double r_max : {0.5e-3, 1e-3, 3e-3}) {
        double sum2 = 0, largest = 0;
        int count = 0;
        for (int i = 0; i < n.size(); ++i) {
          if (n.r[i] <= 1e-9 || n.r[i] > r_max) continue;  // axis nodes are held at v_r = 0
          sum2 += n.vr[i] * n.vr[i];
          largest = std::max(largest, std::fabs(n.vr[i]));
          ++count;
        }
        std::printf(" | %9.1f %11.1f", std::sqrt(sum2 / std::max(count, 1)), largest);
      }
      // interface nodes: those within a quarter cell of the interface's exact position
      const double z_interface = -up * end_s - 0.005e-3;
      double sum2 = 0;
      int count = 0;
      for (int i = 0; i < n.size(); ++i)
        if (n.r[i] < 3e-3 && std::fabs(n.z[i] - z_interface) < 0.25 * h_mm * 1e-3) {
          sum2 += (n.vz[i] + up) * (n.vz[i] + up);
          ++count;
        }
      std::printf(" | %8.0f (%d nodes)\n", std::sqrt(sum2 / std::max(count, 1)), count);
    }
  return 0;
}
