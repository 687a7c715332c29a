// Output folders: a command writes only into a folder that is new, empty or its own, one process at
// a time, and cleans up only the temporaries of dead processes.
#include "core/output_dir.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/io.h"
#include "support/test_data.h"

namespace semsafe::core {
namespace {

namespace fs = std::filesystem;

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// The pid of a process that has exited (and been reaped), for temporaries "left by a killed run".
long dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const OutputClaimError& e) {
    return e.what();
  }
  return "";
}

TEST(OutputDir, AMissingFolderIsCreatedAndMarkedWithItsCommand) {
  test::TempDir tmp;
  const std::string dir = tmp.file("new/out");
  {
    const OutputDir out = OutputDir::claim(dir, "render", "abc");
    write(dir + "/result.txt", "made by render");
    EXPECT_TRUE(fs::exists(fs::path(dir) / kOutputMarkerFile));
  }
  EXPECT_NE(read_text_file(dir + "/" + kOutputMarkerFile).find("\"render\""), std::string::npos);
  EXPECT_TRUE(fs::exists(dir + "/result.txt"));
}

TEST(OutputDir, ANonEmptyFolderOfTheUsersIsRefusedAndKeepsItsFiles) {
  test::TempDir tmp;
  write(tmp.file("notes.txt"), "mine");
  const std::string why = message_of([&] { OutputDir::claim(tmp.path(), "render", ""); });
  EXPECT_NE(why.find(tmp.path() + ": not empty and not made by semsafe"), std::string::npos) << why;
  EXPECT_EQ(read_text_file(tmp.file("notes.txt")), "mine");
  EXPECT_FALSE(fs::exists(tmp.file(kOutputMarkerFile)));
  EXPECT_FALSE(fs::exists(tmp.file(kOutputLockFile)));
}

TEST(OutputDir, AFileIsRefusedAndLeftAsItWas) {
  test::TempDir tmp;
  write(tmp.file("f"), "mine");
  EXPECT_NE(message_of([&] { OutputDir::claim(tmp.file("f"), "map", ""); }).find("is not a folder"), std::string::npos);
  EXPECT_EQ(read_text_file(tmp.file("f")), "mine");
}

TEST(OutputDir, TheSameCommandWithTheSameSettingsMayResumeOthersMayNot) {
  test::TempDir tmp;
  const std::string dir = tmp.file("out");
  { const OutputDir out = OutputDir::claim(dir, "render", "s1"); write(dir + "/frame.png", "x"); }
  EXPECT_NO_THROW({ const OutputDir again = OutputDir::claim(dir, "render", "s1"); });
  EXPECT_NE(message_of([&] { OutputDir::claim(dir, "render", "s2"); }).find("with other settings"), std::string::npos);
  EXPECT_NE(message_of([&] { OutputDir::claim(dir, "map", "s1"); }).find("made by `semsafe render`"), std::string::npos);
  EXPECT_EQ(read_text_file(dir + "/frame.png"), "x");
}

TEST(OutputDir, ADamagedMarkerIsRefused) {
  test::TempDir tmp;
  write(tmp.file(kOutputMarkerFile), "{not json");
  write(tmp.file("data"), "x");
  EXPECT_NE(message_of([&] { OutputDir::claim(tmp.path(), "render", ""); }).find("damaged"), std::string::npos);
}

TEST(OutputDir, ASecondClaimWhileTheFirstHoldsItIsRefusedNamingTheHoldersPid) {
  test::TempDir tmp;
  const std::string dir = tmp.file("out");
  const OutputDir first = OutputDir::claim(dir, "bench", "");
  const std::string why = message_of([&] { OutputDir::claim(dir, "bench", ""); });
  EXPECT_NE(why.find("in use by another semsafe process (pid " + std::to_string(::getpid()) + ")"), std::string::npos)
      << why;
}

TEST(OutputDir, TheFolderCanBeClaimedAgainOnceReleased) {
  test::TempDir tmp;
  const std::string dir = tmp.file("out");
  { const OutputDir first = OutputDir::claim(dir, "bench", ""); write(dir + "/x", "1"); }
  EXPECT_NO_THROW({ const OutputDir second = OutputDir::claim(dir, "bench", ""); });
}

TEST(OutputDir, AClaimThatWroteNothingLeavesNothingBehind) {
  test::TempDir tmp;
  { const OutputDir out = OutputDir::claim(tmp.file("created"), "run", ""); }
  EXPECT_FALSE(fs::exists(tmp.file("created")));
  fs::create_directory(tmp.file("empty"));
  { const OutputDir out = OutputDir::claim(tmp.file("empty"), "run", ""); }
  ASSERT_TRUE(fs::is_directory(tmp.file("empty")));   // the user's folder stays, as it was
  EXPECT_TRUE(fs::is_empty(tmp.file("empty")));
}

TEST(OutputDir, TemporariesOfDeadProcessesAreRemovedAndNothingElse) {
  test::TempDir tmp;
  const std::string dir = tmp.file("out");
  {
    const OutputDir out = OutputDir::claim(dir, "bench", "");
    fs::create_directories(dir + "/episodes/e1");
    write(dir + "/episodes/e1/summary.json", "{}");
  }
  const std::string dead = std::to_string(dead_pid());
  const std::string alive = std::to_string(::getpid());
  write(dir + "/episodes/e1/steps.jsonl.tmp." + dead, "partial");
  fs::create_directories(dir + "/cases/.render.partial-" + dead + "/color");
  write(dir + "/episodes/e1/summary.json.tmp." + alive, "a live writer's");
  write(dir + "/episodes/e1/notes.tmp.txt", "not a temporary of ours");
  const OutputDir out = OutputDir::claim(dir, "bench", "");
  EXPECT_EQ(out.stale_temporaries_removed(), 2);
  EXPECT_FALSE(fs::exists(dir + "/episodes/e1/steps.jsonl.tmp." + dead));
  EXPECT_FALSE(fs::exists(dir + "/cases/.render.partial-" + dead));
  EXPECT_TRUE(fs::exists(dir + "/episodes/e1/summary.json.tmp." + alive));
  EXPECT_TRUE(fs::exists(dir + "/episodes/e1/notes.tmp.txt"));
  EXPECT_TRUE(fs::exists(dir + "/episodes/e1/summary.json"));
}

TEST(OutputFile, AnExistingFileIsReplacedOnlyWhenTheUserSaysSo) {
  test::TempDir tmp;
  write(tmp.file("v.mp4"), "mine");
  EXPECT_NE(message_of([&] { check_output_file(tmp.file("v.mp4"), false); }).find("--overwrite"), std::string::npos);
  EXPECT_NO_THROW(check_output_file(tmp.file("v.mp4"), true));
  EXPECT_NO_THROW(check_output_file(tmp.file("new.mp4"), false));
  EXPECT_NE(message_of([&] { check_output_file(tmp.path(), true); }).find("is a folder"), std::string::npos);
  EXPECT_EQ(read_text_file(tmp.file("v.mp4")), "mine");
}

TEST(OutputFile, TemporariesOfTheFileLeftByDeadProcessesAreRemoved) {
  test::TempDir tmp;
  const std::string stale = tmp.file("c.json.tmp." + std::to_string(dead_pid()));
  write(stale, "partial");
  write(tmp.file("other.json.tmp.1"), "another file's");
  check_output_file(tmp.file("c.json"), false);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(tmp.file("other.json.tmp.1")));
}

}  // namespace
}  // namespace semsafe::core
