// A sweep's run directory is owned by one process and one study: `--resume`
// of a changed study is refused naming what changed, two resumes at once are
// one run and one refusal (and no duplicate rows), "DIR/" names DIR (its run
// id is DIR's name, so a resume finds every row), and a damaged or misplaced
// store is bad input (exit 2), not a crash.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "ambsynth/study/result_store.h"
#include "testutil/testutil.h"

namespace ambsynth {
namespace {

namespace fs = std::filesystem;
using ::ambsynth::testing::ReadText;
using ::ambsynth::testing::RunCli;
using ::ambsynth::testing::SourcePath;
using ::ambsynth::testing::TempDir;

// eval_ids of the store, in order (duplicates would show as repeats: the
// table's key is (run_id, eval_id), so a second run id would too).
std::vector<int> StoreIds(const std::string& db_path) {
  std::vector<int> ids;
  try {
    for (const auto& r : ResultStore(db_path, ResultStore::Access::kReadOnly).Rows(""))
      ids.push_back(r.eval_id);
  } catch (const std::runtime_error&) {
  }
  return ids;
}

std::string Meta(const std::string& db_path, const std::string& key) {
  return ResultStore(db_path, ResultStore::Access::kReadOnly).Meta(key);
}

void ExpectAll(const std::vector<int>& ids, int n) {
  ASSERT_EQ(ids.size(), static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) EXPECT_EQ(ids[i], i);
}

const std::string kStudy = "tests/engine/data/sweep_small.yaml";  // 20 x 10 grid

TEST(ResumeGuard, TrailingSlashNamesTheDirectoryAndTheResumeFindsEveryRow) {
  TempDir dir;
  const std::string study = SourcePath(kStudy);
  const auto r = RunCli("run " + study + " --out " + dir.File("sw") + "/");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Meta(dir.File("sw/store.sqlite"), "run_id"), "sw");
  const auto again = RunCli("run " + study + " --out " + dir.File("sw") + " --resume");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.err.find("200 from the store"), std::string::npos) << again.err;
  ExpectAll(StoreIds(dir.File("sw/store.sqlite")), 200);
}

TEST(ResumeGuard, ChangedStudyIsRefusedNamingTheChange) {
  TempDir dir;
  const std::string study = SourcePath(kStudy);
  const std::string out = dir.File("sw");
  ASSERT_EQ(RunCli("run " + study + " --out " + out).exit_code, 0);
  // 10 -> 12 kb points: ids would be reused for other points.
  const auto grid =
      RunCli("run " + study + " --out " + out + " --resume --set sweep.variables.kb.points=12");
  EXPECT_EQ(grid.exit_code, 2) << grid.err;
  EXPECT_NE(grid.err.find("sweep.variables.kb.points: stored '10', now '12'"), std::string::npos)
      << grid.err;
  // A change of the model, through a --set the first run did not have.
  const auto model =
      RunCli("run " + study + " --out " + out + " --resume --set model.disks.0.mass=9kg");
  EXPECT_EQ(model.exit_code, 2) << model.err;
  EXPECT_NE(model.err.find("model.disks.0.mass: stored '8 kg', now '9kg'"), std::string::npos)
      << model.err;
  // A changed file: an added key is named too.
  std::string text = ReadText(study);
  text.replace(text.find("analyses:"), 9, "numerics: {modes: 30}\nanalyses:");
  const std::string changed = dir.Write("changed.yaml", text);
  const auto added = RunCli("run " + changed + " --out " + out + " --resume");
  EXPECT_EQ(added.exit_code, 2) << added.err;
  EXPECT_NE(added.err.find("numerics.modes: not stored, now '30'"), std::string::npos) << added.err;
  ExpectAll(StoreIds(out + "/store.sqlite"), 200);  // untouched
}

TEST(ResumeGuard, DamagedOrMisplacedStoreIsBadInput) {
  TempDir dir;
  const std::string study = SourcePath(kStudy);
  // A directory that is not a run directory.
  fs::create_directories(dir.File("other"));
  dir.Write("other/file.txt", "x\n");
  auto r = RunCli("run " + study + " --out " + dir.File("other") + " --resume");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("not a run directory"), std::string::npos) << r.err;
  EXPECT_EQ(ReadText(dir.File("other/file.txt")), "x\n");
  // A file at --out.
  r = RunCli("run " + study + " --out " + dir.File("other/file.txt") + " --resume");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  // A garbage store.
  fs::create_directories(dir.File("bad"));
  dir.Write("bad/store.sqlite", std::string(4096, 'g'));
  r = RunCli("run " + study + " --out " + dir.File("bad") + " --resume");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("store.sqlite cannot be used"), std::string::npos) << r.err;
  // A directory in the store's place.
  fs::create_directories(dir.File("dirstore/store.sqlite"));
  r = RunCli("run " + study + " --out " + dir.File("dirstore") + " --resume");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("store.sqlite is not a file"), std::string::npos) << r.err;
  // --resume of a directory that does not exist starts the run there.
  r = RunCli("run " + study + " --out " + dir.File("fresh") + " --resume");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  ExpectAll(StoreIds(dir.File("fresh/store.sqlite")), 200);
}

pid_t Spawn(const std::vector<std::string>& args, const std::string& err_file) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    static const std::string cli = AMBSYNTH_CLI;
    argv.push_back(const_cast<char*>(cli.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (!freopen("/dev/null", "w", stdout) || !freopen(err_file.c_str(), "w", stderr)) _exit(126);
    execv(cli.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

TEST(ResumeGuard, TwoConcurrentResumesOneRunsOneIsRefused) {
  TempDir dir;
  // 40 x 25 = 1000 evaluations (seconds of work), so the two resumes overlap.
  const std::string study = SourcePath(kStudy);
  const std::vector<std::string> sets = {"--set", "sweep.variables.ka.points=40", "--set",
                                         "sweep.variables.kb.points=25"};
  const std::string out = dir.File("sw");
  std::vector<std::string> first = {"run", study, "--out", out};
  first.insert(first.end(), sets.begin(), sets.end());
  // A first run, killed after some rows.
  const pid_t a = Spawn(first, dir.File("a.err"));
  const auto t0 = std::chrono::steady_clock::now();
  while (StoreIds(out + "/store.sqlite").size() < 20 &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(a, SIGKILL);
  int status = 0;
  waitpid(a, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << ReadText(dir.File("a.err"));
  const size_t partial = StoreIds(out + "/store.sqlite").size();
  ASSERT_LT(partial, 1000u);
  // A killed process leaves no lock behind; its temporaries go on the next start.
  std::vector<std::string> resume = first;
  resume.push_back("--resume");
  const pid_t b1 = Spawn(resume, dir.File("b1.err"));
  const pid_t b2 = Spawn(resume, dir.File("b2.err"));
  int s1 = 0, s2 = 0;
  waitpid(b1, &s1, 0);
  waitpid(b2, &s2, 0);
  ASSERT_TRUE(WIFEXITED(s1) && WIFEXITED(s2));
  const int e1 = WEXITSTATUS(s1), e2 = WEXITSTATUS(s2);
  const std::string err1 = ReadText(dir.File("b1.err")), err2 = ReadText(dir.File("b2.err"));
  EXPECT_TRUE((e1 == 0 && e2 == 2) || (e1 == 2 && e2 == 0)) << e1 << " " << e2 << "\n"
                                                            << err1 << "\n"
                                                            << err2;
  const std::string& refused = e1 == 2 ? err1 : err2;
  EXPECT_NE(refused.find("in use by another ambsynth process"), std::string::npos) << refused;
  ExpectAll(StoreIds(out + "/store.sqlite"), 1000);
  // Nothing of the processes' temporaries is left.
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace ambsynth
