// The real-time controller in a hand-written 1 kHz loop: the scenario's arm is the "robot"
// (integrated here by one RK4 step over each measured period), the loop wakes on absolute
// deadlines of a monotonic clock, and time is what the clock measured, jitter included.
//   rt_loop [SCENARIO.yaml] [seconds]
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include <armctl/error.hpp>
#include <armctl/io/scenario.hpp>
#include <armctl/rt/controller.hpp>

namespace {

using armctl::Vec;

double now_s() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void sleep_until(double t) {
  timespec ts;
  ts.tv_sec = static_cast<time_t>(t);
  ts.tv_nsec = static_cast<long>((t - static_cast<double>(ts.tv_sec)) * 1e9);
  clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
}

// The plant: one classical RK4 step of q'' = forward_dynamics(q, q', tau) over h.
void plant_step(const armctl::model::Manipulator& arm, Vec& q, Vec& qdot, const Vec& tau,
                double h) {
  auto acc = [&](const Vec& x, const Vec& v) { return arm.forward_dynamics(x, v, tau); };
  const Vec k1v = acc(q, qdot), k1x = qdot;
  const Vec k2v = acc(q + 0.5 * h * k1x, qdot + 0.5 * h * k1v), k2x = qdot + 0.5 * h * k1v;
  const Vec k3v = acc(q + 0.5 * h * k2x, qdot + 0.5 * h * k2v), k3x = qdot + 0.5 * h * k2v;
  const Vec k4v = acc(q + h * k3x, qdot + h * k3v), k4x = qdot + h * k3v;
  q += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
  qdot += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path =
      argc > 1 ? argv[1] : ARMCTL_EXAMPLE_SCENARIOS "/paper-tuned-sampled.yaml";
  const double seconds = argc > 2 ? std::atof(argv[2]) : 8.0;
  const double period = 1e-3;
  try {
    // set-up: may allocate, throws
    const armctl::io::Scenario sc = armctl::io::load_scenario(path);
    armctl::rt::Options options;
    options.nominal_period = period;
    auto controller = armctl::rt::Controller::from_scenario(sc, options);
    if (controller.admissibility() && !controller.admissibility()->all_pass())
      std::printf("note: the gains fail an admissibility condition (armctl check %s)\n",
                  path.c_str());

    Vec q = sc.initial.q, qdot = sc.initial.qdot, tau(controller.dof());
    std::vector<double> step_us;
    step_us.reserve(static_cast<std::size_t>(seconds / period) + 8);
    long late = 0, saturated = 0, held = 0;
    double max_e_last_s = 0;
    const double start = now_s();
    double t_prev = 0;
    controller.reset(0.0, q);  // on_activate
    for (long k = 0;; ++k) {
      const double t = now_s() - start;  // the measured time of this sample
      if (t > seconds) break;
      if (k > 0) plant_step(*sc.robot, q, qdot, tau, t - t_prev);  // the robot moved meanwhile
      const auto t0 = std::chrono::steady_clock::now();
      const armctl::rt::Status s = controller.step(t, q, tau);  // update(): noexcept, no allocation
      step_us.push_back(
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      late += (s.flags & armctl::rt::kLatePeriod) != 0;
      saturated += (s.flags & armctl::rt::kSaturated) != 0;
      held += s.held();
      if (t > seconds - 1.0)
        max_e_last_s = std::max(max_e_last_s, (sc.trajectory->at(t).q - q).cwiseAbs().maxCoeff());
      t_prev = t;
      sleep_until(start + static_cast<double>(k + 1) * period);
    }
    std::sort(step_us.begin(), step_us.end());
    std::printf(
        "%zu samples in %.2f s: step median %.2f us, max %.2f us; late periods %ld, "
        "saturated %ld, held %ld\n",
        step_us.size(), seconds, step_us[step_us.size() / 2], step_us.back(), late, saturated,
        held);
    std::printf("max |e| over the last second (%.0f s to %.0f s): %.3g rad; theta_hat(T) =",
                seconds - 1, seconds, max_e_last_s);
    for (double v : controller.theta_hat()) std::printf(" %.4g", v);
    std::printf("\n");
    return held == 0 && std::isfinite(max_e_last_s) ? 0 : 1;
  } catch (const armctl::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return armctl::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
