// dodge-qp-bench DIR [--json FILE]: solves every .qp file in DIR with the QP solver's default
// settings, prints one row per problem and a "N passed, N failed" line. A problem passes when it
// is solved and its objective is within 1e-6 relative (1e-8 absolute near zero) of the file's
// reference. Exit status 1 when any fails or a file is bad (reported on one line; the others run).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "dodge/qp/qp_solver.hpp"
#include "qp_file.hpp"

namespace {

constexpr int kNMax = 1000;   // the largest Maros–Meszaros dense problem: n = 900
constexpr int kMMax = 1100;   // ... m = 1001
using Solver = dodge::qp::QpSolver<kNMax, kMMax>;
using Data = dodge::qp::QpData<kNMax, kMMax>;

struct Row {
  std::string name, status;
  int n = 0, m = 0, iterations = 0;
  double objective = 0.0, reference = 0.0, relative_error = 0.0, seconds = 0.0;
  double primal_residual = 0.0, dual_residual = 0.0;
  bool passed = false;
};

bool objective_matches(double f, double ref) {
  return std::abs(f - ref) <= std::fmax(1e-6 * std::abs(ref), 1e-8);
}

void write_json(const std::string& path, const std::vector<Row>& rows, int passed, int failed,
                double total) {
  std::ofstream out(path);
  out << "{\n  \"passed\": " << passed << ",\n  \"failed\": " << failed
      << ",\n  \"total_seconds\": " << total << ",\n  \"problems\": [\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "    {\"name\": \"%s\", \"n\": %d, \"m\": %d, \"status\": \"%s\", \"iterations\": %d, "
                  "\"objective\": %.17g, \"reference\": %.17g, \"relative_error\": %.3e, "
                  "\"primal_residual\": %.3e, \"dual_residual\": %.3e, \"seconds\": %.6f, \"passed\": %s}%s\n",
                  r.name.c_str(), r.n, r.m, r.status.c_str(), r.iterations, r.objective, r.reference,
                  r.relative_error, r.primal_residual, r.dual_residual, r.seconds,
                  r.passed ? "true" : "false", i + 1 < rows.size() ? "," : "");
    out << buf;
  }
  out << "  ]\n}\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir, json;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--json") == 0 && i + 1 < argc) json = argv[++i];
    else if (dir.empty() && argv[i][0] != '-') dir = argv[i];
    else {
      std::fprintf(stderr, "usage: dodge-qp-bench DIR [--json FILE]\n");
      return 2;
    }
  }
  if (dir.empty()) {
    std::fprintf(stderr, "usage: dodge-qp-bench DIR [--json FILE]\n");
    return 2;
  }
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
    if (entry.path().extension() == ".qp") files.push_back(entry.path().string());
  if (ec) {
    std::fprintf(stderr, "%s: %s\n", dir.c_str(), ec.message().c_str());
    return 2;
  }
  std::sort(files.begin(), files.end());

  auto data = std::make_unique<Data>();
  auto solver = std::make_unique<Solver>();
  std::vector<Row> rows;
  int passed = 0, failed = 0;
  double total = 0.0;
  std::printf("%-10s %5s %5s %-18s %6s %24s %10s %10s\n", "name", "n", "m", "status", "iter",
              "objective", "rel.error", "time[s]");
  for (const std::string& path : files) {
    dodge::qp::file::QpFile f;
    std::string error;
    if (!dodge::qp::file::read_qp_file(path, f, error)) {
      std::printf("error: %s\n", error.c_str());
      ++failed;
      continue;
    }
    Row r;
    r.name = f.name.empty() ? std::filesystem::path(path).stem().string() : f.name;
    r.n = f.n;
    r.m = f.m;
    r.reference = f.objective;
    if (!dodge::qp::file::to_qp_data(f, *data)) {
      std::printf("error: %s: n = %d, m = %d exceed this program's capacity %d x %d\n",
                  path.c_str(), f.n, f.m, kNMax, kMMax);
      ++failed;
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const dodge::qp::QpStatus status = solver->solve(*data);
    const auto t1 = std::chrono::steady_clock::now();
    r.seconds = std::chrono::duration<double>(t1 - t0).count();
    total += r.seconds;
    const dodge::qp::QpInfo& info = solver->info();
    r.status = dodge::qp::to_string(status);
    r.iterations = info.iterations;
    r.objective = info.objective + f.r;
    r.relative_error = std::abs(r.objective - f.objective) / std::fmax(std::abs(f.objective), 1e-300);
    r.primal_residual = info.primal_residual;
    r.dual_residual = info.dual_residual;
    r.passed = status == dodge::qp::QpStatus::Solved && objective_matches(r.objective, f.objective);
    (r.passed ? passed : failed) += 1;
    std::printf("%-10s %5d %5d %-18s %6d %24.15g %10.2e %10.4f%s\n", r.name.c_str(), r.n, r.m,
                r.status.c_str(), r.iterations, r.objective, r.relative_error, r.seconds,
                r.passed ? "" : "  FAILED");
    rows.push_back(r);
  }
  std::printf("total solve time %.3f s\n%d passed, %d failed\n", total, passed, failed);
  if (!json.empty()) write_json(json, rows, passed, failed, total);
  return failed == 0 ? 0 : 1;
}
