// The subcommands of `vrc`, one group a file; main.cc registers them all.
#ifndef VRC_HOST_CLI_COMMANDS_H_
#define VRC_HOST_CLI_COMMANDS_H_

#include <CLI/CLI.hpp>

namespace vrc::cli {

void RegisterGenerate(CLI::App& app);  // generate, new
void RegisterImport(CLI::App& app);    // import, import raw
void RegisterInfo(CLI::App& app);      // info
void RegisterMap(CLI::App& app);       // map preset|from-csv|...
void RegisterHistogram(CLI::App& app);  // histogram
void RegisterSheet(CLI::App& app);      // sheet
void RegisterRender(CLI::App& app);    // render
void RegisterOrbit(CLI::App& app);     // orbit
void RegisterCompare(CLI::App& app);   // compare
void RegisterAnalyze(CLI::App& app);   // analyze
void RegisterBench(CLI::App& app);     // bench
void RegisterServe(CLI::App& app);     // serve
void RegisterExport(CLI::App& app);    // export
void RegisterRegress(CLI::App& app);   // regress
// Checks every INT, UINT and FLOAT option of `app` and its subcommands for
// wrapping, NaN and infinity, and the ranges of option_guard.cc's table.
void GuardNumericOptions(CLI::App& app);

}  // namespace vrc::cli

#endif  // VRC_HOST_CLI_COMMANDS_H_
