// objscan: one binary, one subcommand per file (see subcommands.cpp).
// Errors become one line on stderr and a non-zero exit code:
//   1 = bad input or failure, 2 = bad command line, other = ExitWith.

#include <cstdio>
#include <exception>
#include <new>

#include <fmt/format.h>

#include "objscan/core/error.h"
#include "subcommands.h"
#include "version.h"

int main(int argc, char** argv) {
  CLI::App app{"objscan: RGB-D object scans to 3D models (Choi et al. 2016)", "objscan"};
  app.require_subcommand(1);
  app.set_version_flag("--version", objscan::cli::kVersion);
  for (const auto& s : objscan::cli::subcommands()) {
    CLI::App* sub = app.add_subcommand(std::string(s.name), std::string(s.summary));
    s.add(*sub);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help is not an error
  } catch (const objscan::cli::ExitWith& e) {
    if (!e.message.empty()) fmt::print(stderr, "objscan: {}\n", e.message);
    return e.code;
  } catch (const objscan::Error& e) {
    fmt::print(stderr, "objscan: error: {}\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    // (a memory limit such as `dataset batch --memory-limit`, or the machine's)
    fmt::print(stderr, "objscan: error: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "objscan: internal error: {}\n", e.what());
    return 1;
  }
  return 0;
}
