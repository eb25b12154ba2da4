#include "objscan/site/pages.h"

#include <algorithm>

#include <fmt/format.h>

#include "objscan/site/html.h"

namespace objscan::site {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kUncategorised = "(uncategorised)";

std::string category_label(const std::string& c) { return c.empty() ? kUncategorised : c; }

std::string percent(double share) { return fmt::format("{:.1f}%", 100.0 * share); }

// The status and verdict of a scan as a short badge.
std::string badge(const SiteScan& s) {
  if (!s.result) return "<span class=\"badge none\">not run</span>";
  const dataset::ResultRecord& r = *s.result;
  std::string out = fmt::format("<span class=\"badge {0}\">{0}</span>", dataset::to_string(r.status));
  if (r.verdict)
    out += fmt::format(" <span class=\"badge {0}\" data-verdict=\"{0}\">{0} {1:.2f}</span>", *r.verdict,
                       r.score.value_or(0.0));
  return out;
}

std::string thumbnail_img(const PageContext& c, const SiteScan& s, const std::string& root, int size) {
  if (!c.thumbnails.count(s.scan.id)) return "<span class=\"nothumb\"></span>";
  return fmt::format(
      "<img class=\"thumb\" src=\"{}thumbs/{}.png\" width=\"{}\" height=\"{}\" alt=\"{}\" loading=\"lazy\">", root,
      escape(file_name(s.scan.id)), size, size, escape(s.scan.id));
}

// A link from a page in scans/ to a file outside the site, relative to it (file:// and a server of a common root).
std::string outside_link(const PageContext& c, const fs::path& target) {
  std::error_code ec;
  const fs::path rel = fs::relative(fs::absolute(target, ec), c.site_dir / "scans", ec);
  return rel.empty() ? fs::absolute(target, ec).generic_string() : rel.generic_string();
}

std::string counts_table(const PageContext& c) {
  const dataset::DatasetStats& s = c.data.stats;
  std::string out = "<table class=\"counts\">\n";
  const auto row = [&](const char* id, const char* label, auto value) {
    out += fmt::format("<tr><th>{}</th><td id=\"{}\">{}</td></tr>\n", label, id, value);
  };
  row("count-ids", "scan ids", s.ids);
  row("count-scans", "RGB-D scans", s.scans);
  row("count-categories", "categories", s.categories);
  row("count-categorised", "categorised ids", s.categorised);
  row("count-meshes", "released models", s.meshes);
  row("count-local", "scans on disk", s.local);
  row("h-index", "category h-index", s.h_index);
  row("count-modes", "stationary / handheld / unknown",
      fmt::format("{} / {} / {}", s.stationary, s.handheld, s.unknown_mode));
  if (c.data.report) {
    const dataset::ReportRow& t = c.data.report->total;
    row("count-reconstructed", "reconstructed",
        fmt::format("{} of {} ({})", t.reconstructed, t.sequences, percent(t.success_rate())));
    row("count-selected", "selected by inspection", t.inspected ? fmt::format("{}", t.selected) : std::string("-"));
  }
  return out + "</table>\n";
}

std::string table1(const PageContext& c) {
  if (!c.data.report) return {};
  const dataset::RunReport& r = *c.data.report;
  std::string out = fmt::format(
      "<h2>Table 1: run {} (pipeline {})</h2>\n<table class=\"table1\">\n<tr><th>category</th><th>sequences</th>"
      "<th>reconstructed</th><th>success rate</th><th>selected</th><th>selection rate</th><th>lost</th>"
      "<th>failed</th><th>rejected</th></tr>\n",
      escape(r.run.name), escape(r.run.pipeline));
  const auto line = [&](const dataset::ReportRow& row, bool total) {
    std::string name = escape(row.category);
    if (!total) {
      const std::string key = row.category == kUncategorised ? std::string() : row.category;
      if (const auto it = c.slugs.find(key); it != c.slugs.end())
        name = fmt::format("<a href=\"categories/{}.html\">{}</a>", it->second, name);
    }
    out += fmt::format(
        "<tr{}><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
        "<td>{}</td></tr>\n",
        total ? " class=\"total\"" : "", name, row.sequences, row.reconstructed, percent(row.success_rate()),
        row.inspected ? fmt::format("{}", row.selected) : "-", row.inspected ? percent(row.selection_rate()) : "-",
        row.lost, row.failed, row.rejected);
  };
  for (const auto& row : r.rows) line(row, false);
  line(r.total, true);
  return out + "</table>\n";
}

std::string gallery(const PageContext& c) {
  std::string items;
  std::size_t n = 0;
  for (const SiteScan& s : c.data.scans) {
    if (n >= c.options.gallery) break;
    if (!s.result || s.result->verdict != "accept" || !c.thumbnails.count(s.scan.id)) continue;
    items += fmt::format("<a class=\"tile\" href=\"scans/{}.html\">{}<span>{}</span></a>\n",
                         escape(file_name(s.scan.id)), thumbnail_img(c, s, "", 160), escape(s.scan.id));
    ++n;
  }
  if (items.empty()) return {};
  return "<h2>Reconstructed objects (accepted by inspection)</h2>\n<div class=\"gallery\">\n" + items + "</div>\n";
}

}  // namespace

std::string index_page(const PageContext& c) {
  std::string body = "<h1>Object scans</h1>\n" + counts_table(c);
  body += "<h2>Scans per category (Fig. 3)</h2>\n<div class=\"chart\">\n" +
          dataset::category_chart_svg(c.data.stats.by_category, c.options.chart_categories) + "</div>\n";
  body += table1(c);
  body += gallery(c);
  body += "<h2>Categories</h2>\n<ul class=\"categories\">\n";
  for (const auto& [category, indices] : c.data.by_category)
    body += fmt::format("<li><a class=\"category\" href=\"categories/{}.html\">{}</a> <span>{}</span></li>\n",
                        c.slugs.at(category), escape(category_label(category)), indices.size());
  body += "</ul>\n";
  return page("Object scans", "", body);
}

std::string category_page(const PageContext& c, const std::string& category) {
  const std::vector<std::size_t>& indices = c.data.by_category.at(category);
  std::size_t reconstructed = 0, selected = 0;
  for (const std::size_t i : indices) {
    const SiteScan& s = c.data.scans[i];
    reconstructed += s.result && s.result->status == dataset::Status::success ? 1 : 0;
    selected += s.result && s.result->verdict == "accept" ? 1 : 0;
  }
  std::string body = fmt::format(
      "<h1>{}</h1>\n<p><span id=\"count-scans\">{}</span> scans, <span id=\"count-reconstructed\">{}</span> "
      "reconstructed, <span id=\"count-selected\">{}</span> selected.</p>\n<table class=\"scans\">\n"
      "<tr><th></th><th>scan</th><th>frames</th><th>seconds</th><th>mode</th><th>screening</th><th>result</th></tr>\n",
      escape(category_label(category)), indices.size(), reconstructed, selected);
  for (const std::size_t i : indices) {
    const SiteScan& s = c.data.scans[i];
    const dataset::ScanRecord& r = s.scan;
    body += fmt::format(
        "<tr class=\"scan\"><td>{}</td><td><a href=\"../scans/{}.html\">{}</a></td><td>{}</td><td>{}</td><td>{}</td>"
        "<td>{}</td><td>{}</td></tr>\n",
        thumbnail_img(c, s, "../", 64), escape(file_name(r.id)), escape(r.id),
        r.frames ? fmt::format("{}", *r.frames) : "-", r.duration_s ? fmt::format("{:.1f}", *r.duration_s) : "-",
        dataset::to_string(r.mode), s.screening ? (s.screening->passed ? "passed" : "flagged") : "-", badge(s));
  }
  body += "</table>\n";
  return page(category_label(category), "../", body);
}

namespace {

std::string metadata(const PageContext& c, const SiteScan& s) {
  const dataset::ScanRecord& r = s.scan;
  std::string out = "<h2>Scan</h2>\n<dl class=\"meta\">\n";
  const auto item = [&](const char* k, const std::string& v) { out += fmt::format("<dt>{}</dt><dd>{}</dd>\n", k, v); };
  const std::string cat = r.category.value_or("");
  item("category",
       fmt::format("<a href=\"../categories/{}.html\">{}</a>", c.slugs.at(cat), escape(category_label(cat))));
  item("mode", std::string(dataset::to_string(r.mode)));
  item("frames", r.frames ? fmt::format("{}", *r.frames) : "-");
  item("duration", r.duration_s ? fmt::format("{:.1f} s", *r.duration_s) : "-");
  item("resolution", r.width && r.height ? fmt::format("{} x {}", *r.width, *r.height) : "-");
  item("size", r.size_bytes ? human_bytes(static_cast<std::uintmax_t>(*r.size_bytes)) : "-");
  item("RGB-D sequence", r.has_rgbd ? "yes" : "no (only the category lists it)");
  std::string links;
  if (r.source == "redwood" && r.has_rgbd)
    links += fmt::format("<a class=\"download\" href=\"{}/rgbd/{}.zip\">RGB-D zip</a> ", c.base_url, escape(r.id));
  if (r.source == "redwood" && r.has_mesh)
    links += fmt::format("<a class=\"download\" href=\"{}/mesh/{}.ply\">released model</a> ", c.base_url, escape(r.id));
  if (r.path) links += fmt::format("<a class=\"local\" href=\"{}\">local data</a> ", escape(outside_link(c, *r.path)));
  item("data", links.empty() ? "-" : links);
  return out + "</dl>\n";
}

std::string screening(const SiteScan& s) {
  if (!s.screening) return "<h2>Screening</h2>\n<p>not screened</p>\n";
  std::string out = fmt::format("<h2>Screening</h2>\n<p class=\"{0}\">{0} ({1})</p>\n",
                                s.screening->passed ? "passed" : "flagged", escape(s.screening->screened));
  if (!s.screening->reasons.empty()) {
    out += "<ul>\n";
    for (const std::string& x : s.screening->reasons) out += "<li>" + escape(x) + "</li>\n";
    out += "</ul>\n";
  }
  return out;
}

std::string checks_table(const json& inspection) {
  if (!inspection.is_object() || !inspection.contains("checks")) return {};
  std::string out = "<table class=\"checks\">\n<tr><th>check</th><th>value</th><th>limit</th><th></th></tr>\n";
  for (const json& k : inspection["checks"])
    out += fmt::format("<tr><td>{}</td><td>{:.3f}</td><td>{:.3f}</td><td>{}</td></tr>\n", escape(k.value("name", "")),
                       k.value("value", 0.0), k.value("limit", 0.0),
                       k.value("passed", false) ? "passed" : "<b>failed</b>");
  return out + "</table>\n";
}

std::string reconstruction(const PageContext& c, const SiteScan& s) {
  if (!s.result) return "<h2>Reconstruction</h2>\n<p>not reconstructed in this run</p>\n";
  const dataset::ResultRecord& r = *s.result;
  std::string out = fmt::format("<h2>Reconstruction</h2>\n<p id=\"status\">{} {}</p>\n", badge(s),
                                r.reason.empty() ? "" : escape(r.reason));
  out += fmt::format("<p>{:.1f} s, run {}</p>\n", r.seconds, escape(c.data.report ? c.data.report->run.name : ""));
  if (r.verdict) {
    out += fmt::format("<h3>Inspection: {} (score {:.2f})</h3>\n", escape(*r.verdict), r.score.value_or(0.0));
    if (!r.verdict_reasons.empty()) out += "<p class=\"reasons\">" + escape(r.verdict_reasons) + "</p>\n";
    if (s.inspection.is_object() && s.inspection.contains("summary"))
      out += "<p class=\"summary\">" + escape(s.inspection["summary"].get<std::string>()) + "</p>\n";
    out += checks_table(s.inspection);
  } else if (!r.verdict_reasons.empty()) {
    out += "<p>" + escape(r.verdict_reasons) + "</p>\n";
  }
  if (!s.mesh.empty())
    out += fmt::format("<p><a class=\"mesh\" href=\"{}\">full mesh ({})</a>{}</p>\n", escape(outside_link(c, s.mesh)),
                       escape(s.mesh.filename().string()),
                       c.models.count(s.scan.id)
                           ? fmt::format(" &middot; <a class=\"mesh\" href=\"../models/{}.ply\">web mesh</a>",
                                         escape(file_name(s.scan.id)))
                           : "");
  return out;
}

// The viewer's element: the model script and the view the thumbnail was taken from.
std::string viewer(const PageContext& c, const SiteScan& s) {
  if (!c.models.count(s.scan.id)) return {};
  std::string view;
  if (s.inspection.is_object() && s.inspection.contains("thumbnail") && s.inspection["thumbnail"].is_object()) {
    const json& t = s.inspection["thumbnail"];
    if (t.contains("eye") && t.contains("target") && t.contains("down"))
      view = fmt::format(" data-eye=\"{}\" data-target=\"{}\" data-down=\"{}\"", escape(t["eye"].dump()),
                         escape(t["target"].dump()), escape(t["down"].dump()));
  }
  return fmt::format(
      "<h2>Model</h2>\n<div class=\"viewer\" id=\"viewer\" data-id=\"{0}\" data-model=\"../models/{2}.js\"{1}>"
      "<p class=\"viewer-status\">loading the mesh...</p></div>\n<p class=\"hint\">drag to turn, scroll to zoom, "
      "right-drag to move</p>\n",
      escape(s.scan.id), view, escape(file_name(s.scan.id)));
}

}  // namespace

std::string scan_page(const PageContext& c, const SiteScan& s) {
  std::string body = fmt::format("<h1>Scan {}</h1>\n<div class=\"scan-top\">{}<div>\n", escape(s.scan.id),
                                 thumbnail_img(c, s, "../", 256));
  body += metadata(c, s) + "</div></div>\n" + screening(s) + reconstruction(c, s) + viewer(c, s);
  std::string head;
  if (c.models.count(s.scan.id))
    head =
        "<script src=\"../assets/three/three.min.js\"></script>\n"
        "<script src=\"../assets/three/PLYLoader.js\"></script>\n"
        "<script src=\"../assets/three/OrbitControls.js\"></script>\n"
        "<script src=\"../assets/viewer.js\"></script>\n";
  return page("Scan " + s.scan.id, "../", body, head);
}

}  // namespace objscan::site
