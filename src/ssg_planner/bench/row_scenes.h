// Scene texts (YAML) of rows of n arms that carry an object from one end to the other,
// for the benchmark and the tests.
#pragma once

#include <cmath>
#include <string>

namespace ssg_bench
{
/// n planar 3-DOF arms (links 0.3 0.3 0.15 m) 0.9 m apart in free space; a puck from
/// 0.6 m before the first to 0.6 m past the last.
inline std::string chainScene(int n)
{
  std::string s = "name: chain_" + std::to_string(n) + "\ngraph: {reach_model: sphere, weight: hops}\nrobots:\n";
  for (int i = 0; i < n; ++i)
    s += "  - name: r" + std::to_string(i + 1) + "\n    model: planar_arm\n    args: {links: \"0.3 0.3 0.15\"}\n" +
         "    base_pose: {xyz: [" + std::to_string(0.9 * i) + ", 0.0, 0.0]}\n" +
         "    arms:\n      - {name: arm, root: base_link, tip: tool_link, approach: [1, 0, 0], home: [1.5707963, 0, 0]}\n";
  s += "objects:\n  - {name: puck, shape: cylinder, dimensions: [0.03, 0.04], pose: {xyz: [-0.6, 0.0, 0.0]}}\n";
  s += "tasks:\n  - {name: carry, object: puck, goal: {xyz: [" + std::to_string(0.9 * (n - 1) + 0.6) + ", 0.0, 0.0]}}\n";
  return s;
}

inline std::string xyz(double x, double y, double z)
{
  return "[" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(z) + "]";
}

inline std::string boxBody(const std::string& name, double x, double y, double z, double sx, double sy, double sz)
{
  return "  - {name: " + name + ", shape: box, dimensions: " + xyz(sx, sy, sz) + ", pose: {xyz: " + xyz(x, y, z) +
         "}}\n";
}

/// n FANUC arms in a row, each on its pedestal, fenced from its neighbours; they hand a
/// can from the table at one end, through the windows, to the table at the other.
inline std::string fencedRowScene(int n)
{
  constexpr double SPACING = 1.1;  // between bases [m]
  // The fence: 2 cm thick, 1.6 m wide, 1.4 m high; its window y in [-0.25, 0.25],
  // z in [0.5, 1.0] (the shoulders are at 0.73).
  constexpr double T = 0.02, Y = 0.8, H = 1.4, W = 0.25, Z0 = 0.5, Z1 = 1.0;
  std::string s = "name: fenced_row_" + std::to_string(n) + "\ngraph: {reach_model: sphere, weight: hops}\nrobots:\n";
  for (int i = 0; i < n; ++i)
    s += "  - name: f" + std::to_string(i + 1) + "\n    model: lrmate200ic\n    base_pose: {xyz: " +
         xyz(SPACING * i, 0.0, 0.4) + ", rpy: " + xyz(0.0, 0.0, i % 2 ? M_PI : 0.0) + "}\n" +
         "    arms:\n      - {name: arm, root: base_link, tip: tool_link, approach: [0, 0, 1], "
         "home: [0.0, -0.5, 0.0, 0.0, -1.0, 0.0]}\n";
  s += "bodies:\n";
  for (int i = 0; i < n; ++i)
    s += boxBody("pedestal_" + std::to_string(i + 1), SPACING * i, 0.0, 0.2, 0.3, 0.3, 0.4);
  for (int i = 0; i + 1 < n; ++i)
  {
    const double x = SPACING * (i + 0.5);
    const std::string f = "fence_" + std::to_string(i + 1);
    s += boxBody(f + "_below", x, 0.0, Z0 / 2, T, 2 * Y, Z0);
    s += boxBody(f + "_above", x, 0.0, (Z1 + H) / 2, T, 2 * Y, H - Z1);
    s += boxBody(f + "_left", x, (W + Y) / 2, (Z0 + Z1) / 2, T, Y - W, Z1 - Z0);
    s += boxBody(f + "_right", x, -(W + Y) / 2, (Z0 + Z1) / 2, T, Y - W, Z1 - Z0);
  }
  s += boxBody("start_table", -0.6, 0.0, 0.225, 0.4, 0.6, 0.45);
  s += boxBody("goal_table", SPACING * (n - 1) + 0.6, 0.0, 0.225, 0.4, 0.6, 0.45);
  s += "objects:\n  - {name: can, shape: cylinder, dimensions: [0.035, 0.10], pose: {xyz: [-0.55, 0.0, 0.50]}}\n";
  s += "tasks:\n  - {name: carry, object: can, goal: {xyz: " + xyz(SPACING * (n - 1) + 0.55, 0.0, 0.5) + "}}\n";
  return s;
}
}  // namespace ssg_bench
