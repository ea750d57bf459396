// armctl reproduce --quick: a report whose claims table has one row per claim, each with a verdict.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>


#include "../test_support.hpp"
#include "armctl/error.hpp"
#include "armctl/io/reproduce.hpp"

namespace fs = std::filesystem;
using namespace armctl;
using armctl::test::shell;
using armctl::test::slurp;

namespace {

// Cells of a markdown table row, honouring \| escapes.
std::vector<std::string> cells(const std::string& row) {
  std::vector<std::string> out;
  std::string cur;
  for (std::size_t i = 1; i < row.size(); ++i) {
    if (row[i] == '\\' && i + 1 < row.size() && row[i + 1] == '|') {
      cur += '|';
      ++i;
    } else if (row[i] == '|') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += row[i];
    }
  }
  return out;
}

// The rows of the "## Claims" table.
std::vector<std::vector<std::string>> claim_rows(const std::string& report) {
  std::vector<std::vector<std::string>> rows;
  const auto start = report.find("## Claims");
  if (start == std::string::npos) return rows;
  std::istringstream in(report.substr(start, report.find("\n## ", start + 1) - start));
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("| C", 0) == 0) rows.push_back(cells(line));
  return rows;
}


const std::string kScenarios = std::string(ARMCTL_SOURCE_DIR) + "/scenarios";

}  // namespace

TEST(Reproduce, QuickReportHasOneRowPerClaimEachWithAVerdict) {
  const fs::path out = armctl::test::scratch_dir("reproduce-test");
  fs::remove_all(out);
  fs::create_directories(out);
  ASSERT_EQ(shell(std::string(ARMCTL_BINARY) + " reproduce --quick --quiet --scenarios " + kScenarios +
                  " --out " + out.string() + " > " + (out / "stdout.txt").string()),
            0);
  const std::string report = slurp(out / "report.md");
  const auto rows = claim_rows(report);
  // The same claims as the library's table (built without runs: every claim still has its row).
  const auto expected = io::evaluate_claims(io::Reproduction{});
  ASSERT_EQ(rows.size(), expected.size());
  std::set<std::string> ids;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto& r = rows[k];
    ASSERT_EQ(r.size(), 8u) << "row " << k;
    const std::string id = r[0].substr(1, r[0].size() - 2);
    EXPECT_EQ(id, expected[k].id);
    EXPECT_TRUE(ids.insert(id).second) << "duplicate claim " << id;
    const std::string& v = r[5];
    const bool verdict = v.find("**holds**") != std::string::npos ||
                         v.find("**does not hold**") != std::string::npos ||
                         v.find("**not evaluated**") != std::string::npos;
    EXPECT_TRUE(verdict) << id << ": '" << v << "'";
    if (v.find("not evaluated") != std::string::npos) {
      EXPECT_GT(r[6].size(), 3u) << id << ": a claim not evaluated says why";
    } else if (id != "C5") {  // C5 is computed from the gains, not from a run
      EXPECT_NE(v.find("(quick)"), std::string::npos) << id << ": quick verdicts say so";
    }
  }
  for (const char* id : {"C1", "C1z", "C2", "C2z", "C3", "C3b", "C4", "C5"}) EXPECT_TRUE(ids.count(id)) << id;
  // The printed gains: kv + kp = 250 exceeds both bounds (150, 35), so (18) fails outright.
  for (const auto& r : rows) {
    if (r[0] == " C5 ") {
      EXPECT_NE(r[5].find("does not hold"), std::string::npos);
    }
  }
  // Both required runs ran and their figures are linked with relative paths that exist.
  for (const char* fig : {"figures/paper/errors.png", "figures/paper-zero-error/theta_hat.png",
                          "figures/compare/compare_errors.png"}) {
    EXPECT_NE(report.find(std::string("(") + fig + ")"), std::string::npos) << fig;
    EXPECT_TRUE(fs::exists(out / fig)) << fig;
  }
  EXPECT_TRUE(fs::exists(out / "runs/paper/summary.json"));
  EXPECT_NE(report.find("Quick mode"), std::string::npos);
}

TEST(Reproduce, ClaimsWithoutRunsAreNotEvaluatedWithAReason) {
  for (const auto& c : io::evaluate_claims(io::Reproduction{})) {
    EXPECT_EQ(c.verdict, io::Verdict::not_evaluated) << c.id;
    EXPECT_FALSE(c.why.empty()) << c.id;
  }
}

TEST(Reproduce, MissingRequiredScenarioIsExitCode2) {
  const fs::path dir = armctl::test::scratch_dir("reproduce-test-missing");
  fs::remove_all(dir);
  fs::create_directories(dir / "scenarios");
  fs::copy_file(kScenarios + "/paper.yaml", dir / "scenarios/paper.yaml");
  const fs::path err = dir / "stderr.txt";
  EXPECT_EQ(shell(std::string(ARMCTL_BINARY) + " reproduce --quick --no-figures --quiet --scenarios " +
                  (dir / "scenarios").string() + " --out " + (dir / "out").string() + " > /dev/null 2> " +
                  err.string()),
            2);
  EXPECT_NE(slurp(err).find("paper-zero-error.yaml"), std::string::npos) << slurp(err);
}
