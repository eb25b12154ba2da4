// objscan dataset init | import-redwood | add | set | list | runs | stats | check
#include <filesystem>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "dataset_cli.h"
#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/dataset/catalog.h"
#include "objscan/dataset/check.h"
#include "objscan/dataset/facts.h"
#include "objscan/dataset/redwood_import.h"
#include "objscan/dataset/schema.h"
#include "objscan/dataset/stats.h"
#include "subcommands.h"

namespace objscan::cli::dataset_cli {

namespace ds = objscan::dataset;
using nlohmann::json;

namespace {

void add_init(CLI::App& parent) {
  auto* sub = parent.add_subcommand("init", "create a dataset folder with an empty catalog");
  auto dir = std::make_shared<std::string>();
  sub->add_option("dir", *dir, "the dataset folder")->required();
  sub->callback([dir] {
    const bool existed = std::filesystem::exists(std::filesystem::path(*dir) / ds::kCatalogFileName);
    auto c = ds::Catalog::create(*dir);
    fmt::print("{} {} (schema v{})\n", existed ? "opened existing catalog" : "created catalog",
               c.file().string(), c.schema_version());
  });
}

void add_import(CLI::App& parent) {
  auto* sub = parent.add_subcommand("import-redwood", "import the Redwood metadata (rgbds.json, categories.json, meshes.json)");
  auto meta = std::make_shared<std::string>();
  auto dir = std::make_shared<std::string>();
  sub->add_option("meta_dir", *meta, "folder with the three JSON files")->required();
  add_dataset_option(*sub, *dir);
  sub->callback([meta, dir] {
    auto c = ds::Catalog::open(*dir);
    const auto n = ds::import_redwood(c, *meta);
    fmt::print("imported {} ids: {} RGB-D scans, {} categories, {} categorised ({} of them without "
               "an RGB-D scan in rgbds.json), {} released models\n",
               n.ids, n.rgbd_scans, n.categories, n.categorised, n.categorised_without_rgbd, n.meshes);
  });
}

struct AddArgs {
  std::vector<std::string> scans;
  std::string dir, id, category, mode = "unknown";
  bool create_category = false, no_facts = false;
};

void add_add(CLI::App& parent) {
  auto* sub = parent.add_subcommand("add", "register local scans (any format objscan reads) with their facts");
  auto a = std::make_shared<AddArgs>();
  sub->add_option("scans", a->scans, "scan zips or folders")->required();
  add_dataset_option(*sub, a->dir);
  sub->add_option("--id", a->id, "the scan id (one scan only; default: file stem or folder name)");
  sub->add_option("--category", a->category, "the scans' category (must exist, or --create-category)");
  sub->add_option("--mode", a->mode, "stationary, handheld or unknown")->capture_default_str();
  sub->add_flag("--create-category", a->create_category, "create the category if it is new");
  sub->add_flag("--no-facts", a->no_facts, "do not read the scans (record path, size and hash only)");
  sub->callback([a] {
    require(a->id.empty() || a->scans.size() == 1, "--id names one scan; {} given", a->scans.size());
    auto c = ds::Catalog::open(a->dir);
    ds::AddOptions o;
    if (!a->id.empty()) o.id = a->id;
    if (!a->category.empty()) o.category = a->category;
    o.mode = ds::parse_mode(a->mode);
    o.create_category = a->create_category;
    o.read_facts = !a->no_facts;
    for (const auto& p : a->scans) {
      const auto s = ds::add_local_scan(c, p, o);
      fmt::print("{}  {} frames  {}x{}  {:.1f} s  {}\n", s.id, s.frames.value_or(0), s.width.value_or(0),
                 s.height.value_or(0), s.duration_s.value_or(0.0), s.category.value_or("-"));
    }
  });
}

struct SetArgs {
  std::vector<std::string> ids;
  std::string dir, category, mode;
};

void add_set(CLI::App& parent) {
  auto* sub = parent.add_subcommand("set", "change the category or mode of catalogued scans");
  auto a = std::make_shared<SetArgs>();
  sub->add_option("ids", a->ids, "scan ids")->required();
  add_dataset_option(*sub, a->dir);
  sub->add_option("--category", a->category, "new category (must exist)");
  sub->add_option("--mode", a->mode, "stationary, handheld or unknown");
  sub->callback([a] {
    require(!a->category.empty() || !a->mode.empty(), "give --category and/or --mode");
    auto c = ds::Catalog::open(a->dir);
    ds::sql::Transaction tx(c.db());
    for (const auto& id : a->ids) {
      auto s = c.find_scan(id);
      require(s.has_value(), "{}: no scan '{}' in this catalog", c.file().string(), id);
      if (!a->category.empty()) s->category = a->category;
      if (!a->mode.empty()) s->mode = ds::parse_mode(a->mode);
      c.put_scan(*s);
    }
    tx.commit();
    fmt::print("updated {} scans\n", a->ids.size());
  });
}

struct ListArgs {
  std::string dir, status, run;
  std::vector<std::string> categories, ids;
  bool json = false, local = false;
};

json scan_json(const ds::ScanRecord& s) {
  auto opt = [](const auto& v) { return v ? json(*v) : json(nullptr); };
  return {{"id", s.id}, {"category", opt(s.category)}, {"mode", std::string(ds::to_string(s.mode))},
          {"path", opt(s.path)}, {"frames", opt(s.frames)}, {"duration_s", opt(s.duration_s)},
          {"width", opt(s.width)}, {"height", opt(s.height)}, {"size_bytes", opt(s.size_bytes)},
          {"content_hash", opt(s.content_hash)}, {"has_rgbd", s.has_rgbd}, {"has_mesh", s.has_mesh},
          {"source", s.source}, {"added", s.added}};
}

void add_list(CLI::App& parent) {
  auto* sub = parent.add_subcommand("list", "list scans, filtered by category and by status in a run");
  auto a = std::make_shared<ListArgs>();
  add_dataset_option(*sub, a->dir);
  sub->add_option("--category", a->categories, "only this category (repeatable)");
  sub->add_option("--id", a->ids, "only this id (repeatable)");
  sub->add_option("--status", a->status, "only scans with this status in the run: success, lost, failed, rejected, pending");
  sub->add_option("--run", a->run, "the run --status refers to (default: the latest)");
  sub->add_flag("--local", a->local, "only scans with local data");
  sub->add_flag("--json", a->json, "print a JSON array");
  sub->callback([a] {
    auto c = ds::Catalog::open(a->dir);
    ds::ScanFilter f;
    f.categories = a->categories;
    f.ids = a->ids;
    if (!a->status.empty()) f.status = a->status;
    if (!a->run.empty()) f.run = a->run;
    f.local_only = a->local;
    const auto scans = c.scans(f);
    if (a->json) {
      json arr = json::array();
      for (const auto& s : scans) arr.push_back(scan_json(s));
      fmt::print("{}\n", arr.dump(1));
      return;
    }
    for (const auto& s : scans)
      fmt::print("{}\t{}\t{}\t{}\t{}\n", s.id, s.category.value_or("-"), ds::to_string(s.mode),
                 s.frames ? std::to_string(*s.frames) : "-", s.path.value_or(s.has_rgbd ? "-" : "(no RGB-D)"));
    fmt::print(stderr, "{} scans\n", scans.size());
  });
}

void add_runs(CLI::App& parent) {
  auto* sub = parent.add_subcommand("runs", "list the batch runs of the catalog");
  auto dir = std::make_shared<std::string>();
  add_dataset_option(*sub, *dir);
  sub->callback([dir] {
    auto c = ds::Catalog::open(*dir);
    for (const auto& r : c.runs()) {
      const auto results = c.results(r.id);
      fmt::print("{}\t{}\tstarted {}\t{} results\t{}{}\n", r.name, r.pipeline, r.started, results.size(),
                 r.output_dir, r.slurm_jobs.empty() ? "" : "\tslurm " + r.slurm_jobs);
    }
  });
}

struct StatsArgs {
  std::string dir, plot;
  bool json = false;
  std::size_t top = 20;
};

void add_stats(CLI::App& parent) {
  auto* sub = parent.add_subcommand("stats", "statistics: scans, categories, frames, hours, h-index, top categories");
  auto a = std::make_shared<StatsArgs>();
  add_dataset_option(*sub, a->dir);
  sub->add_flag("--json", a->json, "print JSON");
  sub->add_option("--plot", a->plot, "write an SVG bar chart of the top categories (stationary/handheld)");
  sub->add_option("--top", a->top, "how many categories to list and plot")->capture_default_str();
  sub->callback([a] {
    auto c = ds::Catalog::open(a->dir);
    const auto s = ds::compute_stats(c);
    if (a->json) fmt::print("{}\n", ds::to_json(s, a->top).dump(2));
    else fmt::print("{}", ds::to_text(s, a->top));
    if (!a->plot.empty()) {
      write_file_atomic(a->plot, ds::category_chart_svg(s.by_category, a->top));
      fmt::print(stderr, "wrote {}\n", a->plot);
    }
  });
}

json check_json(const ds::CatalogCheck& k) {
  return {{"file", k.file.string()},
          {"sound", k.sound()},
          {"damage", k.damage},
          {"schema_version", k.schema_version},
          {"scans", k.scans},
          {"scans_with_data", k.scans_with_data},
          {"scans_data_missing", k.scans_data_missing},
          {"results", k.results},
          {"results_folder_missing", k.results_folder_missing},
          {"examples", k.examples}};
}

void add_check(CLI::App& parent) {
  auto* sub = parent.add_subcommand("check", "check that the catalog file is sound and matches the files it lists");
  auto dir = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  add_dataset_option(*sub, *dir);
  sub->add_flag("--json", *as_json, "print the findings as JSON");
  sub->callback([dir, as_json] {
    const ds::CatalogCheck k = ds::check_catalog(*dir);
    if (*as_json) {
      fmt::print("{}\n", check_json(k).dump(2));
    } else if (k.sound()) {
      fmt::print(
          "{}: sound (schema v{}): {} scans ({} with local data, {} of them missing), {} results ({} "
          "folders missing)\n",
          k.file.string(), k.schema_version, k.scans, k.scans_with_data, k.scans_data_missing, k.results,
          k.results_folder_missing);
      for (const auto& e : k.examples) fmt::print("  {}\n", e);
    }
    if (!k.sound()) {
      if (!*as_json)
        for (const auto& d : k.damage) fmt::print("  damaged: {}\n", d);
      throw ExitWith{1, fmt::format("error: {}: the catalog is damaged ({} of SQLite's findings above); restore "
                                    "it from a copy",
                                    k.file.string(), k.damage.size())};
    }
  });
}

}  // namespace

void add_catalog_commands(CLI::App& dataset) {
  add_check(dataset);
  add_init(dataset);
  add_import(dataset);
  add_add(dataset);
  add_set(dataset);
  add_list(dataset);
  add_runs(dataset);
  add_stats(dataset);
}

}  // namespace objscan::cli::dataset_cli
