// report.html in a real browser: Debian's chromium, headless, from a file:// URL with no network. The page's
// script writes its state into #status (frame, minute, a canvas checksum, errors); --dump-dom at two virtual
// times shows whether the replay plays and what the canvas holds.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli.hpp"

namespace stigmergy {
namespace {

namespace fs = std::filesystem;
using testing::read_file;
using testing::run_cli;

constexpr const char* kChromium = "/usr/bin/chromium";

class ReportBrowserTest : public testing::CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    if (!fs::exists(kChromium)) {
      // In CI the browser is part of the install (scripts/install-deps.sh): its absence is a failure there.
      if (std::getenv("CI") != nullptr) FAIL() << kChromium << " is missing in CI (Debian package chromium)";
      GTEST_SKIP() << kChromium << " is not installed (Debian package chromium)";
    }
  }

  struct Page {
    nlohmann::json status;
    std::string dom, log;
  };

  // Loads the page for `budget_ms` of virtual time and returns the #status it left in the DOM.
  Page load(const fs::path& html, const std::string& query, int budget_ms) {
    const fs::path profile = scratch_ / ("profile-" + std::to_string(budget_ms));
    const fs::path dom = scratch_ / ("dom-" + std::to_string(budget_ms) + ".html");
    const fs::path log = scratch_ / ("log-" + std::to_string(budget_ms) + ".txt");
    std::ostringstream command;
    command << "timeout 120 " << kChromium
            << " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking"
               " --disable-component-update --disable-sync --disable-extensions --no-proxy-server"
               " --enable-logging=stderr --v=0 --user-data-dir='"
            << profile.string() << "' --virtual-time-budget=" << budget_ms << " --dump-dom 'file://" << html.string()
            << query << "' >'" << dom.string() << "' 2>'" << log.string() << "' </dev/null";
    const int raw = std::system(command.str().c_str());
    Page page;
    page.dom = read_file(dom);
    page.log = read_file(log);
    EXPECT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0) << "chromium failed:\n" << page.log;
    const std::string open = "<pre id=\"status\">";
    const std::size_t a = page.dom.find(open);
    const std::size_t b = a == std::string::npos ? a : page.dom.find("</pre>", a);
    if (a == std::string::npos || b == std::string::npos) {
      ADD_FAILURE() << "no #status in the DOM:\n" << page.dom.substr(0, 2000);
      return page;
    }
    const std::string text = page.dom.substr(a + open.size(), b - a - open.size());
    page.status = nlohmann::json::parse(text, nullptr, false);
    EXPECT_FALSE(page.status.is_discarded()) << text;
    return page;
  }
};

// Console messages of the page itself (errors, warnings, CSP violations), as chromium logs them.
std::string console_lines(const std::string& log) {
  std::istringstream in(log);
  std::string line, out;
  while (std::getline(in, line))
    if (line.find(":CONSOLE") != std::string::npos && line.find("report.html") != std::string::npos) out += line + "\n";
  return out;
}

TEST_F(ReportBrowserTest, ReplayPlaysWithoutErrorsAndMatchesMinutesCsv) {
  const fs::path out = scratch_ / "run";
  const auto r = run_cli({"run", "--controller", "random", "--robots", "2", "--seed", "3", "--max-minutes", "3",
                          "--out", out.string(), "--snapshots", "0,3"},
                         scratch_);
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path html = fs::absolute(out / "report.html");
  ASSERT_TRUE(fs::exists(html));

  // At 60 simulated seconds per second: about a minute of the run after 1 s, two and a half after 2.5 s.
  const Page early = load(html, "?autoplay=1&speed=60", 1000);
  const Page late = load(html, "?autoplay=1&speed=60", 2500);
  for (const Page* p : {&early, &late}) {
    ASSERT_TRUE(p->status.is_object());
    EXPECT_TRUE(p->status["errors"].empty()) << p->status.dump();
    EXPECT_EQ(console_lines(p->log), "");
    // Every recorded minute (0..3) of the replay has minutes.csv's clusters and largest cluster.
    EXPECT_EQ(p->status["minute_checks"], 4) << p->status.dump();
    EXPECT_EQ(p->status["minute_mismatches"], 0);
    EXPECT_GT(p->status["robot_pixels"].get<int>(), 200) << "no robot on the canvas";
    EXPECT_GT(p->status["puck_pixels"].get<int>(), 49 * 100) << "no pucks on the canvas";
    EXPECT_EQ(p->status["frames"], 3 * 60 + 1);
  }
  EXPECT_GT(early.status["frame"].get<int>(), 0) << "autoplay did not start";
  EXPECT_GT(late.status["frame"].get<int>(), early.status["frame"].get<int>()) << "the replay does not advance";
  EXPECT_NE(late.status["checksum"], early.status["checksum"]) << "the canvas did not change";
  // The minute counter is the time's whole minute.
  EXPECT_EQ(late.status["minute"].get<int>(), static_cast<int>(late.status["time_s"].get<double>() / 60.0));
}

TEST_F(ReportBrowserTest, SeekingByUrlShowsThatMoment) {
  const fs::path out = scratch_ / "run";
  const auto r =
      run_cli({"run", "--controller", "random", "--seed", "4", "--max-minutes", "2", "--out", out.string()}, scratch_);
  ASSERT_EQ(r.status, 0) << r.err;
  const Page p = load(fs::absolute(out / "report.html"), "?t=90", 500);
  ASSERT_TRUE(p.status.is_object());
  EXPECT_EQ(p.status["state"], "ready");
  EXPECT_EQ(p.status["time_s"], 90);
  EXPECT_EQ(p.status["minute"], 1);
  EXPECT_TRUE(p.status["errors"].empty()) << p.status.dump();
}

TEST_F(ReportBrowserTest, ReproduceReportLoadsWithoutErrors) {
  const fs::path dir = scratch_ / "sweep";
  fs::create_directories(dir);
  std::string curves =
      "controller,robots,minute,running,clusters_mean,clusters_median,clusters_p10,clusters_p90,largest_mean,"
      "largest_median,largest_p10,largest_p90\n";
  for (int m = 0; m <= 5; ++m) curves += "rules,1," + std::to_string(m) + ",3,20,20,15,25,10,10,5,15\n";
  testing::write_file(dir / "curves.csv", curves);
  testing::write_file(dir / "summary.csv", "controller,robots,runs,completed,median_minutes\nrules,1,3,3,70\n");
  testing::write_file(dir / "claims.md", "# Claims\n\n| claim | verdict |\n|---|---|\n| 1 faster | holds |\n");
  const auto r = run_cli({"plot", dir.string()}, scratch_);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string html = read_file(dir / "report.html");
  EXPECT_NE(html.find("verdict-holds"), std::string::npos);
  const Page p = load(fs::absolute(dir / "report.html"), "", 500);
  ASSERT_TRUE(p.status.is_object());
  EXPECT_EQ(p.status["state"], "no-replay");
  EXPECT_TRUE(p.status["errors"].empty());
  EXPECT_EQ(console_lines(p.log), "");
}

}  // namespace
}  // namespace stigmergy
