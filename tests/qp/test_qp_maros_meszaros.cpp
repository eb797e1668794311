// External benchmark: the 20 dense positive-definite Maros–Meszaros problems (data/maros_meszaros,
// converted from qpsolvers/maros_meszaros_qpbenchmark, Apache-2.0) are solved to the reference
// objective within 1e-6 relative (1e-8 absolute near zero), with KKT residuals <= 1e-8 scaled.
// The three largest are [slow] (host Release only).
#include <cstdlib>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>

#include "qp_file.hpp"
#include "qp_test_support.hpp"

using namespace dodge::qp;

namespace {

constexpr int kN = 900;   // MOSARQP2
constexpr int kM = 1001;  // KSIP
using Solver = QpSolver<kN, kM>;
using Data = QpData<kN, kM>;

std::string data_dir() {
  const char* root = std::getenv("DODGE_SOURCE_DIR");
  return std::string(root ? root : DODGE_QP_SOURCE_DIR) + "/tests/qp/data/maros_meszaros/";
}

void solve_file(const std::string& name) {
  file::QpFile f;
  std::string error;
  INFO(name);
  REQUIRE(file::read_qp_file(data_dir() + name + ".qp", f, error));
  auto data = std::make_unique<Data>();
  auto solver = std::make_unique<Solver>();
  REQUIRE(file::to_qp_data(f, *data));
  const QpStatus status = solver->solve(*data);
  INFO("status " << to_string(status) << " iterations " << solver->info().iterations);
  REQUIRE(status == QpStatus::Solved);
  const double objective = solver->info().objective + f.r;
  INFO("objective " << objective << " reference " << f.objective);
  CHECK(std::abs(objective - f.objective) <= std::fmax(1e-6 * std::abs(f.objective), 1e-8));
  const auto kkt = test::check_kkt(*data, solver->solution());
  INFO("stationarity " << kkt.stationarity << " primal " << kkt.primal << " dual sign "
                       << kkt.dual_sign << " complementarity " << kkt.complementarity);
  CHECK(kkt.worst() <= 1e-8);
}

}  // namespace

TEST_CASE("Maros-Meszaros: the small and medium dense problems", "[qp][mm]") {
  const char* names[] = {"DUAL1",  "DUAL2", "DUAL3", "DUAL4", "DUALC1",   "DUALC5",   "HS118",
                         "HS21",   "HS268", "HS35",  "HS35MOD", "HS76",   "KSIP",     "QPCBLEND",
                         "QPCBOEI2", "QPTEST", "S268"};
  for (const char* name : names) solve_file(name);
}

TEST_CASE("Maros-Meszaros: the large dense problems", "[qp][mm][slow]") {
  for (const char* name : {"MOSARQP2", "QPCBOEI1", "QPCSTAIR"}) solve_file(name);
}

TEST_CASE("the .qp reader names the file and line of an error", "[qp]") {
  const std::string path = "qp_reader_bad_input.qp";
  {
    std::ofstream out(path);
    out << "# bad\nname BAD\nn 2\nm 0\nr 0\nobjective 1\nP 1\n0 0 x\n";
  }
  file::QpFile f;
  std::string error;
  REQUIRE_FALSE(file::read_qp_file(path, f, error));
  CHECK(error.find(path + ":8:") == 0);
  {
    std::ofstream out(path);
    out << "n 2\nm 0\nobjective 1\nP 1\n1 0 2.0\nq\n1\n2\nlb\n-inf\n0\nub\ninf\n1\n";
  }
  REQUIRE_FALSE(file::read_qp_file(path, f, error));  // below the diagonal
  CHECK(error.find(path + ":5:") == 0);
  {
    std::ofstream out(path);
    out << "n 2\nm 0\nobjective 1\nP 2\n0 0 2.0\n1 1 2.0\nq\n1\n2\nlb\n-inf\n0\nub\ninf\n1\n";
  }
  REQUIRE(file::read_qp_file(path, f, error));
  CHECK(f.lb[0] == -INFINITY);
  CHECK(f.ub[1] == 1.0);
  std::remove(path.c_str());
}
