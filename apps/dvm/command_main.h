#pragma once
// The frame every `dvm-<command>` program runs in: argument parsing with CLI11, one
// try/catch that prints the nested error chain, and the exit codes of SPEC §3
// (0 success, 2 usage error, 1 any other failure).
//
//   int main(int argc, char** argv) {
//     SynthOptions options;
//     return dvm::app::RunCommand(argc, argv, "synth", "Synthesise curves …",
//         [&](CLI::App& app) { app.add_option("--model", options.model_path)->required(); },
//         [&] { /* one library call, write the output */ });
//   }

#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <string>

namespace dvm::app {

// Thrown by a command for a usage mistake found after parsing (conflicting options …).
struct UsageError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

int RunCommand(int argc, char** argv, const std::string& name, const std::string& summary,
               const std::function<void(CLI::App&)>& declare,
               const std::function<void()>& run);

// True when stderr is a terminal (progress lines are drawn only then).
bool StderrIsTerminal();

}  // namespace dvm::app
