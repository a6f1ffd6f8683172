// The bad-input corpus (README.md#bad-inputs): every entry of tests/bad_inputs/corpus.json runs the
// built icedem as a child process (posix_spawn) and must exit with the listed code (2 bad
// input, 3 divergence) within the time limit, never die from a signal or a sanitizer report,
// and print a message on stderr that contains the listed substring (the key, file or problem).
// Entries marked "known_failure" are skipped with GTEST_SKIP and their reason.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "test_util.hpp"

extern char** environ;

namespace icedem::app {
namespace {

using testing::ScratchDir;

using testing::kSanitized;

/// Limit per entry [s] on the child's CPU time (user + system): the contract is 1 s
/// (README.md#bad-inputs);
/// ASan+UBSan builds run ~3-10x slower. CPU time, because the wall time of a child on a
/// loaded 2-core CI machine (ctest -j 2) includes waiting for a core. A hang is still caught:
/// the child is killed after kWallLimit of wall time.
constexpr double kTimeLimit = kSanitized ? 10.0 : 1.0;
constexpr double kWallLimit = 5.0 * kTimeLimit;

const std::filesystem::path kCorpusDir =
    std::filesystem::path(ICEDEM_SOURCE_DIR) / "tests/bad_inputs";

/// One corpus entry: `icedem <command> <dir>/<input> <args...>` (see corpus.json's "format").
struct Entry {
  std::string name;
  std::string command;
  std::string input;
  std::vector<std::string> args;
  int exit_code = 2;
  std::string message;
  std::string known_failure;
};

/// gtest prints the entry by name, not as bytes.
void PrintTo(const Entry& e, std::ostream* os) {
  *os << e.name;
}

std::vector<Entry> loadCorpus() {
  std::ifstream in(kCorpusDir / "corpus.json");
  if (!in) return {};
  const auto j = nlohmann::json::parse(in);
  std::vector<Entry> entries;
  for (const auto& e : j.at("entries")) {
    Entry x;
    x.name = e.at("name").get<std::string>();
    x.command = e.at("command").get<std::string>();
    x.input = e.at("input").get<std::string>();
    if (e.contains("args")) x.args = e.at("args").get<std::vector<std::string>>();
    x.exit_code = e.at("exit").get<int>();
    x.message = e.at("message").get<std::string>();
    if (e.contains("known_failure")) x.known_failure = e.at("known_failure").get<std::string>();
    entries.push_back(std::move(x));
  }
  return entries;
}

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
  for (auto p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) {
    s.replace(p, from.size(), to);
  }
  return s;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

struct ChildResult {
  bool timed_out = false;
  int status = 0;
  double seconds = 0.0;      ///< wall
  double cpu_seconds = 0.0;  ///< user + system of the child
  std::string err;
};

/// Runs `argv` with stdout to /dev/null and stderr to `err_file`; SIGKILL after `limit` s.
ChildResult runChild(std::vector<std::string> argv, const std::filesystem::path& err_file,
                     double limit) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  ChildResult r;
  pid_t pid = 0;
  const auto start = std::chrono::steady_clock::now();
  const int rc = posix_spawn(&pid, cargv[0], &actions, nullptr, cargv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  EXPECT_EQ(rc, 0) << "posix_spawn " << argv[0];
  if (rc != 0) return r;
  for (;;) {
    rusage ru{};
    const pid_t w = wait4(pid, &r.status, WNOHANG, &ru);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (w == pid) {
      r.cpu_seconds = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                      1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
      break;
    }
    if (r.seconds > limit) {
      kill(pid, SIGKILL);
      waitpid(pid, &r.status, 0);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::ifstream in(err_file, std::ios::binary);
  r.err.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return r;
}

class BadInput : public ::testing::TestWithParam<Entry> {};

TEST_P(BadInput, FailsCleanlyAndNamesTheProblem) {
  const Entry& e = GetParam();
  if (!e.known_failure.empty()) GTEST_SKIP() << "known failure: " << e.known_failure;
  ScratchDir scratch;
  const auto out = scratch / "out";
  const auto expand = [&](const std::string& s) {
    return replaceAll(replaceAll(s, "{dir}", kCorpusDir.string()), "{out}", out.string());
  };
  // "calibrate flexural" is a command and its first argument.
  std::vector<std::string> argv = {ICEDEM_BINARY};
  std::istringstream words(e.command);
  for (std::string w; words >> w;) argv.push_back(w);
  argv.push_back(expand("{dir}/" + e.input));
  for (const auto& a : e.args) argv.push_back(expand(a));
  if (e.command == "run" && std::find(argv.begin(), argv.end(), "-o") == argv.end()) {
    argv.insert(argv.end(), {"-o", out.string()});
  }
  if (e.command == "run") argv.insert(argv.end(), {"--threads", "1"});
  std::ostringstream cmd;
  for (const auto& a : argv) cmd << a << ' ';
  SCOPED_TRACE(cmd.str());

  const ChildResult r = runChild(argv, scratch / "stderr.txt", kWallLimit);
  ASSERT_FALSE(r.timed_out) << "killed after " << kWallLimit << " s; stderr:\n" << r.err;
  ASSERT_FALSE(WIFSIGNALED(r.status)) << "died from signal " << WTERMSIG(r.status) << "; stderr:\n"
                                      << r.err;
  ASSERT_TRUE(WIFEXITED(r.status));
  EXPECT_EQ(WEXITSTATUS(r.status), e.exit_code) << "stderr:\n" << r.err;
  EXPECT_NE(lower(r.err).find(lower(e.message)), std::string::npos)
      << "the message does not contain \"" << e.message << "\"; stderr:\n"
      << r.err;
  for (const char* report : {"AddressSanitizer", "LeakSanitizer", "runtime error:"}) {
    EXPECT_EQ(r.err.find(report), std::string::npos) << "sanitizer report:\n" << r.err;
  }
  EXPECT_LE(r.cpu_seconds, kTimeLimit) << "CPU seconds (wall " << r.seconds << " s)";
  std::cerr << "[measured] " << e.name << ": exit " << WEXITSTATUS(r.status) << " in "
            << static_cast<int>(r.cpu_seconds * 1e3) << " ms CPU, "
            << static_cast<int>(r.seconds * 1e3) << " ms wall\n";
}

std::string entryName(const ::testing::TestParamInfo<Entry>& info) {
  std::string n = info.param.name;
  for (char& c : n) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return n;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, ::testing::ValuesIn(loadCorpus()), entryName);

/// The harness itself can fail: a hang is killed at the limit, a signal death is seen.
TEST(BadInputHarness, KillsAHangAndSeesASignalDeath) {
  ScratchDir scratch;
  const ChildResult hang = runChild({"/bin/sleep", "5"}, scratch / "err.txt", 0.2);
  EXPECT_TRUE(hang.timed_out);
  EXPECT_LT(hang.seconds, 2.0);
  const ChildResult crash = runChild({"/bin/sh", "-c", "kill -SEGV $$"}, scratch / "err.txt", 5.0);
  EXPECT_FALSE(crash.timed_out);
  ASSERT_TRUE(WIFSIGNALED(crash.status));
  EXPECT_EQ(WTERMSIG(crash.status), SIGSEGV);
  const ChildResult err =
      runChild({"/bin/sh", "-c", "echo oops >&2; exit 2"}, scratch / "err.txt", 5.0);
  ASSERT_TRUE(WIFEXITED(err.status));
  EXPECT_EQ(WEXITSTATUS(err.status), 2);
  EXPECT_EQ(err.err, "oops\n");
}

/// The corpus itself: at least 30 entries, unique names, every input file present.
TEST(BadInputCorpus, HasAtLeastThirtyEntriesWithExistingInputs) {
  const auto entries = loadCorpus();
  ASSERT_GE(entries.size(), 30u) << (kCorpusDir / "corpus.json");
  std::vector<std::string> names;
  for (const auto& e : entries) {
    names.push_back(e.name);
    const std::string verb = e.command.substr(0, e.command.find(' '));
    EXPECT_TRUE(verb == "run" || verb == "check" || verb == "hull" || verb == "calibrate" ||
                verb == "bench" || verb == "sweep")
        << e.name;
    EXPECT_TRUE(e.exit_code == 2 || e.exit_code == 3) << e.name;
    EXPECT_FALSE(e.message.empty()) << e.name;
    if (e.input.find("no_such") == std::string::npos) {
      EXPECT_TRUE(std::filesystem::exists(kCorpusDir / e.input)) << e.name << ": " << e.input;
    }
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(std::adjacent_find(names.begin(), names.end()), names.end()) << "duplicate name";
}

}  // namespace
}  // namespace icedem::app
