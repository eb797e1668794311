// dodge-golden: the golden run (golden_run.hpp) over a recording, its tables written to a
// directory: what scripts/update-golden commits as the expected outputs, and what the
// two-process determinism test runs twice.
//   dodge-golden --input DIR --out DIR [--goal x,y,z]
// The output directory is written as DIR.partial and renamed into place when complete (a
// previous DIR is replaced), so a failed run leaves no tables that look finished.
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "dodge/port/atomic_file.hpp"
#include "golden/golden_run.hpp"

namespace fs = std::filesystem;

namespace {

constexpr const char* kUsage = "usage: dodge-golden --input DIR --out DIR [--goal x,y,z]\n";

[[noreturn]] void usage_error(const std::string& message) {
  std::fprintf(stderr, "dodge-golden: %s\n%s", message.c_str(), kUsage);
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  std::string input, out, goal_text;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (i + 1 >= argc) usage_error(arg == "--input" || arg == "--out" || arg == "--goal"
                                       ? arg + " needs a value"
                                       : "unknown argument '" + arg + "'");
    if (arg == "--input") input = argv[++i];
    else if (arg == "--out") out = argv[++i];
    else if (arg == "--goal") goal_text = argv[++i];
    else usage_error("unknown argument '" + arg + "'");
  }
  if (input.empty() || out.empty()) usage_error("--input and --out are required");
  const std::string partial = out + ".partial";
  double gx = 0.0, gy = 0.0, gz = 0.0;
  if (!goal_text.empty()) {
    char tail;
    if (std::sscanf(goal_text.c_str(), "%lf,%lf,%lf%c", &gx, &gy, &gz, &tail) != 3 ||
        !std::isfinite(gx) || !std::isfinite(gy) || !std::isfinite(gz))
      usage_error("--goal: expected x,y,z in metres, got '" + goal_text + "'");
  }
  try {
    const dodge::golden::Recording rec = dodge::golden::load_recording(input);
    dodge::Goal goal = dodge::golden::default_goal(rec);
    if (!goal_text.empty()) goal.p_w = dodge::Vec3(gx, gy, gz);
    dodge::golden::GoldenRun run(rec, goal);
    run.run();
    const dodge::golden::GoldenTables tables = run.tables();
    fs::remove_all(partial);
    fs::create_directories(partial);
    for (std::size_t t = 0; t < tables.size(); ++t) {
      dodge::port::AtomicFile file((fs::path(partial) / dodge::golden::kTableNames[t]).string());
      file.stream() << tables[t];
      file.commit();
    }
    fs::remove_all(out);
    fs::rename(partial, out);
    std::printf("dodge-golden: %zu frames -> %s\n", rec.t_s.size(), out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::error_code ec;
    fs::remove_all(partial, ec);
    std::fprintf(stderr, "dodge-golden: %s\n", e.what());
    return 2;
  }
}
