// Output directories (README "Output directories"): a run or an export never
// deletes anything the tool did not write. `--out` naming a file, the current
// directory, a foreign non-empty directory, a run directory with a file the
// user added, or a result of another kind is refused with exit 2 before any
// computation, and what was there is untouched; "DIR/" and "DIR/." name DIR;
// a run replaces its own earlier result; stale staging directories of dead
// processes are removed.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "testutil/testutil.h"

namespace ambsynth {
namespace {

namespace fs = std::filesystem;
using ::ambsynth::testing::ReadText;
using ::ambsynth::testing::RunCli;
using ::ambsynth::testing::SourcePath;
using ::ambsynth::testing::TempDir;

// A small open-loop study (0.1 s).
std::string Study() { return SourcePath("studies/seesaw000_openloop.yaml"); }

// A pid that is certainly not running: a child that has exited and was reaped.
long DeadPid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  int status = 0;
  waitpid(pid, &status, 0);
  return static_cast<long>(pid);
}

TEST(OutDir, FileIsRefusedAndKept) {
  TempDir dir;
  const std::string notes = dir.Write("notes.txt", "my notes\n");
  const auto r = RunCli("run " + Study() + " --out " + notes);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("is a file"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("notes.txt"), std::string::npos) << r.err;
  EXPECT_EQ(ReadText(notes), "my notes\n");
  EXPECT_EQ(r.err.find("running"), std::string::npos) << "refused after the computation started";
}

TEST(OutDir, CurrentDirectoryIsRefusedAndKept) {
  TempDir dir;
  dir.Write("keep.txt", "keep\n");
  for (const std::string& out : std::vector<std::string>{".", "./", "sub/..", dir.path()}) {
    fs::create_directories(dir.File("sub"));
    // From inside the directory (RunCli runs from the source tree).
    const std::string cmd = "cd " + dir.path() + " && " + AMBSYNTH_CLI + " run " + Study() +
                            " --out " + out + " >/dev/null 2>" + dir.File("err.txt");
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2) << out << ": " << ReadText(dir.File("err.txt"));
    EXPECT_NE(ReadText(dir.File("err.txt")).find("current directory"), std::string::npos)
        << ReadText(dir.File("err.txt"));
    EXPECT_EQ(ReadText(dir.File("keep.txt")), "keep\n") << out;
    EXPECT_FALSE(fs::exists(dir.File("summary.json"))) << out;
  }
}

TEST(OutDir, ForeignNonEmptyDirectoryIsRefusedAndKept) {
  TempDir dir;
  fs::create_directories(dir.File("mine/deep"));
  const std::string f = dir.Write("mine/deep/data.txt", "data\n");
  const auto r = RunCli("run " + Study() + " --out " + dir.File("mine"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("not written by ambsynth"), std::string::npos) << r.err;
  EXPECT_EQ(ReadText(f), "data\n");
  EXPECT_FALSE(fs::exists(dir.File("mine/summary.json")));
  // An export is refused the same way.
  const auto e = RunCli("export " + SourcePath("tests/study/data/amb_rig.yaml") +
                        " --speed 0 --out " + dir.File("mine"));
  EXPECT_EQ(e.exit_code, 2) << e.err;
  EXPECT_EQ(ReadText(f), "data\n");
}

TEST(OutDir, TrailingSlashAndDotNameTheDirectory) {
  TempDir dir;
  const auto r = RunCli("run " + Study() + " --out " + dir.File("run") + "/");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, dir.File("run") + "\n");
  EXPECT_TRUE(fs::exists(dir.File("run/summary.json")));
  EXPECT_TRUE(fs::exists(dir.File("run/.ambsynth-run")));
  // No staging directory left beside it.
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".partial-"), std::string::npos) << e.path();
  const auto again = RunCli("run " + Study() + " --out " + dir.File("run") + "/.");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.out, dir.File("run") + "\n");
}

TEST(OutDir, EmptyDirectoryIsUsed) {
  TempDir dir;
  fs::create_directories(dir.File("empty"));
  const auto r = RunCli("run " + Study() + " --out " + dir.File("empty"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir.File("empty/modes.csv")));
}

TEST(OutDir, OwnRunIsReplacedButNotWithAUserFileInIt) {
  TempDir dir;
  const std::string out = dir.File("run");
  ASSERT_EQ(RunCli("run " + Study() + " --out " + out).exit_code, 0);
  // The marker lists what the tool wrote.
  const std::string marker = ReadText(out + "/.ambsynth-run");
  EXPECT_NE(marker.find("\"kind\": \"run\""), std::string::npos) << marker;
  EXPECT_NE(marker.find("\"modes.csv\""), std::string::npos) << marker;
  // A re-run replaces it (nightly jobs reuse --out).
  const auto again = RunCli("run " + Study() + " --out " + out + " --set study.name=renamed");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(ReadText(out + "/summary.json").find("\"renamed\""), std::string::npos);
  // With a file of the user's in it, it is refused and the file kept.
  const std::string mine = dir.Write("run/my_notes.txt", "notes\n");
  const auto refused = RunCli("run " + Study() + " --out " + out);
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("my_notes.txt"), std::string::npos) << refused.err;
  EXPECT_EQ(ReadText(mine), "notes\n");
  EXPECT_NE(ReadText(out + "/summary.json").find("\"renamed\""), std::string::npos);
  // A result of another kind (a run directory as an export target) is refused.
  fs::remove(mine);
  const auto e = RunCli("export " + SourcePath("tests/study/data/amb_rig.yaml") +
                        " --speed 0 --out " + out);
  EXPECT_EQ(e.exit_code, 2) << e.err;
  EXPECT_NE(e.err.find("holds an ambsynth run result, not a export"), std::string::npos)
      << e.err;
  EXPECT_TRUE(fs::exists(out + "/modes.csv"));
}

TEST(OutDir, StaleStagingOfADeadProcessIsRemoved) {
  TempDir dir;
  const long dead = DeadPid();
  const std::string stale = dir.File(".run.partial-" + std::to_string(dead));
  fs::create_directories(stale);
  dir.Write(".run.partial-" + std::to_string(dead) + "/modes.csv", "half\n");
  // One of a live process (this one) is left alone.
  const std::string live = dir.File(".run.partial-" + std::to_string(getpid()));
  fs::create_directories(live);
  const auto r = RunCli("run " + Study() + " --out " + dir.File("run"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
}

TEST(OutDir, ReportAndCompareRefuseADirectoryAndLeaveNoTemporary) {
  TempDir dir;
  ASSERT_EQ(RunCli("run " + Study() + " --out " + dir.File("run")).exit_code, 0);
  fs::create_directories(dir.File("adir"));
  const auto r = RunCli("report " + dir.File("run") + " --out " + dir.File("adir"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("directory"), std::string::npos) << r.err;
  const auto c =
      RunCli("compare " + dir.File("run") + " --format json --out " + dir.File("adir"));
  EXPECT_EQ(c.exit_code, 2) << c.err;
  // A report into a directory that does not exist: refused, nothing left.
  const auto m = RunCli("report " + dir.File("run") + " --out " + dir.File("nodir/r.html"));
  EXPECT_EQ(m.exit_code, 2) << m.err;
  EXPECT_TRUE(fs::is_empty(dir.File("adir")));
  for (const auto& e : fs::recursive_directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace ambsynth
