#include "command_main.h"

#include <unistd.h>

#include <exception>
#include <iostream>

namespace dvm::app {
namespace {

void PrintNested(const std::exception& e, int depth) {
  std::cerr << (depth == 0 ? "" : ": ") << e.what();
  try {
    std::rethrow_if_nested(e);
  } catch (const std::exception& inner) {
    PrintNested(inner, depth + 1);
  } catch (...) {
    std::cerr << ": unknown error";
  }
}

}  // namespace

bool StderrIsTerminal() { return isatty(STDERR_FILENO) == 1; }

int RunCommand(int argc, char** argv, const std::string& name, const std::string& summary,
               const std::function<void(CLI::App&)>& declare,
               const std::function<void()>& run) {
  CLI::App app{summary, "dvm " + name};
  app.get_formatter()->column_width(34);
  try {
    declare(app);
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::CallForAllHelp& e) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::CallForVersion& e) {
    std::cout << "dvm " << DVM_VERSION << "\n";
    return 0;
  } catch (const CLI::ParseError& e) {
    std::cerr << "dvm " << name << ": " << e.what() << " (see dvm " << name << " --help)\n";
    return 2;
  }
  try {
    run();
    return 0;
  } catch (const UsageError& e) {
    std::cerr << "dvm " << name << ": " << e.what() << " (see dvm " << name << " --help)\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dvm " << name << ": ";
    PrintNested(e, 0);
    std::cerr << "\n";
    return 1;
  }
}

}  // namespace dvm::app
