// Simulate the paper's case study (scenarios/paper.yaml) and print its metrics.
//   simulate_paper [SCENARIO.yaml] [key.path=value ...]
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <armctl/app/run.hpp>
#include <armctl/error.hpp>
#include <armctl/io/scenario.hpp>
#include <armctl/version.hpp>

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : ARMCTL_EXAMPLE_SCENARIOS "/paper.yaml";
  const std::vector<std::string> overrides(argv + std::min(argc, 2), argv + argc);
  try {
    const armctl::io::Scenario sc = armctl::io::load_scenario(path, overrides);
    const armctl::app::RunResult run = armctl::app::run_scenario(sc);
    std::printf("armctl %s: %s, %zu rows, status %s\n", armctl::kVersion, sc.name.c_str(),
                run.log.rows(), armctl::simulation::to_string(run.log.status));
    for (std::size_t i = 0; i < run.metrics.joints.size(); ++i) {
      const auto& j = run.metrics.joints[i];
      std::printf(
          "joint %zu: max|e| after %.1f s = %.4g rad, rms = %.4g rad, peak tau = %.4g N m, "
          "saturated %.1f %%\n",
          i + 1, sc.metrics.settle_after, j.max_abs_e_after, j.rms_e_after, j.peak_tau,
          100.0 * j.saturated_fraction);
    }
    std::printf("within %.3g rad after %.1f s: %s\n", sc.metrics.settle_band,
                sc.metrics.settle_after, run.metrics.within_band_after ? "yes" : "no");
    return run.log.status == armctl::simulation::Status::ok ? 0 : armctl::kExitDiverged;
  } catch (const armctl::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return armctl::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
