// `keyfit reduce --report FILE.html`: written with the other outputs, checked like them, and a
// usage error for a name that is not .html.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "test_support.h"

namespace keyfit {
namespace {

namespace fs = std::filesystem;
using testing::describe;
using testing::read_file;
using testing::run_keyfit;
using testing::RunResult;
using testing::scratch_dir;

fs::path sample(const fs::path& dir) {
  const fs::path path = dir / "walk.bvh";
  const RunResult run = run_keyfit({"sample", "--duration", "1", path.string()});
  EXPECT_EQ(run.exit_code, 0) << describe(run);
  return path;
}

std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

nlohmann::json report_data(const fs::path& report) {
  const std::string page = read_file(report);
  const std::string open = R"(<script type="application/json" id="keyfit-data">)";
  const std::size_t begin = page.find(open);
  if (begin == std::string::npos) return {};
  const std::size_t end = page.find("</script>", begin);
  return nlohmann::json::parse(page.substr(begin + open.size(), end - begin - open.size()));
}

TEST(ReportCli, ReduceWritesTheReport) {
  const fs::path dir = scratch_dir();
  const fs::path input = sample(dir);
  const fs::path keys = dir / "walk.keys.json";
  const fs::path report = dir / "walk.report.html";
  const RunResult run = run_keyfit(
      {"reduce", input.string(), "-o", keys.string(), "--report", report.string(), "-q"});
  SCOPED_TRACE(describe(run));
  ASSERT_EQ(run.exit_code, 0);
  EXPECT_NE(run.out.find("wrote " + report.string() + "\n"), std::string::npos);
  EXPECT_EQ(listing(dir),
            (std::vector<std::string>{"walk.bvh", "walk.keys.json", "walk.report.html"}));
  const nlohmann::json data = report_data(report);
  EXPECT_EQ(data.at("input"), input.string());
  EXPECT_EQ(data.at("frames"), 120);
  // The report's keys are the key file's.
  const nlohmann::json key_file = nlohmann::json::parse(read_file(keys));
  ASSERT_EQ(data.at("channels").size(), key_file.at("channels").size());
  for (std::size_t c = 0; c < key_file.at("channels").size(); ++c) {
    EXPECT_EQ(data.at("channels")[c].at("keys"), key_file.at("channels")[c].at("keys").size());
  }
  EXPECT_EQ(data.at("summary").at("outputs")[0].at("file"), keys.string());
}

// With only a glTF output, the run still fits the Euler keys the report shows.
TEST(ReportCli, GltfOnlyRunStillFitsTheReportsKeys) {
  const fs::path dir = scratch_dir();
  const fs::path input = sample(dir);
  const fs::path report = dir / "r.html";
  const RunResult run = run_keyfit({"reduce", input.string(), "-o", (dir / "w.glb").string(),
                                    "--report", report.string(), "-q"});
  SCOPED_TRACE(describe(run));
  ASSERT_EQ(run.exit_code, 0);
  const nlohmann::json data = report_data(report);
  ASSERT_FALSE(data.at("channels").empty());
  for (const nlohmann::json& channel : data.at("channels")) EXPECT_GE(channel.at("keys"), 1);
  EXPECT_TRUE(data.at("summary").contains("quaternion"));
  EXPECT_EQ(data.at("summary").at("settings").at("forms"),
            nlohmann::json::array({"euler", "quaternion"}));
  // The glTF keys are those of a run without the report.
  const RunResult alone =
      run_keyfit({"reduce", input.string(), "-o", (dir / "alone.glb").string(), "-q"});
  ASSERT_EQ(alone.exit_code, 0) << describe(alone);
  EXPECT_EQ(read_file(dir / "w.glb"), read_file(dir / "alone.glb"));
}

void expect_refused(const std::vector<std::string>& arguments, int status,
                    const std::string& message) {
  const RunResult run = run_keyfit(arguments);
  SCOPED_TRACE(describe(run));
  EXPECT_EQ(run.exit_code, status);
  EXPECT_NE(run.err.find(message), std::string::npos) << message;
  EXPECT_EQ(run.out, "");
}

TEST(ReportCli, RefusesBadReportNames) {
  const fs::path dir = scratch_dir();
  const fs::path input = sample(dir);
  const std::string keys = (dir / "k.json").string();
  const std::string in = input.string();
  expect_refused({"reduce", in, "-o", keys, "--report", (dir / "r.htm").string()}, 2,
                 "expected a file name ending in .html, got " + (dir / "r.htm").string());
  expect_refused({"reduce", in, "-o", keys, "--report", (dir / "r.json").string()}, 2,
                 "expected a file name ending in .html");
  expect_refused({"reduce", in, "-o", keys, "--report"}, 2, "--report");
  // The same report twice, and a report that is the input under another name.
  const std::string report = (dir / "r.html").string();
  expect_refused({"reduce", in, "-o", keys, "--report", report, "--report", report}, 2, "--report");
  fs::create_symlink(input, dir / "walk.html");
  expect_refused({"reduce", in, "-o", keys, "--report", (dir / "walk.html").string()}, 2,
                 "walk.html");
  // A folder that does not exist fails the run before anything is written.
  expect_refused(
      {"reduce", in, "-o", keys, "--report", (dir / "missing" / "r.html").string(), "-q"}, 1,
      "folder " + (dir / "missing").string() + " does not exist");
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"walk.bvh", "walk.html"}));
}

}  // namespace
}  // namespace keyfit
