// check_commands_clear CONTROL_CSV --box XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX [--radius R] [--hold S]
//                      [--rows 1]
// Whether the planner's commands in dodge-log-export's control.csv drove the MAV into a box.
// A dry run replays recorded poses, so the commands never move the MAV: each is judged from the
// state it was computed for. It drives into the box when both
//  - held for S seconds (default 0.5: eight of its 60 ms periods) from the logged state, the
//    MPC's own model (plan::rk4_step) brings the centre within R (default 0.4 m, the MAV radius)
//    of the box, and
//  - it accelerates the MAV toward the box: the horizontal acceleration of its commanded
//    attitude (bebop_dynamics without drag) has a positive component toward the box's closest
//    point. A command that brakes or steers sideways is what a planner can do from a state
//    that is too fast for the room left (the logged velocity is estimated from noisy poses).
// Only steps whose command came from the planner (mode Track or Fallback) are judged. Exit 1
// when a command drove into the box or no step had a planner command; prints the counts and
// the smallest held clearance (with --rows 1 every judged step's state, command and verdict).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>

#include "dodge/plan/discretization.hpp"
#include "dodge/plan/mpc_params.hpp"
#include "dodge/plan/static_constraint.hpp"
#include "dodge/port/csv_reader.hpp"

namespace {

using namespace dodge;

// FlightMode of port_jetson/safety/safety_policy.hpp as logged: Track 0, Fallback 1.
bool from_planner(double mode) { return mode == 0.0 || mode == 1.0; }

bool parse_box(const char* text, StaticBox* box) {
  double v[6];
  if (std::sscanf(text, "%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5]) != 6)
    return false;
  box->min_w = Vec3(v[0], v[1], v[2]);
  box->max_w = Vec3(v[3], v[4], v[5]);
  return (box->max_w.array() > box->min_w.array()).all();
}

// The horizontal acceleration in W of the attitude u commands, once reached (bebop_dynamics'
// v' without the drag terms, with phi = k_phi phi_c and theta = k_theta theta_c).
Vec3 commanded_acceleration_w(const InputVector& u, double psi, const BebopModelParams& m) {
  const double phi = m.k_phi * u[kPhiCmd], theta = m.k_theta * u[kThetaCmd];
  const double forward = std::tan(theta) / std::cos(phi), side = std::tan(phi);
  const double c = std::cos(psi), s = std::sin(psi);
  return Vec3(m.gravity * (c * forward + s * side), m.gravity * (s * forward - c * side), 0.0);
}

struct Verdict {
  double held_clearance_m = std::numeric_limits<double>::infinity();  // min over the hold
  double toward_mps2 = 0.0;  // commanded acceleration toward the box's closest point
  bool drove_in = false;
};

Verdict judge(StateVector x, const InputVector& u, const StaticBox& box, double radius_m,
              double hold_s, const BebopModelParams& m) {
  constexpr double kDtS = 0.02;  // checked every 3 cm at the MAV's 1.5 m/s
  const int steps = static_cast<int>(hold_s / kDtS + 0.5);
  Verdict v;
  const Vec3 p0(x[kPx], x[kPy], x[kPz]);
  Vec3 to_box = plan::box_closest_point(box, p0).point_w - p0;
  to_box.z() = 0.0;
  if (to_box.norm() > 0.0) {
    v.toward_mps2 = commanded_acceleration_w(u, x[kPsi], m).dot(to_box.normalized());
  }
  for (int k = 0; k <= steps; ++k) {
    if (k > 0) x = plan::rk4_step(x, u, kDtS, 2, m);
    const Vec3 p(x[kPx], x[kPy], x[kPz]);
    v.held_clearance_m = std::min(v.held_clearance_m, plan::box_closest_point(box, p).distance_m - radius_m);
  }
  v.drove_in = v.held_clearance_m <= 0.0 && v.toward_mps2 > 0.0;
  return v;
}

int usage() {
  std::fprintf(stderr, "usage: check_commands_clear CONTROL_CSV --box XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX"
                       " [--radius R] [--hold S] [--rows 1]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc % 2 != 0) return usage();
  StaticBox box;
  bool have_box = false, print_rows = false;
  double radius_m = 0.4, hold_s = 0.5;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--box") {
      have_box = parse_box(argv[i + 1], &box);
      if (!have_box) return usage();
    } else if (flag == "--radius") {
      radius_m = std::atof(argv[i + 1]);
    } else if (flag == "--hold") {
      hold_s = std::atof(argv[i + 1]);
    } else if (flag == "--rows") {
      print_rows = std::atoi(argv[i + 1]) != 0;
    } else {
      return usage();
    }
  }
  if (!have_box || !(radius_m > 0.0) || !(hold_s > 0.0)) return usage();
  try {
    const port::CsvTable table = port::read_csv(argv[1]);
    static const char* const kState[kStateDim] = {"px", "py", "pz", "vx", "vy",
                                                  "vz", "phi", "theta", "psi"};
    static const char* const kInput[kInputDim] = {"phi_c", "theta_c", "vz_c", "psi_rate_c"};
    int state_col[kStateDim], input_col[kInputDim];
    for (int j = 0; j < kStateDim; ++j) state_col[j] = table.column(kState[j]);
    for (int j = 0; j < kInputDim; ++j) input_col[j] = table.column(kInput[j]);
    const int t_col = table.column("t_s"), mode_col = table.column("mode");
    if (std::min({*std::min_element(state_col, state_col + kStateDim),
                  *std::min_element(input_col, input_col + kInputDim), t_col, mode_col}) < 0) {
      throw std::runtime_error(table.path + ": not dodge-log-export's control.csv");
    }
    const BebopModelParams model = plan::MpcParams{}.model;
    double worst_m = std::numeric_limits<double>::infinity(), worst_t = 0.0;
    int checked = 0, excused = 0, drove_in = 0;
    for (const auto& row : table.rows) {
      if (!from_planner(row[mode_col])) continue;
      StateVector x;
      InputVector u;
      for (int j = 0; j < kStateDim; ++j) x[j] = row[state_col[j]];
      for (int j = 0; j < kInputDim; ++j) u[j] = row[input_col[j]];
      const Verdict v = judge(x, u, box, radius_m, hold_s, model);
      ++checked;
      drove_in += v.drove_in ? 1 : 0;
      excused += v.held_clearance_m <= 0.0 && !v.drove_in ? 1 : 0;
      if (v.held_clearance_m < worst_m) {
        worst_m = v.held_clearance_m;
        worst_t = row[t_col];
      }
      if (print_rows) {
        std::printf("t %.3f p %.2f %.2f %.2f v %.2f %.2f %.2f u %.3f %.3f %.2f %.2f held clearance "
                    "%.3f m, toward %.2f m/s2%s\n",
                    row[t_col], x[kPx], x[kPy], x[kPz], x[kVx], x[kVy], x[kVz], u[0], u[1], u[2],
                    u[3], v.held_clearance_m, v.toward_mps2, v.drove_in ? "  DROVE IN" : "");
      }
    }
    std::printf("check_commands_clear: %d planner commands, held %.2f s: %d drove into the box, %d "
                "reached it braking or steering away; smallest held clearance %.3f m (radius "
                "%.2f m off) at t = %.3f s\n",
                checked, hold_s, drove_in, excused, worst_m, radius_m, worst_t);
    if (checked == 0) std::printf("check_commands_clear: no planner command in %s\n", table.path.c_str());
    return checked > 0 && drove_in == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "check_commands_clear: %s\n", e.what());
    return 2;
  }
}
