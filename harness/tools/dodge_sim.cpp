// dodge-sim: closed-loop simulation of a scenario (harness/README.md).
//   dodge-sim --scenario FILE.yaml [--seed S] [--runs R] [--jobs J] [--out DIR]
//             [--save-frames] [--params FILE.yaml] [--no-report] [--known-workspace]
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <thread>

#include "cli_args.hpp"
#include "dodge/harness/batch.hpp"
#include "dodge/harness/summary.hpp"
#include "dodge/params/pipeline_params_yaml.hpp"
#include "dodge/world/scenario.hpp"

namespace fs = std::filesystem;
using namespace dodge;

namespace {

constexpr const char* kUsage =
    "usage: dodge-sim --scenario FILE.yaml [--seed S] [--runs R] [--jobs J] [--out DIR]\n"
    "                 [--save-frames] [--params FILE.yaml] [--no-report] [--known-workspace]\n"
    "  --known-workspace  give the planner the room's walls (default: only the floor clearance,\n"
    "                     the maximum altitude and the scenario's geofence, as on a real flight)\n";

// harness/report.py next to the sources this program was built from.
std::string report_script() { return std::string(DODGE_SOURCE_DIR) + "/harness/report.py"; }

// Debian's python3-matplotlib belongs to /usr/bin/python3; a python3 earlier on PATH (pyenv,
// a virtualenv) may not have it.
std::string python() { return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3"; }

}  // namespace

int main(int argc, char** argv) {
  try {
    const harness::CliArgs args(argc, argv,
                                {"--scenario", "--seed", "--runs", "--jobs", "--out", "--params"},
                                {"--save-frames", "--no-report", "--known-workspace", "--help"});
    if (args.has("--help")) {
      std::cout << kUsage;
      return 0;
    }
    if (!args.has("--scenario")) throw std::invalid_argument("--scenario is required");
    const world::Scenario scenario = world::load_scenario(args.text("--scenario"));
    PipelineParams base;
    if (args.has("--params")) base = params::read_pipeline_params(args.text("--params"));
    const bool known_workspace = args.has("--known-workspace");
    const PipelineParams params = harness::pipeline_params_for(
        scenario, base,
        known_workspace ? harness::WorkspaceKnowledge::KnownRoom : harness::WorkspaceKnowledge::FlightEnvelope);
    if (!ok(validate(params)))
      throw std::invalid_argument((args.has("--params") ? args.text("--params") : std::string("defaults")) +
                                  ": the pipeline parameters are invalid for scenario " + scenario.name);

    harness::BatchOptions batch;
    batch.first_seed = static_cast<std::uint64_t>(args.integer("--seed", 1));
    batch.runs = static_cast<int>(args.integer("--runs", 1));
    batch.jobs = static_cast<int>(args.integer("--jobs", 1));
    batch.save_frames = args.has("--save-frames");
    batch.out_dir = args.text("--out", "sim-out/" + scenario.name);
    if (batch.runs < 1) throw std::invalid_argument("--runs must be >= 1");
    if (batch.jobs < 1) throw std::invalid_argument("--jobs must be >= 1");
    fs::create_directories(batch.out_dir);
    // A stale summary must not pass for this batch's while it runs.
    fs::remove(fs::path(batch.out_dir) / "summary.json");
    fs::remove_all(fs::path(batch.out_dir) / "report");

    std::fprintf(stderr, "dodge-sim: %s, seeds %llu..%llu, %d jobs -> %s\n", scenario.name.c_str(),
                 static_cast<unsigned long long>(batch.first_seed),
                 static_cast<unsigned long long>(batch.first_seed + batch.runs - 1), batch.jobs,
                 batch.out_dir.c_str());
    const harness::BatchResult result = harness::run_batch(scenario, params, batch);
    harness::Summary summary = harness::summarise(scenario.name, result.runs);
    summary.known_workspace = known_workspace;
    summary.room_min_w = scenario.bounds_min;
    summary.room_max_w = scenario.bounds_max;
    summary.has_geofence = scenario.geofence.enabled;
    summary.geofence_min_w = scenario.geofence.min_w;
    summary.geofence_max_w = scenario.geofence.max_w;
    harness::Summary summary_with_rtf = summary;
    const double rtf = result.sim_s / std::max(result.run_wall_s, 1e-9);
    summary_with_rtf.real_time_factor = rtf;
    summary_with_rtf.mav_radius_m = scenario.mav.radius_m;
    harness::write_summary_json((fs::path(batch.out_dir) / "summary.json").string(), summary_with_rtf);
    std::cout << harness::format_summary_table(summary);
    std::printf("  %-32s%.2fx (%.1f s simulated in %.1f s of one core per run)\n", "real-time factor", rtf,
                result.sim_s, result.run_wall_s);
    // On a shared machine the wall figure counts the other processes' time too; CPU time not.
    std::printf("  %-32s%.2fx (%.1f s simulated in %.1f s of CPU time)\n", "real-time factor, CPU",
                result.sim_s / std::max(result.run_cpu_s, 1e-9), result.sim_s, result.run_cpu_s);
    std::printf("  %-32s%s\n", "summary", (fs::path(batch.out_dir) / "summary.json").c_str());

    if (!args.has("--no-report")) {
      const std::string cmd = python() + " '" + report_script() + "' '" + batch.out_dir + "'";
      if (std::system(cmd.c_str()) != 0) {
        std::fprintf(stderr, "dodge-sim: %s: the report failed (see above); the runs and "
                             "summary.json are complete\n", report_script().c_str());
        return 3;
      }
      std::printf("  %-32s%s\n", "report", (fs::path(batch.out_dir) / "report").c_str());
    }
    // The outcome of the runs is in the summary; the exit code says whether the tool worked.
    return 0;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "dodge-sim: %s\n%s", e.what(), kUsage);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dodge-sim: %s\n", e.what());
    return 2;
  }
}
