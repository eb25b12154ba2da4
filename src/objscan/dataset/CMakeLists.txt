# dataset: the catalog (SQLite), Redwood import, statistics, download (libcurl),
# screening, batch reconstruction (local pool, SLURM arrays) and reports.
find_package(SQLite3 REQUIRED)
find_package(CURL REQUIRED)
objscan_library(dataset
  SOURCES
    batch.cpp catalog.cpp check.cpp download.cpp job.cpp plot_svg.cpp process.cpp records.cpp
    redwood_import.cpp report.cpp schema.cpp slurm.cpp sqlite.cpp stats.cpp util.cpp worker.cpp
    facts.cpp screen.cpp
  PUBLIC_DEPS objscan::core SQLite::SQLite3 nlohmann_json::nlohmann_json
  PRIVATE_DEPS objscan::io objscan::segment CURL::libcurl PkgConfig::LIBZIP)
