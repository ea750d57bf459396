// The tuner works on designs: a library user tunes a controller built in C++ (a type registered
// here, a TuningSpec written in C++), with no YAML for the controller or the spec.
#include <gtest/gtest.h>

#include "armctl/control/pd_gravity.hpp"
#include "armctl/io/scenario.hpp"
#include "armctl/registry/registry.hpp"
#include "armctl/tuning/evaluate.hpp"
#include "armctl/tuning/optimizer.hpp"
#include "armctl/tuning/spec.hpp"
#include "scenario_fixture.hpp"

using namespace armctl;

namespace {

// PD + gravity with one gain for both joints; known only to this test.
registry::ControllerType shared_pd() {
  return {"test_shared_pd",
          "pd_gravity with one Kp for all joints",
          {registry::number("Kp", registry::Sign::positive, "N m/rad", "position gain"),
           registry::number("Kd", registry::Sign::positive, "N m s/rad", "damping gain")},
          [](const registry::ParameterSet& p, const registry::ControllerContext& c) {
            const int n = c.model->dof();
            control::PdGravityGains k;
            k.Kp = Vec::Constant(n, p.number("Kp"));
            k.Kd = Vec::Constant(n, p.number("Kd"));
            k.b = Vec::Constant(n, 200.0);
            return std::make_shared<control::PdGravity>(c.model, c.desired, std::move(k),
                                                        c.tau_max);
          }};
}

// The arm and trajectory of the paper (from its file), a 2 s run; the controller made in C++.
io::Scenario cpp_scenario() {
  io::Scenario sc = io::load_scenario(fixture::scenario_path("paper-zero-error.yaml"),
                                      {"simulation.duration=2", "simulation.log_dt=0.01"});
  registry::controllers().add(shared_pd());
  sc.controller_type = "test_shared_pd";
  sc.controller_parameters = registry::ParameterSet{};
  sc.controller_parameters.set("Kp", 100.0).set("Kd", 20.0);
  sc.controller = registry::build_controller(sc.controller_type, sc.controller_parameters,
                                             {sc.robot, sc.trajectory, sc.tau_max});
  return sc;
}

tuning::TuningSpec cpp_spec() {
  tuning::TuningSpec spec;
  tuning::FreeParam kp;
  kp.name = "Kp";
  kp.base = {100.0};
  kp.lo = {10.0};
  kp.hi = {3000.0};
  kp.log = {true};
  spec.free = {kp};
  spec.dim = 1;
  spec.envelope.points = {{1.0, 0.02}, {2.0, 0.02}};
  spec.envelope.joints = {0, 1};
  spec.secondary = tuning::Secondary::max_error;
  spec.optimizer.max_evals = 14;
  spec.optimizer.samples = 8;
  spec.optimizer.starts = 1;
  spec.optimizer.local_evals = 6;
  spec.optimizer.threads = 1;
  return spec;
}

}  // namespace

// Catches: a tuner that ignores the design (reruns the base controller) or needs the scenario's
// YAML to build a trial; and a trial that differs from the same controller built directly.
TEST(TuneDesign, ControllerBuiltInCppIsTunedWithoutYaml) {
  const io::Scenario sc = cpp_scenario();
  const tuning::TuningSpec spec = cpp_spec();
  const tuning::Evaluator ev(sc, spec);
  const auto at = [&](double u) { return ev.evaluate(tuning::design_at(spec, {u})).worst; };
  const auto soft = at(0.0), stiff = at(1.0);
  ASSERT_EQ(soft.status, "ok") << soft.message;
  EXPECT_GT(soft.max_error_ratio, stiff.max_error_ratio);  // Kp = 10 tracks worse than 3000

  const auto best = tuning::minimise(
      spec.dim, tuning::baseline_point(spec),
      [&](const std::vector<double>& u, long) {
        return ev.evaluate(tuning::design_at(spec, u)).worst.f;
      },
      spec.optimizer);
  const auto& b = best.trials[best.best];
  EXPECT_LE(b.f, best.trials[0].f);  // trial 0 is the C++ scenario's own Kp = 100
  EXPECT_LT(b.f, 1.0) << "no design met the envelope";

  // The best trial equals the controller built directly with its Kp.
  const tuning::Design d = tuning::design_at(spec, b.u);
  io::Scenario direct = sc;
  direct.controller_parameters.set("Kp", d.values[0].second[0]);
  direct.controller = registry::build_controller(
      direct.controller_type, direct.controller_parameters, {sc.robot, sc.trajectory, sc.tau_max});
  EXPECT_EQ(ev.evaluate_scenario(direct).worst.f, b.f);
}
