// StagedOutput: files appear in the output directory only on commit, all together; without a commit the
// directory stays as it was; orphaned staging directories of this host are swept, others' are left alone.
#include <filesystem>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "cli.hpp"
#include "stigmergy/outputs.hpp"
#include "stigmergy/staged_output.hpp"

namespace stigmergy {
namespace {

namespace fs = std::filesystem;
using testing::read_file;
using testing::write_file;

std::set<std::string> names(const fs::path& dir) {
  std::set<std::string> out;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

class StagedOutputTest : public testing::CliTest {};

TEST_F(StagedOutputTest, FilesAppearOnlyOnCommitAndObsoleteOnesGoAfter) {
  const fs::path out = scratch_ / "out";
  fs::create_directories(out);
  write_file(out / "old.png", "old picture\n");
  write_file(out / "keep.csv", "old data\n");
  {
    StagedOutput staged(out.string());
    write_file_atomic((fs::path(staged.dir()) / "keep.csv").string(), "new data\n");
    write_file_atomic((fs::path(staged.dir()) / "new.png").string(), "new picture\n");
    EXPECT_EQ(read_file(out / "keep.csv"), "old data\n") << "visible before the commit";
    staged.commit([](const std::string& name) { return name.ends_with(".png"); });
  }
  EXPECT_EQ(names(out), (std::set<std::string>{"keep.csv", "new.png"}));
  EXPECT_EQ(read_file(out / "keep.csv"), "new data\n");
}

TEST_F(StagedOutputTest, WithoutACommitTheDirectoryStaysAsItWas) {
  const fs::path out = scratch_ / "out", fresh = scratch_ / "fresh";
  fs::create_directories(out);
  write_file(out / "keep.csv", "old data\n");
  {
    StagedOutput staged(out.string());
    write_file_atomic((fs::path(staged.dir()) / "keep.csv").string(), "new data\n");
  }
  EXPECT_EQ(names(out), (std::set<std::string>{"keep.csv"}));
  EXPECT_EQ(read_file(out / "keep.csv"), "old data\n");
  { const StagedOutput staged(fresh.string()); }
  EXPECT_FALSE(fs::exists(fresh)) << "a directory made for nothing is removed again";
}

TEST_F(StagedOutputTest, OrphansOfThisHostAreSweptOthersAreLeftAlone) {
  const fs::path out = scratch_ / "out";
  const std::string dead = std::string(kStagingPrefix) + staging_host_name() + "-999999999-0";  // above any pid_max
  const std::string elsewhere = std::string(kStagingPrefix) + "another-host-1-0";
  const std::string alive = std::string(kStagingPrefix) + staging_host_name() + "-1-0";  // pid 1 is always alive
  for (const std::string& d : {dead, elsewhere, alive}) fs::create_directories(out / d);
  const StagedOutput staged(out.string());
  EXPECT_FALSE(fs::exists(out / dead));
  EXPECT_TRUE(fs::exists(out / elsewhere));
  EXPECT_TRUE(fs::exists(out / alive));
}

}  // namespace
}  // namespace stigmergy
