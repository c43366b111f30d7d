#pragma once
// Runs the fbm binary as a user would, for the command-line tests.
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace fbm::testing {

struct RunResult {
  int exit_code;    // -1 when the program did not exit (a signal: an abort or a crash)
  std::string out;  // stdout and stderr
};

// Runs a shell command line (stderr joined to stdout).
inline RunResult RunCommand(const std::string& command_line) {
  const std::string cmd = command_line + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

inline RunResult RunFbm(const std::string& args) { return RunCommand(std::string(FBM_BINARY) + " " + args); }

}  // namespace fbm::testing
