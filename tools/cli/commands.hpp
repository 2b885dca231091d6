#pragma once
// The subcommands of `fluidbed` (docs/design.md §4). Each takes the tokens after its own words and
// returns the exit status: 0 success, 1 a failure while running, 2 bad input. They may also throw
// fluidbed::InputError (-> 2) or fluidbed::RunError (-> 1); main() prints the message.
#include <filesystem>
#include <string>
#include <vector>

namespace fluidbed::cli {

using Tokens = std::vector<std::string>;

int cmd_models(const Tokens& args);         // cmd_models.cpp
int cmd_check(const Tokens& args);          // cmd_check.cpp
int cmd_closure_eval(const Tokens& args);   // cmd_closure.cpp
int cmd_closure_bench(const Tokens& args);  // cmd_closure.cpp
int cmd_run(const Tokens& args);            // cmd_run.cpp
int cmd_bench_dem(const Tokens& args);      // cmd_bench_dem.cpp
int cmd_bench_coupled(const Tokens& args);  // cmd_bench_coupled.cpp
int cmd_mixing(const Tokens& args);         // cmd_mixing.cpp
int cmd_compare(const Tokens& args);        // cmd_compare.cpp
int cmd_stress(const Tokens& args);         // cmd_stress.cpp

//! This process's executable (/proc/self/exe), which the runs of a sweep use (cmd_compare.cpp).
std::filesystem::path fluidbed_executable();
//! tools/plots/plot_sweep.py on a sweep folder: 0 made, 1 failed, 3 skipped (no plot packages) (cmd_compare.cpp).
int sweep_plots(const std::filesystem::path& out);

}  // namespace fluidbed::cli
