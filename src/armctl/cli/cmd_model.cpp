// armctl model FILE.urdf|SCENARIO.yaml [--base L] [--tip L] [--json OUT] [--q '[...]'
//   --qdot '[...]' --qddot '[...]'] [--gravity '[gx, gy, gz]']
// What a serial arm is before designing for it (docs/model.md). Exit 0, or 2 on bad input.
#include <iostream>

#include <nlohmann/json.hpp>

#include "armctl/app/model_report.hpp"
#include "armctl/cli/command.hpp"
#include "armctl/error.hpp"
#include "armctl/io/files.hpp"

namespace armctl::cli {
namespace {

struct ModelArgs {
  std::string file, base, tip, json, q, qdot, qddot, gravity;
};

// A JSON list of numbers, e.g. "[0.1, -0.2]".
Eigen::VectorXd numbers(const std::string& text, const std::string& option) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    throw InputError(option,
                     "expected a JSON list of numbers like [0.1, -0.2], got '" + text + "'");
  }
  if (!j.is_array()) throw InputError(option, "expected a JSON list of numbers like [0.1, -0.2]");
  Eigen::VectorXd v(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number())
      throw InputError(option, "entry " + std::to_string(i + 1) + " is not a number");
    v(static_cast<Eigen::Index>(i)) = j[i].get<double>();
  }
  return v;
}

Registration reg{
    "model", "Describe a serial arm from a URDF (or a scenario's urdf robot)", [](CLI::App& sub) {
      auto a = std::make_shared<ModelArgs>();
      sub.add_option("file", a->file, "URDF file, or a scenario (YAML) whose robot is of type urdf")
          ->required();
      sub.add_option("--base", a->base, "first (fixed) link of the chain (default: the root)");
      sub.add_option("--tip", a->tip, "last link of the chain (default: the single leaf)");
      sub.add_option("--json", a->json, "also write the report as JSON to FILE");
      sub.add_option("--q", a->q, "joint positions for M, G, tau, rad (JSON list)");
      sub.add_option("--qdot", a->qdot, "joint velocities, rad/s (JSON list; default zeros)");
      sub.add_option("--qddot", a->qddot,
                     "joint accelerations, rad/s^2 (JSON list; default zeros)");
      sub.add_option("--gravity", a->gravity,
                     "gravity in the base frame, m/s^2 (default [0, 0, -9.81])");
      set_examples(
          sub, {"armctl model models/panda.urdf                  # joints, base parameters, M(q)",
                "armctl model scenarios/panda-paper-tuned.yaml   # the arm a scenario names",
                "armctl model models/two_link_planar.urdf --q '[0.5,-0.3]' --json model.json"});
      return Action([a] {
        app::ModelRequest r;
        r.file = a->file;
        r.base = a->base;
        r.tip = a->tip;
        if (!a->q.empty()) r.q = numbers(a->q, "--q");
        if (!a->qdot.empty()) r.qdot = numbers(a->qdot, "--qdot");
        if (!a->qddot.empty()) r.qddot = numbers(a->qddot, "--qddot");
        if (!a->gravity.empty()) {
          const auto g = numbers(a->gravity, "--gravity");
          if (g.size() != 3) throw InputError("--gravity", "expected 3 numbers [gx, gy, gz]");
          r.gravity = Eigen::Vector3d(g(0), g(1), g(2));
        }
        const auto report = app::model_report(r);
        if (!a->json.empty())
          io::write_file_atomically(a->json,
                                    [&](std::ostream& out) { out << report.dump(2) << '\n'; });
        std::cout << app::format_model_report(report);
        return kExitOk;
      });
    }};

}  // namespace
}  // namespace armctl::cli
