# commands: the subcommands as library calls, for the CLI (apps/objscan) and
# the Python module (python/): each command's options as one table
# (option_table.h) with the library's defaults, and the command itself.
objscan_library(commands
  SOURCES option_table.cpp scan.cpp reconstruct.cpp integrate.cpp evaluate.cpp
  PUBLIC_DEPS objscan::hifi objscan::pipeline objscan::segment objscan::eval objscan::io objscan::tsdf nlohmann_json::nlohmann_json
  PRIVATE_DEPS fmt::fmt)
target_compile_definitions(objscan_commands PRIVATE OBJSCAN_VERSION="${PROJECT_VERSION}")
