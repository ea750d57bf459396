#include "armctl/io/run_dir.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "armctl/error.hpp"
#include "armctl/io/files.hpp"
#include "armctl/io/limits.hpp"
#include "armctl/io/log_csv.hpp"
#include "armctl/version.hpp"

namespace armctl::io {

namespace fs = std::filesystem;

Json summary_json(const Scenario& sc, const RunResult& run) {
  Json j = Json::object();
  j["status"] = simulation::to_string(run.log.status);
  if (run.log.status != simulation::Status::ok) {
    j["message"] = run.log.message;
    j["t_failure"] = run.log.t_failure;
  }
  j["metrics"] =
      run.stats.rows ? analysis::to_json(run.metrics, sc.robot->param_names()) : Json(nullptr);
  // theta_true: what the run's theta_hat is measured against (metrics.param_error), the plant's
  // parameters at the end of the run (after a payload attached) when it knows them; theta_model:
  // the robot section's, the controller's nominal model, beside it when a plant section is given.
  const auto& model_theta = sc.robot->theta();
  const auto plant_theta = sc.plant ? sc.plant->final_theta() : std::nullopt;
  const ParamVec& th = plant_theta ? *plant_theta : model_theta;
  j["theta_true"] = std::vector<double>(th.data(), th.data() + th.size());
  if (sc.plant)
    j["theta_model"] =
        std::vector<double>(model_theta.data(), model_theta.data() + model_theta.size());
  j["settle_after"] = sc.metrics.settle_after;
  j["settle_band"] = sc.metrics.settle_band;
  if (const auto vs = sc.controller->velocity_surrogate())
    j["velocity_surrogate"] = {
        {"channel", vs->channel},
        {"scale", std::vector<double>(vs->scale.data(), vs->scale.data() + vs->scale.size())},
        {"meaning", vs->meaning}};
  j["stats"] = {{"wall_s", run.stats.wall_s},
                {"rhs_evals", run.stats.rhs_evals},
                {"steps", run.stats.steps},
                {"rows", run.stats.rows}};
  j["scenario"] = sc.resolved;
  j["scenario_file"] = sc.file;
  j["version"] = kVersion;
  j["git_revision"] = kGitRevision;
  return j;
}

namespace {
constexpr const char* kCsv = "log.csv";
constexpr const char* kNpy = "log.npy";
constexpr const char* kColumns = "log.columns.json";
}  // namespace

RunLogFiles::RunLogFiles(const std::string& dir, LogFormat format) : dir_(dir) {
  if (format != LogFormat::npy) csv_ = std::make_unique<LogCsvWriter>(dir + "/" + kCsv);
  if (format != LogFormat::csv) npy_ = std::make_unique<LogNpyWriter>(dir + "/" + kNpy);
}

void RunLogFiles::begin(const simulation::LogLayout& layout, std::size_t expected_rows) {
  if (csv_) csv_->begin(layout, expected_rows);
  if (npy_) npy_->begin(layout, expected_rows);
}

void RunLogFiles::row(const double* values) {
  if (csv_) csv_->row(values);
  if (npy_) npy_->row(values);
}

void RunLogFiles::end(const simulation::LogEnd& how) {
  if (csv_) csv_->end(how);
  if (npy_) npy_->end(how);
}

std::vector<FileDigest> RunLogFiles::commit() {
  std::vector<FileDigest> d;
  if (csv_) csv_->commit(), d.push_back(csv_->digest(kCsv));
  if (npy_) {
    npy_->commit(), d.push_back(npy_->digest(kNpy));
    write_log_columns(dir_ + "/" + kColumns, npy_->columns());  // hashed by write_manifest
  }
  return d;
}

std::vector<std::string> RunLogFiles::files(LogFormat format) {
  std::vector<std::string> f;
  if (format != LogFormat::npy) f.push_back(kCsv);
  if (format != LogFormat::csv) f.insert(f.end(), {kNpy, kColumns});
  return f;
}

void write_run_dir(const std::string& dir, const Scenario& sc, const RunResult& run) {
  ensure_directory(dir);
  RunLogFiles logs(dir, sc.log_format);
  logs.begin(run.log.layout(), run.log.rows());
  for (std::size_t r = 0; r < run.log.rows(); ++r) logs.row(run.log.row_data(r));
  finish_run_dir(dir, sc, run, logs);
}

void finish_run_dir(const std::string& dir, const Scenario& sc, const RunResult& run,
                    RunLogFiles& logs) {
  begin_outputs(dir);  // before the first output changes
  const std::vector<FileDigest> digests = logs.commit();
  // A log of the other format from an earlier run would be read in place of this one's.
  const std::vector<std::string> mine = RunLogFiles::files(sc.log_format);
  for (const char* f : {kCsv, kNpy, kColumns}) {
    std::error_code ec;
    if (std::find(mine.begin(), mine.end(), f) == mine.end()) fs::remove(fs::path(dir) / f, ec);
  }
  const Json s = summary_json(sc, run);
  write_file_atomically(dir + "/summary.json",
                        [&](std::ostream& out) { out << s.dump(2) << '\n'; });
  std::vector<std::string> files = mine;
  files.push_back("summary.json");
  write_manifest(dir, files, digests);
}

namespace {

std::vector<double> numbers(const Json& j, const std::string& where) {
  if (!j.is_array()) throw InputError(where, "expected a list of numbers");
  std::vector<double> v;
  for (const auto& x : j) {
    if (!x.is_number()) throw InputError(where, "expected a list of numbers");
    v.push_back(x.get<double>());
  }
  return v;
}

std::optional<double> optional_number(const Json& s, const char* key) {
  if (s.contains(key) && s[key].is_number()) return s[key].get<double>();
  return std::nullopt;
}

// The label, bounds, true parameters and settling window that summary.json gives.
void read_summary(const Json& s, const std::string& sp, RunData& r) {
  const int n = r.log.dof();
  if (s.contains("scenario") && s["scenario"].is_object()) {
    const auto& sc = s["scenario"];
    if (sc.contains("name") && sc["name"].is_string()) r.label = sc["name"].get<std::string>();
    if (sc.contains("limits") && sc["limits"].contains("tau_max")) {
      r.tau_max = numbers(sc["limits"]["tau_max"], sp + ": scenario.limits.tau_max");
      if (static_cast<int>(r.tau_max.size()) != n)
        throw InputError(
            sp + ": scenario.limits.tau_max",
            fmt::format("has {} entries but log.csv has {} joints", r.tau_max.size(), n));
    }
  }
  if (s.contains("theta_true")) r.theta_true = numbers(s["theta_true"], sp + ": theta_true");
  if (s.contains("metrics") && s["metrics"].is_object() && s["metrics"].contains("theta_names"))
    for (const auto& x : s["metrics"]["theta_names"])
      if (x.is_string()) r.theta_names.push_back(x.get<std::string>());
  if (s.contains("velocity_surrogate") && s["velocity_surrogate"].is_object()) {
    const auto& v = s["velocity_surrogate"];
    const std::string where = sp + ": velocity_surrogate";
    const auto scale = numbers(v.value("scale", Json::array()), where + ".scale");
    if (static_cast<int>(scale.size()) == n && v.value("channel", "") != "" &&
        r.log.col_channel(v["channel"].get<std::string>()) >= 0)
      r.velocity_surrogate = control::VelocitySurrogate{v["channel"].get<std::string>(),
                                                        Eigen::Map<const Vec>(scale.data(), n),
                                                        v.value("meaning", "")};
  }
  r.settle_band = optional_number(s, "settle_band");
  r.settle_after = optional_number(s, "settle_after");
}

}  // namespace

RunData load_run_dir(const std::string& dir) {
  RunData r;
  r.dir = dir;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "no such run directory");
  const fs::path csv = fs::path(dir) / kCsv, npy = fs::path(dir) / kNpy;
  const bool has_csv = fs::exists(csv, ec), has_npy = fs::exists(npy, ec);
  if (!has_csv && !has_npy)
    throw InputError(csv.string(),
                     "missing: a run directory holds log.csv or log.npy (written "
                     "by `armctl run`)");
  const LogFormat format = has_csv ? (has_npy ? LogFormat::both : LogFormat::csv) : LogFormat::npy;
  std::vector<std::string> files = RunLogFiles::files(format);
  files.push_back("summary.json");
  verify_manifest(dir, files, "armctl run");
  r.log_is_csv = has_csv;
  r.log_path = (has_csv ? csv : npy).string();
  // log.npy when there: the same doubles as log.csv, without parsing decimals
  r.log = has_npy ? read_log_npy(npy.string(), (fs::path(dir) / kColumns).string())
                  : read_log_csv(r.log_path);
  r.label = fs::path(dir).lexically_normal().filename().string();
  if (r.label.empty() || r.label == ".")
    r.label = fs::absolute(dir).lexically_normal().parent_path().filename().string();

  const std::string sp = (fs::path(dir) / "summary.json").string();
  if (!fs::exists(sp, ec)) return r;
  if (!fs::is_regular_file(sp, ec)) throw InputError(sp, "not a regular file");
  std::ifstream in(sp);
  if (!in) throw InputError(sp, "cannot open");
  if (fs::file_size(sp, ec) > limit_value(kMaxInputBytes))
    throw InputError(sp, limit_message(kMaxInputBytes, static_cast<double>(fs::file_size(sp, ec))));
  Json s;
  try {
    s = Json::parse(in);
  } catch (const std::exception& e) {
    throw InputError(sp, std::string("not valid JSON: ") + e.what());
  }
  if (!s.is_object()) throw InputError(sp, "expected a JSON object (as armctl run writes it)");
  r.has_summary = true;
  read_summary(s, sp, r);
  return r;
}

}  // namespace armctl::io
