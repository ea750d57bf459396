// report.html: the reproduction report for a browser, self-contained (inline CSS, figures linked
// by relative paths, no network): a table of contents, the claims table with verdict colours,
// one section per scenario with its figures, each captioned with the paper's figure number.
#include <filesystem>

#include <fmt/format.h>

#include "armctl/app/reproduce.hpp"
#include "armctl/version.hpp"

namespace armctl::app {
namespace {

namespace fs = std::filesystem;

std::string esc(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string anchor(const std::string& name) {
  std::string a = "run-";
  for (char c : name) a += std::isalnum(static_cast<unsigned char>(c)) ? c : '-';
  return a;
}

constexpr const char* kStyle =
    R"(body{font-family:sans-serif;max-width:1250px;margin:1em auto;padding:0 1em;color:#222;background:#fff}
table{border-collapse:collapse;margin:1em 0;font-size:90%}td,th{border:1px solid #bbb;padding:4px 6px;vertical-align:top}
th{background:#eee}tr.holds td.verdict{background:#c8efc8}tr.does-not-hold td.verdict{background:#f6c4c4}
tr.not-evaluated td.verdict{background:#e4e4e4}td.verdict{font-weight:bold;white-space:nowrap}
figure{margin:1.5em 0}figure img{max-width:100%;border:1px solid #ddd}figcaption{font-size:90%;color:#444}
nav{background:#f6f6f6;padding:.5em 1em;border:1px solid #ddd}code{background:#f3f3f3}
)";

std::string verdict_class(Verdict v) {
  switch (v) {
    case Verdict::holds: return "holds";
    case Verdict::does_not_hold: return "does-not-hold";
    case Verdict::not_evaluated: return "not-evaluated";
  }
  return "";
}

std::string claims_table(const Reproduction& rep) {
  std::string s =
      "<h2 id=\"claims\">Claims</h2>\n<table>\n<tr><th>#</th><th>claim of the paper</th><th>judged "
      "on</th>"
      "<th>paper</th><th>measured</th><th>verdict</th><th>why / caveat</th><th>reproduce "
      "with</th></tr>\n";
  for (const auto& c : rep.claims)
    s += fmt::format(
        "<tr class=\"{}\" data-claim=\"{}\"><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
        "<td class=\"verdict\">{}{}</td><td>{}</td><td><code>{}</code></td></tr>\n",
        verdict_class(c.verdict), esc(c.id), esc(c.id), esc(c.claim), esc(c.scenario),
        esc(c.paper_value), esc(c.measured), to_string(c.verdict),
        c.quick && c.verdict != Verdict::not_evaluated ? " (quick)" : "", esc(c.why),
        esc(c.command));
  return s +
         "</table>\n<p>Verdict colours: green holds, red does not hold, grey not evaluated.</p>\n";
}

std::string figure_html(const Figure& f, const std::string& out_dir) {
  const std::string img = fs::relative(f.image, out_dir).generic_string();
  const std::string gp = fs::relative(f.script, out_dir).generic_string();
  const std::string ref = f.paper_ref.empty() ? "no figure of the paper" : "paper " + f.paper_ref;
  const bool pdf = img.size() > 4 && img.substr(img.size() - 4) == ".pdf";
  return fmt::format(
      "<figure id=\"{}\">{}\n<figcaption><b>{}</b> ({}): {}. Script: <a "
      "href=\"{}\">{}</a></figcaption></figure>\n",
      esc(fs::path(img).parent_path().filename().string() + "-" + f.id),
      pdf ? fmt::format("<a href=\"{}\">{}</a>", esc(img), esc(img))
          : fmt::format("<img src=\"{}\" alt=\"{}\" loading=\"lazy\">", esc(img), esc(f.id)),
      esc(f.id), esc(ref), esc(f.caption), esc(gp), esc(gp));
}

std::string run_section(const ReproRun& r, const std::string& out_dir) {
  const auto& m = r.result.metrics;
  std::string s = fmt::format(
      "<h2 id=\"{}\">{}</h2>\n<p>{} ({}, <code>{}</code>); status {}.</p>\n",
      anchor(fs::path(r.run_dir).filename().string()), esc(r.scenario->name), esc(r.spec.what),
      esc(r.spec.role), esc(shown_path(r.path)), simulation::to_string(r.result.log.status));
  s += "<table><tr><th>joint</th><th>max |e| after settle_after [rad]</th><th>peak |tau| [N m]</th>"
       "<th>peak |tau_cmd| [N m]</th><th>saturated (fraction of time)</th></tr>\n";
  for (std::size_t i = 0; i < m.joints.size(); ++i)
    s += fmt::format(
        "<tr><td>{}</td><td>{:.3g}</td><td>{:.4g}</td><td>{:.4g}</td><td>{:.3f}</td></tr>\n", i + 1,
        m.joints[i].max_abs_e_after, m.joints[i].peak_tau, m.joints[i].peak_tau_cmd,
        m.joints[i].saturated_fraction);
  s += "</table>\n";
  for (const auto& f : r.figures) s += figure_html(f, out_dir);
  return s;
}

}  // namespace

std::string report_html(const Reproduction& rep) {
  const auto& o = rep.options;
  std::string toc = "<nav><b>Contents</b><ul><li><a href=\"#claims\">Claims</a></li>\n";
  std::string body;
  for (const auto& r : rep.runs) {
    if (!r.ran()) continue;
    toc += fmt::format("<li><a href=\"#{}\">{}</a></li>\n",
                       anchor(fs::path(r.run_dir).filename().string()), esc(r.scenario->name));
    body += run_section(r, o.out_dir);
  }
  const auto compared = [&](const std::string& id, const std::string& title,
                            const std::vector<Figure>& figs) {
    if (figs.empty()) return;
    toc += fmt::format("<li><a href=\"#{}\">{}</a></li>\n", id, esc(title));
    body += fmt::format("<h2 id=\"{}\">{}</h2>\n", id, esc(title));
    for (const auto& f : figs) body += figure_html(f, o.out_dir);
  };
  compared("compare", "The proposed controller against the comparisons", rep.compare_figures);
  compared("compare-all", "All proposed and comparison runs of the 2-link arm",
           rep.compare_all_figures);
  for (const auto& a : rep.arm_compare_figures)
    compared(anchor("compare-" + a.arm), a.arm + ": the four controllers compared", a.figures);
  toc += "</ul></nav>\n";
  std::string skipped;
  for (const auto& r : rep.runs)
    if (!r.ran())
      skipped += "<li><code>" + esc(r.spec.file) + "</code>: " + esc(r.skipped) + "</li>\n";
  return fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<title>Reproduction report: adaptive output-feedback tracking with bounded torque</title>\n"
      "<style>\n{}</style>\n</head>\n<body>\n"
      "<h1>Reproduction report: adaptive output-feedback tracking with bounded torque</h1>\n"
      "<p>Made by <code>armctl reproduce{}{}</code> (armctl {}, revision {}) from the scenarios in "
      "<code>{}</code>. "
      "The same content as report.md.{}</p>\n{}{}{}{}</body>\n</html>\n",
      kStyle, o.quick ? " --quick" : "", o.arms ? " --arms" : "", kVersion, kGitRevision,
      esc(shown_path(o.scenarios_dir)),
      o.quick ? " <b>Quick mode</b>: shortened runs; verdicts marked (quick)." : "", toc,
      claims_table(rep), skipped.empty() ? "" : "<h2>Not run</h2><ul>" + skipped + "</ul>\n", body);
}

}  // namespace armctl::app
