// Start-up is part of speed: every dvm run pays it. Times whole processes of `dvm help`
// and `dvm synth` of a short utterance (target: under 100 ms each), median of N runs; and
// `dvm track --help` and `dvm batch --help`, the loading of the video commands' libraries
// (OpenCV, FFmpeg: 150 and more shared libraries), which every tracked video's process pays.
//
//   build/bin/bench_startup [--runs N]

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

extern char** environ;

namespace {

std::string SelfDirectory() {
  char buffer[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
  if (n <= 0) return ".";
  buffer[n] = '\0';
  std::string path(buffer);
  return path.substr(0, path.rfind('/'));
}

double RunOnceMs(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  const auto start = std::chrono::steady_clock::now();
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) != 0) {
    std::fprintf(stderr, "cannot run %s\n", argv[0]);
    std::exit(1);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  posix_spawn_file_actions_destroy(&actions);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "%s failed\n", args[1].c_str());
    std::exit(1);
  }
  return ms;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 21;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--runs") == 0) runs = std::max(1, std::atoi(argv[i + 1]));
  }
  const std::string dvm = SelfDirectory() + "/dvm";
  char out_template[] = "/tmp/dvm-startup-XXXXXX";
  const int fd = mkstemp(out_template);
  if (fd >= 0) close(fd);
  const std::string out = std::string(out_template) + ".csv";
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"dvm help", {dvm, "help"}},
      {"dvm synth (2 syllables)", {dvm, "synth", "--pinyin", "ni3 hao3", "-o", out}},
      {"dvm synth --help", {dvm, "synth", "--help"}},
      {"dvm track --help", {dvm, "track", "--help"}},
      {"dvm batch --help", {dvm, "batch", "--help"}},
  };
  std::printf("start-up benchmark: whole processes, median and max of %d runs (target < 100 ms)\n", runs);
  std::printf("%-26s %10s %10s %14s\n", "command", "median ms", "max ms", "vs target");
  for (const auto& [name, args] : cases) {
    std::vector<double> ms;
    for (int r = 0; r < runs; ++r) ms.push_back(RunOnceMs(args));
    std::sort(ms.begin(), ms.end());
    const double median = ms[ms.size() / 2];
    std::printf("%-26s %10.2f %10.2f %13.1fx\n", name.c_str(), median, ms.back(), 100.0 / median);
  }
  unlink(out.c_str());
  unlink(out_template);
  return 0;
}
