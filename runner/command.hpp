// Running a helper program (sbatch, squeue, scancel, dem-run --check-scenes) with an argv vector:
// no shell, so no value is ever interpreted as shell syntax.
#pragma once

#include <string>
#include <vector>

namespace gransweep::runner {

struct CommandResult {
  int exit_code = -1;  // the exit status; 128 + N when killed by signal N; -1: not started
  std::string out, err;
};

// Runs argv[0] (searched on PATH) with `input` as its stdin, waits for it, and returns
// what it wrote.
CommandResult run_command(const std::vector<std::string>& argv, const std::string& input = "");

}  // namespace gransweep::runner
