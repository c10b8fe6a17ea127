// Tests of src/core/io/file_bytes.cpp: whole-file reads, atomic writes and folders that appear complete or not at all.
#include "core/io/file_bytes.h"
#include "core/errors.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <filesystem>

#include <sys/wait.h>
#include <unistd.h>

namespace fx {
namespace {

namespace fs = std::filesystem;

bool has_report(const std::string& dir) { return fs::exists(fs::path(dir) / "report.json"); }

int entries(const fs::path& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(StagedFolder, AppearsOnlyWhenPublished) {
  test::TempDir dir;
  const std::string out = dir.file("target");
  {
    StagedFolder f(out);
    write_file_atomic(f.path() + "/report.json", "{}");
    EXPECT_FALSE(fs::exists(out));
    f.publish(&has_report);
  }
  EXPECT_TRUE(fs::exists(out + "/report.json"));
  EXPECT_EQ(entries(dir.path()), 1);  // no staging folder left
}

TEST(StagedFolder, AbandonedStagingLeavesNothing) {
  test::TempDir dir;
  {
    StagedFolder f(dir.file("target"));
    write_file_atomic(f.path() + "/neutral.obj", "v 0 0 0\n");
  }
  EXPECT_EQ(entries(dir.path()), 0);
}

TEST(StagedFolder, ReplacesAnEarlierOutputButNotOtherFolders) {
  test::TempDir dir;
  const std::string out = dir.file("target");
  fs::create_directories(out);
  test::write_text(out + "/report.json", "old");
  test::write_text(out + "/stale.obj", "old");
  {
    StagedFolder f(out);
    test::write_text(f.path() + "/report.json", "new");
    f.publish(&has_report);
  }
  EXPECT_FALSE(fs::exists(out + "/stale.obj"));
  EXPECT_EQ(entries(dir.path()), 1);

  const std::string precious = dir.file("photos");
  fs::create_directories(precious);
  test::write_text(precious + "/cat.jpg", "meow");
  StagedFolder f(precious);
  EXPECT_THROW(f.publish(&has_report), IoError);
  EXPECT_TRUE(fs::exists(precious + "/cat.jpg"));
}

TEST(StagedFolder, StagingOfAKilledProcessIsRemovedOnTheNextRun) {
  test::TempDir dir;
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    StagedFolder f(dir.file("target"));
    test::write_text(f.path() + "/half.obj", "v 0 0");
    ::_exit(0);  // like kill -9: no destructor runs
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_EQ(entries(dir.path()), 1);     // the dead process's staging folder
  StagedFolder live(dir.file("other"));  // a live one (this process) must survive
  EXPECT_EQ(remove_stale_staging(dir.path().string()), 1);
  EXPECT_EQ(entries(dir.path()), 1);
  EXPECT_TRUE(fs::exists(live.path()));
}

}  // namespace
}  // namespace fx
