// `vrc`: the command-line front end of the volume ray-caster coprocessor.
#include <cstdio>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>

#include "host/core/atomic_file.h"
#include "host/cli/commands.h"
#include "host/core/error.h"

namespace {

// CLI11's own parse errors as one line on stderr.
std::string OneLineFailure(const CLI::App* app, const CLI::Error& e) {
  std::string name = app ? app->get_name() : "vrc";
  return name + ": " + e.what() + "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vrc: a volume ray-caster coprocessor, its RTL, model and renderers"};
  app.name("vrc");
  app.require_subcommand(1);
  app.failure_message(OneLineFailure);
  vrc::cli::RegisterGenerate(app);
  vrc::cli::RegisterImport(app);
  vrc::cli::RegisterInfo(app);
  vrc::cli::RegisterMap(app);
  vrc::cli::RegisterHistogram(app);
  vrc::cli::RegisterSheet(app);
  vrc::cli::RegisterRender(app);
  vrc::cli::RegisterCompare(app);
  vrc::cli::RegisterAnalyze(app);
  vrc::cli::RegisterBench(app);
  vrc::cli::RegisterServe(app);
  vrc::cli::RegisterExport(app);
  vrc::cli::GuardNumericOptions(app);
  // A save whose target is one of the command's own inputs is refused.
  vrc::host::EnableInputGuard(true);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const vrc::host::Error& e) {
    std::fprintf(stderr, "vrc: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "vrc: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vrc: %s\n", e.what());
    return 1;
  }
  return 0;
}
