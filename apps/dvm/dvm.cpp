// The `dvm` dispatcher: `dvm <command> …` runs the program `dvm-<command>` that sits beside
// this one (git-style), so every command links only the libraries it uses. `dvm help`
// answers from the table below without starting anything else.

#include <limits.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace {

struct Command {
  const char* name;
  const char* summary;
};

constexpr Command kCommands[] = {
    {"synth", "synthesise mouth-parameter curves from a model and labels or pinyin"},
    {"model", "write the built-in model, or validate and summarise a model file"},
    {"plot", "draw dominance and parameter curves (and a measured track) as a PNG"},
    {"segment", "cut a recording's audio into syllables and initial/final parts"},
    {"render", "render a speaking mouth with known truth to video"},
    {"render-corpus", "render a training corpus from a syllable list and a reference model"},
    {"track", "track the lips in a video, pipe or camera"},
    {"train", "learn a model from a corpus manifest"},
    {"eval", "compare a model's curves with tracked recordings"},
    {"batch", "retrain in batch with a content-addressed cache"},
};

std::string SelfDirectory() {
  char buffer[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
  if (n <= 0) return ".";
  buffer[n] = '\0';
  std::string path(buffer);
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

std::string ProgramFor(const std::string& directory, const std::string& command) {
  return directory + "/dvm-" + command;
}

bool IsExecutable(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && access(path.c_str(), X_OK) == 0;
}

void PrintHelp(FILE* out, const std::string& directory) {
  std::fprintf(out,
               "dvm %s — dynamic viseme models of Mandarin speech (DB-DVM)\n\n"
               "usage: dvm <command> [options]      dvm <command> --help\n\n"
               "commands:\n",
               DVM_VERSION);
  for (const Command& c : kCommands) {
    if (IsExecutable(ProgramFor(directory, c.name))) {
      std::fprintf(out, "  %-15s %s\n", c.name, c.summary);
    }
  }
  std::fprintf(out,
               "\nExit status: 0 success, 2 usage error, 1 any other failure.\n"
               "Times are in milliseconds; model values in units of the neutral mouth "
               "width (MW0).\n");
}

}  // namespace

int main(int argc, char** argv) {
  const std::string directory = SelfDirectory();
  if (argc < 2) {
    PrintHelp(stderr, directory);
    return 2;
  }
  std::string command = argv[1];
  std::vector<char*> args;
  if (command == "help" || command == "--help" || command == "-h") {
    if (argc < 3) {
      PrintHelp(stdout, directory);
      return 0;
    }
    command = argv[2];
    args = {argv[2], const_cast<char*>("--help")};
  } else if (command == "--version" || command == "version") {
    std::printf("dvm %s\n", DVM_VERSION);
    return 0;
  } else {
    for (int i = 1; i < argc; ++i) args.push_back(argv[i]);
  }

  const std::string program = ProgramFor(directory, command);
  if (!IsExecutable(program)) {
    std::fprintf(stderr, "dvm: '%s' is not a dvm command (see dvm help)\n", command.c_str());
    return 2;
  }
  std::string display = "dvm-" + command;
  args[0] = display.data();
  args.push_back(nullptr);
  execv(program.c_str(), args.data());
  std::fprintf(stderr, "dvm: cannot run %s: %s\n", program.c_str(), std::strerror(errno));
  return 1;
}
