// armctl._core: the compiled part of the Python package `armctl` (python/armctl/__init__.py).
// Long computations release the GIL; run(), check() and tune() poll for Ctrl-C while they run.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include "armctl/app/check.hpp"
#include "armctl/app/run.hpp"
#include "armctl/app/tune.hpp"
#include "armctl/error.hpp"
#include "armctl/io/scenario.hpp"
#include "armctl/rt/controller.hpp"
#include "armctl/version.hpp"

namespace py = pybind11;
using namespace armctl;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

py::object to_python(const io::Json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

// Columns [first, first + width) of the log as an (rows, width) array.
py::array_t<double> block(const simulation::Log& log, int first, int width) {
  py::array_t<double> out({static_cast<py::ssize_t>(log.rows()), static_cast<py::ssize_t>(width)});
  auto a = out.mutable_unchecked<2>();
  for (std::size_t r = 0; r < log.rows(); ++r)
    for (int c = 0; c < width; ++c) a(r, c) = log.at(r, first + c);
  return out;
}

py::dict result_fields(const io::Scenario& sc, const io::RunResult& run) {
  const auto& log = run.log;
  const int n = log.dof();
  py::dict d;
  py::array_t<double> t(static_cast<py::ssize_t>(log.rows()));
  for (std::size_t r = 0; r < log.rows(); ++r) t.mutable_at(r) = log.t(r);
  d["t"] = t;
  d["q"] = block(log, log.col_q(0), n);
  d["qd"] = block(log, log.col_qd(0), n);
  d["e"] = block(log, log.col_e(0), n);
  d["tau"] = block(log, log.col_tau(0), n);
  d["tau_cmd"] = block(log, log.col_tau_cmd(0), n);
  py::dict signals;
  for (const auto& c : log.channels())
    signals[c.name.c_str()] = block(log, log.col_channel(c.name), c.size);
  d["signals"] = signals;
  d["qdot"] = block(log, log.col_qdot(0), n);  // simulate() always logs the velocity blocks
  d["qd_dot"] = block(log, log.col_qd_dot(0), n);
  d["columns"] = log.columns();
  d["metrics"] = to_python(analysis::to_json(run.metrics, sc.robot->param_names()));
  d["status"] = simulation::to_string(log.status);
  d["message"] = log.message;
  d["wall_s"] = run.stats.wall_s;
  return d;
}

Vec to_vec(const Array& a, int n, const char* what) {
  if (a.ndim() != 1 || a.shape(0) != n)
    throw py::value_error(std::string(what) + ": expected " + std::to_string(n) + " values");
  Vec v(n);
  for (int i = 0; i < n; ++i) v(i) = a.at(i);
  return v;
}

py::array_t<double> to_array(const double* p, std::size_t n) {
  py::array_t<double> out(static_cast<py::ssize_t>(n));
  std::copy(p, p + n, out.mutable_data());
  return out;
}

// Runs `work` on a worker thread without the GIL; Ctrl-C (PyErr_CheckSignals every 50 ms in the
// calling thread, the GIL taken only for that) sets `stop`, the work ends cleanly (run and check
// throw armctl::Interrupted at their next poll, tune writes its best so far), then
// KeyboardInterrupt is raised and whatever the work returned or threw is dropped.
template <typename Work>
void run_interruptible(std::atomic<bool>& stop, Work work) {
  std::exception_ptr error;
  std::mutex m;
  std::condition_variable cv;
  bool done = false, interrupted = false;
  std::thread worker([&] {
    try {
      work();
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(m);
    done = true;
    cv.notify_one();
  });
  {
    py::gil_scoped_release release;
    std::unique_lock<std::mutex> lock(m);
    while (!cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) {
      if (interrupted) continue;
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {
        PyErr_Clear();
        interrupted = true;
        stop = true;
      }
    }
  }
  worker.join();
  if (interrupted) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  if (error) std::rethrow_exception(error);
}

py::dict tune(const std::string& path, const std::vector<std::string>& overrides,
              std::optional<double> budget_s, std::optional<long> evals, std::optional<long> seed,
              std::optional<int> robust, std::optional<std::string> out, int threads, bool resume) {
  // The command line's own workflow (app::tune_file), so Python and CLI agree by construction.
  app::TuneRequest request;
  request.scenario = path;
  request.overrides = overrides;
  if (out) request.out_dir = *out;
  if (budget_s) request.budget_s = *budget_s;
  if (evals) request.evals = *evals;
  if (seed) request.seed = *seed;
  if (robust) request.robust = *robust;
  request.threads = threads;
  request.resume = resume;
  std::atomic<bool> stop{false};
  request.interrupt = &stop;
  app::TuneFileOutcome r;
  run_interruptible(stop, [&] { r = app::tune_file(request); });
  py::dict d;
  d["feasible"] = r.outcome.feasible;
  d["verdict"] = r.outcome.verdict;
  d["summary"] = r.outcome.summary;
  d["evaluations"] = r.outcome.evaluations;
  d["wall_s"] = r.outcome.wall_s;
  d["stop"] = tuning::to_string(r.outcome.stop);
  d["out"] = r.out_dir;
  d["json"] = to_python(r.outcome.json);
  return d;
}

void bind_controller(py::module_& m) {
  py::class_<rt::Controller>(m, "Controller", R"doc(
The real-time controller of a scenario, for a user's own loop (docs/embedding.md).

Controller(scenario, streamed=False, nominal_period=0.0, compute_signals=True)

  scenario        an armctl Scenario (load_scenario): arm, gains, torque limits, trajectory
  streamed        True: the reference is passed to every step() (desired=(qd, qd', qd'', qd'''))
  nominal_period  expected period in s; a longer measured one sets the late_period flag
  compute_signals keep theta_hat / vartheta up to date at every step

Call reset(t0, q0) once, then step(t, q) every sample; step never raises: it returns the torque
and sets .status (bit flags, see STATUS_* constants).)doc")
      .def(py::init([](const io::Scenario& sc, bool streamed, double nominal_period, bool signals) {
             rt::Options o;
             o.nominal_period = nominal_period;
             o.compute_signals = signals;
             return rt::Controller::from_scenario(
                 sc, o, streamed ? rt::Reference::streamed : rt::Reference::scenario);
           }),
           py::arg("scenario"), py::arg("streamed") = false, py::arg("nominal_period") = 0.0,
           py::arg("compute_signals") = true)
      .def(
          "reset",
          [](rt::Controller& c, double t0, const Array& q0) {
            return c.reset(t0, to_vec(q0, c.dof(), "q0")).flags;
          },
          py::arg("t0"), py::arg("q0"),
          "Start at time t0 (s) from the measured positions q0 (rad). Returns the status flags (0: "
          "ok).")
      .def(
          "step",
          [](rt::Controller& c, double t, const Array& q, std::optional<py::tuple> desired) {
            Vec tau(c.dof());
            const Vec qv = to_vec(q, c.dof(), "q");
            if (!desired) {
              c.step(t, qv, tau);
            } else {
              if (desired->size() != 4)
                throw py::value_error("desired: expected (qd, qd', qd'', qd''')");
              trajectory::Desired d;
              d.q = to_vec((*desired)[0].cast<Array>(), c.dof(), "desired[0]");
              d.qdot = to_vec((*desired)[1].cast<Array>(), c.dof(), "desired[1]");
              d.qddot = to_vec((*desired)[2].cast<Array>(), c.dof(), "desired[2]");
              d.qdddot = to_vec((*desired)[3].cast<Array>(), c.dof(), "desired[3]");
              c.step(t, qv, d, tau);
            }
            return to_array(tau.data(), tau.size());
          },
          py::arg("t"), py::arg("q"), py::arg("desired") = py::none(),
          "One sample at time t (s, increasing) with measured positions q (rad); returns the "
          "applied\n"
          "torque (N m). Never raises: a rejected sample holds the previous torque and sets "
          ".status.")
      .def_property_readonly("dof", &rt::Controller::dof, "Number of joints.")
      .def_property_readonly(
          "status", [](const rt::Controller& c) { return c.status().flags; },
          "Status flags of the last reset/step (0: ok; STATUS_* bits).")
      .def_property_readonly(
          "held", [](const rt::Controller& c) { return c.status().held(); },
          "True if the last step was rejected and the previous torque held.")
      .def_property_readonly(
          "saturated_joints",
          [](const rt::Controller& c) {
            std::vector<bool> s(c.dof());
            for (int i = 0; i < c.dof(); ++i) s[i] = c.status().joint_saturated(i);
            return s;
          },
          "Per joint: was the command saturated at the last step.")
      .def_property_readonly(
          "tau_cmd", [](const rt::Controller& c) { return to_array(c.tau_cmd().data(), c.dof()); },
          "Commanded torque before saturation at the last accepted step (N m).")
      .def_property_readonly(
          "theta_hat",
          [](const rt::Controller& c) {
            auto s = c.theta_hat();
            return to_array(s.data(), s.size());
          },
          "Parameter estimate theta_hat (13) at the last accepted step.")
      .def_property_readonly(
          "vartheta",
          [](const rt::Controller& c) {
            auto s = c.vartheta();
            return to_array(s.data(), s.size());
          },
          "Filter output vartheta (12) at the last accepted step.")
      .def_property_readonly(
          "signals",
          [](const rt::Controller& c) { return to_array(c.signals().data(), c.signals().size()); },
          "All logged signals at the last accepted step (layout: channels).")
      .def_property_readonly(
          "channels",
          [](const rt::Controller& c) {
            std::vector<std::pair<std::string, int>> out;
            for (const auto& ch : c.channels()) out.emplace_back(ch.name, ch.size);
            return out;
          },
          "(name, size) of each signal block.")
      .def_property_readonly(
          "admissible",
          [](const rt::Controller& c) -> std::optional<bool> {
            if (!c.admissibility()) return std::nullopt;
            return c.admissibility()->all_pass();
          },
          "Whether the gains meet every admissibility condition (16)-(19); None if not evaluated.");
  m.attr("STATUS_SATURATED") = static_cast<unsigned>(rt::kSaturated);
  m.attr("STATUS_HELD_NONFINITE_INPUT") = static_cast<unsigned>(rt::kHeldNonFiniteInput);
  m.attr("STATUS_HELD_NONFINITE_OUTPUT") = static_cast<unsigned>(rt::kHeldNonFiniteOutput);
  m.attr("STATUS_HELD_TIME") = static_cast<unsigned>(rt::kHeldTimeNotIncreasing);
  m.attr("STATUS_HELD_NOT_RESET") = static_cast<unsigned>(rt::kHeldNotReset);
  m.attr("STATUS_HELD_ARGUMENT") = static_cast<unsigned>(rt::kHeldBadArgument);
  m.attr("STATUS_LATE_PERIOD") = static_cast<unsigned>(rt::kLatePeriod);
}

void bind_scenario(py::module_& m) {
  py::class_<io::Scenario, std::shared_ptr<io::Scenario>>(
      m, "Scenario", py::dynamic_attr(),
      "A validated scenario: robot, trajectory, controller, limits, initial state, simulation.")
      .def_readonly("name", &io::Scenario::name, "The scenario's name.")
      .def_readonly("file", &io::Scenario::file, "The file it was read from.")
      .def_property_readonly(
          "dof", [](const io::Scenario& s) { return s.robot->dof(); }, "Number of joints.")
      .def_property_readonly(
          "controller_type", [](const io::Scenario& s) { return s.controller->type(); },
          "The controller's type, e.g. bounded_adaptive_ofb.")
      .def_property_readonly(
          "resolved", [](const io::Scenario& s) { return to_python(s.resolved); },
          "Every key with the value used (defaults filled in, angles in rad), as a dict.")
      .def("__repr__", [](const io::Scenario& s) {
        return "<armctl.Scenario '" + s.name + "' from " + s.file + ">";
      });
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "armctl: compiled core of the Python bindings";
  m.attr("__version__") = kVersion;
  auto& input_error = py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  input_error.attr("__doc__") =
      "Bad user input (a scenario file, an override): the message names the file and the key "
      "path,\n"
      "e.g. 'scenarios/paper.yaml: controller.Kp: expected 2 entries, got 3 (one per joint)'. A "
      "ValueError.";
  auto& numerical =
      py::register_exception<NumericalFailure>(m, "NumericalFailure", PyExc_RuntimeError);
  numerical.attr("__doc__") =
      "A numerical failure (NaN, divergence, integrator giving up). A RuntimeError.";
  bind_scenario(m);
  bind_controller(m);
  m.def(
      "load_scenario",
      [](const std::string& path, const std::vector<std::string>& overrides) {
        return std::make_shared<io::Scenario>(io::load_scenario(path, overrides));
      },
      py::arg("path"), py::arg("overrides") = std::vector<std::string>{},
      "Read and validate a scenario (see armctl.load_scenario).");
  m.def(
      "_run",
      [](const io::Scenario& sc) {
        io::RunResult run;
        std::atomic<bool> stop{false};
        run_interruptible(stop, [&] { run = app::run_scenario(sc, &stop); });
        return result_fields(sc, run);
      },
      py::arg("scenario"));
  m.def(
      "_check",
      [](const io::Scenario& sc) {
        analysis::AdmissibilityReport r;
        std::atomic<bool> stop{false};
        analysis::AdmissibilityOptions options;
        options.constants.stop = options.trajectory.stop = &stop;
        run_interruptible(stop, [&] { r = app::check_scenario(sc, options); });
        py::dict d = to_python(analysis::to_json(r));
        d["all_pass"] = r.all_pass();
        d["table"] = analysis::format_report(r);
        return d;
      },
      py::arg("scenario"));
  m.def("_tune", &tune, py::arg("path"), py::arg("overrides"), py::arg("budget_s") = py::none(),
        py::arg("evals") = py::none(), py::arg("seed") = py::none(), py::arg("robust") = py::none(),
        py::arg("out") = py::none(), py::arg("threads") = 0, py::arg("resume") = false);
}
