// The compare report in a real browser: a tiny `adaptrace compare` report loaded from file://
// in headless Chromium (driven over the DevTools protocol by tests/browser/check_report.py)
// logs no console error, decodes every image, has a results row per method, its script fills
// the compare view, and a screenshot of the whole page is written to
// build/tests/output/report_browser/screenshot.png. A copy of the page with a missing image and
// script errors shows the checks can fail. Chromium comes from tools/install-chromium.sh
// (called by .ci/run, and here if it is missing); the test skips only where it cannot be
// installed.

#include <adaptrace/util/image_io.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <set>

#include "test_support.h"

namespace adaptrace {
namespace {

using testing::FreshFolder;
using testing::ReadText;
using testing::RunCli;

const std::filesystem::path kSourceRoot =
    std::filesystem::path(ADAPTRACE_TEST_DATA).parent_path().parent_path();
const char* const kChromium = "/usr/bin/chromium";

bool Executable(const std::filesystem::path& path) { return access(path.c_str(), X_OK) == 0; }

std::string Python() {
  for (const char* python : {"/usr/bin/python3", "/usr/local/bin/python3"})
    if (Executable(python)) return python;
  return "";
}

int Shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool Contains(const nlohmann::json& errors, const std::string& part) {
  for (const auto& error : errors)
    if (error.get<std::string>().find(part) != std::string::npos) return true;
  return false;
}

TEST(ReportInBrowser, LoadsWithoutErrorsDecodesEveryImageAndHasARowPerMethod) {
  const auto folder = FreshFolder("report_browser");
  if (!Executable(kChromium) || Python().empty()) {
    const std::string install = (kSourceRoot / "tools" / "install-chromium.sh").string();
    const int status = Shell(
        fmt::format("bash '{}' >'{}' 2>&1 </dev/null", install, (folder / "install.log").string()));
    if (!Executable(kChromium) || Python().empty())
      GTEST_SKIP() << "chromium (or python3) is not installed and tools/install-chromium.sh could "
                      "not install it (exit "
                   << status << "): " << ReadText(folder / "install.log");
  }

  const auto out = folder / "report";
  const auto cli = RunCli(
      "compare builtin:fig5 --effect shadows --width 32 --height 24 --methods hard,uniform,tpm "
      "--max 16 --eps 0.05 --reference-rays 64 --threads 2 -q --out '" +
          out.string() + "' --cache '" + (folder / "cache").string() + "'",
      folder);
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  const auto results = nlohmann::json::parse(ReadText(out / "results.json"));
  const auto& runs = results["runs"];
  ASSERT_EQ(runs.size(), 3u);

  // The control: the same page with a missing image, a console.error and an uncaught exception.
  std::string broken = ReadText(out / "index.html");
  const size_t body_end = broken.rfind("</body>");
  ASSERT_NE(body_end, std::string::npos);
  broken.insert(body_end,
                "<img src=\"control-missing.png\" width=\"4\" height=\"4\" alt=\"\">"
                "<script>console.error('control error'); controlUndefinedFunction();</script>");
  std::ofstream(out / "control-broken.html", std::ios::binary) << broken;

  const auto screenshot = folder / "screenshot.png", json_out = folder / "browser.json";
  const std::string script = (kSourceRoot / "tests" / "browser" / "check_report.py").string();
  const int status = Shell(
      fmt::format("'{}' '{}' --chromium '{}' --timeout 60 '{}' '{}' '{}' - >'{}' 2>'{}' </dev/null",
                  Python(), script, kChromium, (out / "index.html").string(), screenshot.string(),
                  (out / "control-broken.html").string(), json_out.string(),
                  (folder / "browser.stderr").string()));
  const std::string text = ReadText(json_out);
  nlohmann::json browser;
  ASSERT_NO_THROW(browser = nlohmann::json::parse(text))
      << "exit " << status << ": " << text << ReadText(folder / "browser.stderr");
  ASSERT_TRUE(browser["ok"].get<bool>()) << browser.dump(1);
  ASSERT_EQ(status, 0);
  ASSERT_EQ(browser["pages"].size(), 2u);
  std::cout << browser["browser"].get<std::string>() << ", " << browser["seconds"] << " s\n";

  const auto& page = browser["pages"][0];
  SCOPED_TRACE(page.dump(1));
  const std::string url = page["url"];
  EXPECT_EQ(url.rfind("file:///", 0), 0u) << url;
  EXPECT_TRUE(url.ends_with("/report_browser/report/index.html")) << url;
  EXPECT_NE(page["title"].get<std::string>().find("builtin:fig5"), std::string::npos);
  EXPECT_TRUE(page["console_errors"].empty());

  // Renders and heatmaps of each run, the reference, the compare view's two.
  EXPECT_EQ(page["images"], 2 * runs.size() + 1 + 2);
  EXPECT_EQ(page["images_decoded"], page["images"]);
  EXPECT_TRUE(page["broken_images"].empty());

  // #results tbody tr.run: one per run, in order, and the methods asked for.
  ASSERT_EQ(page["result_rows"], runs.size());
  std::set<std::string> methods;
  for (size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(page["row_labels"][i], runs[i]["label"]);
    EXPECT_EQ(page["row_methods"][i], runs[i]["method"]);
    methods.insert(page["row_methods"][i].get<std::string>());
  }
  EXPECT_EQ(methods, (std::set<std::string>{"hard", "uniform", "tpm"}));
  EXPECT_EQ(page["plots"], 2);

  // The page's script ran to its end: the compare view's menus are filled, its status set.
  EXPECT_GT(page["compare_images"].get<int>(), 0);
  EXPECT_EQ(page["compare_options"], page["compare_images"]);
  EXPECT_NE(page["compare_status"].get<std::string>().find("zoom 1\u00d7"), std::string::npos);

  // The screenshot is the whole page at 1280 pixels wide, and not blank.
  ASSERT_TRUE(std::filesystem::exists(screenshot));
  const Image shot = ReadPng(screenshot);
  EXPECT_EQ(shot.width, 1280);
  EXPECT_EQ(shot.height, page["page_height"].get<int>());
  EXPECT_GT(shot.height, 900);
  size_t differing = 0;
  for (const Rgb& c : shot.pixels)
    differing += (c.x != shot.pixels[0].x || c.y != shot.pixels[0].y || c.z != shot.pixels[0].z);
  EXPECT_GT(differing, shot.pixels.size() / 100);

  // The control's faults are all seen, so the checks above could have failed.
  const auto& control = browser["pages"][1];
  SCOPED_TRACE(control.dump(1));
  EXPECT_EQ(control["broken_images"], nlohmann::json::array({"control-missing.png"}));
  EXPECT_EQ(control["images_decoded"], page["images"]);
  EXPECT_TRUE(Contains(control["console_errors"], "control-missing.png"));
  EXPECT_TRUE(Contains(control["console_errors"], "console.error: control error"));
  EXPECT_TRUE(Contains(control["console_errors"], "controlUndefinedFunction"));
  EXPECT_EQ(control["result_rows"], runs.size());
}

}  // namespace
}  // namespace adaptrace
