#include "objscan/dataset/report.h"

#include <algorithm>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "objscan/core/error.h"

namespace objscan::dataset {

ReportFormat parse_report_format(std::string_view s) {
  if (s == "md") return ReportFormat::md;
  if (s == "csv") return ReportFormat::csv;
  if (s == "json") return ReportFormat::json;
  if (s == "html") return ReportFormat::html;
  throw InvalidArgument(fmt::format("unknown report format '{}' (expected md, csv, json, html)", s));
}

namespace {

constexpr const char* kNoCategory = "(uncategorised)";

void add(ReportRow& row, const std::string& status, const std::optional<std::string>& verdict, std::int64_t n) {
  row.sequences += n;
  if (verdict) row.inspected += n;
  if (verdict == "accept") row.selected += n;
  if (status == "success") row.reconstructed += n;
  else if (status == "lost") row.lost += n;
  else if (status == "failed") row.failed += n;
  else if (status == "rejected") row.rejected += n;
}

std::vector<ReportRow> rows(Catalog& c, std::int64_t run_id, ReportRow& total) {
  sql::Stmt st(c.db(), R"(
SELECT coalesce(s.category, ''), r.status, r.verdict, count(*) FROM results r JOIN scans s ON s.id = r.scan_id
WHERE r.run_id = ? GROUP BY 1, 2, 3)");
  st.bind(1, run_id);
  std::vector<ReportRow> out;
  total.category = "total";
  while (st.step()) {
    const std::string cat = st.text(0).empty() ? kNoCategory : st.text(0);
    auto it = std::find_if(out.begin(), out.end(), [&](const ReportRow& r) { return r.category == cat; });
    if (it == out.end()) it = out.insert(out.end(), ReportRow{cat});
    add(*it, st.text(1), st.opt_text(2), st.i64(3));
    add(total, st.text(1), st.opt_text(2), st.i64(3));
  }
  std::sort(out.begin(), out.end(), [](const ReportRow& a, const ReportRow& b) {
    return a.sequences != b.sequences ? a.sequences > b.sequences : a.category < b.category;
  });
  return out;
}

std::vector<ReportRow> modes(Catalog& c, std::int64_t run_id) {
  sql::Stmt st(c.db(), R"(
SELECT s.mode, r.status, r.verdict, count(*) FROM results r JOIN scans s ON s.id = r.scan_id
WHERE r.run_id = ? GROUP BY 1, 2, 3)");
  st.bind(1, run_id);
  std::vector<ReportRow> out{ReportRow{"stationary"}, ReportRow{"handheld"}, ReportRow{"unknown"}};
  while (st.step()) {
    const std::string mode = st.text(0);
    auto it = std::find_if(out.begin(), out.end(), [&](const ReportRow& r) { return r.category == mode; });
    if (it == out.end()) it = out.end() - 1;  // not a known mode: unknown
    add(*it, st.text(1), st.opt_text(2), st.i64(3));
  }
  std::erase_if(out, [](const ReportRow& r) { return r.sequences == 0; });
  return out;
}

std::vector<FailureReason> failures(Catalog& c, std::int64_t run_id) {
  sql::Stmt st(c.db(), R"(
SELECT status, CASE WHEN instr(reason, char(10)) > 0 THEN substr(reason, 1, instr(reason, char(10)) - 1)
                    ELSE reason END AS first_line, count(*)
FROM results WHERE run_id = ? AND status != 'success'
GROUP BY 1, 2 ORDER BY 3 DESC, 1, 2)");
  st.bind(1, run_id);
  std::vector<FailureReason> out;
  while (st.step()) out.push_back({st.text(0), st.text(1), st.i64(2)});
  return out;
}

std::string percent(const ReportRow& r) { return fmt::format("{:.1f}%", 100.0 * r.success_rate()); }
// Selected and its rate, or "-" where no reconstruction of the row was inspected.
std::string selected(const ReportRow& r) { return r.inspected ? fmt::format("{}", r.selected) : "-"; }
std::string selection_percent(const ReportRow& r) {
  return r.inspected ? fmt::format("{:.1f}%", 100.0 * r.selection_rate()) : "-";
}
// A note under the table when some reconstructions were not inspected.
std::string inspection_note(const RunReport& r) {
  const std::int64_t missing = r.total.reconstructed - r.total.inspected;
  if (missing <= 0) return {};
  return fmt::format(
      "{} of {} reconstructions have no inspection verdict (run objscan inspect, or dataset batch "
      "without --no-inspect)",
      missing, r.total.reconstructed);
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char ch : s) {
    if (ch == '&') out += "&amp;";
    else if (ch == '<') out += "&lt;";
    else if (ch == '>') out += "&gt;";
    else out += ch;
  }
  return out;
}

std::string md_cell(const std::string& s) {
  std::string out;
  for (char ch : s) out += ch == '|' ? std::string("\\|") : std::string(1, ch);
  return out;
}

std::string markdown(const RunReport& r) {
  std::string out = fmt::format("Run '{}' (pipeline {}, started {})\n\n", r.run.name, r.run.pipeline, r.run.started);
  out +=
      "| category | sequences | reconstructed | success rate | lost | failed | rejected | selected | selection rate "
      "|\n";
  out += "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  auto line = [&](const ReportRow& row, bool bold) {
    const char* b = bold ? "**" : "";
    out += fmt::format("| {0}{1}{0} | {2} | {3} | {4} | {5} | {6} | {7} | {8} | {9} |\n", b, md_cell(row.category),
                       row.sequences, row.reconstructed, percent(row), row.lost, row.failed, row.rejected,
                       selected(row), selection_percent(row));
  };
  for (const auto& row : r.rows) line(row, false);
  line(r.total, true);
  if (const std::string note = inspection_note(r); !note.empty()) out += "\n" + note + "\n";
  if (!r.modes.empty()) {
    out +=
        "\n| mode | sequences | reconstructed | success rate | lost | failed | rejected | selected | selection rate "
        "|\n";
    out += "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const auto& row : r.modes) line(row, false);
  }
  if (!r.failures.empty()) {
    out += "\n| status | reason | scans |\n|---|---|---:|\n";
    for (const auto& f : r.failures) out += fmt::format("| {} | {} | {} |\n", f.status, md_cell(f.reason), f.count);
  }
  return out;
}

std::string csv(const RunReport& r) {
  std::string out =
      "category,sequences,reconstructed,success_rate,lost,failed,rejected,inspected,selected,selection_rate\n";
  auto line = [&](const ReportRow& row) {
    out += fmt::format("{},{},{},{:.4f},{},{},{},{},{},{:.4f}\n", csv_field(row.category), row.sequences,
                       row.reconstructed, row.success_rate(), row.lost, row.failed, row.rejected, row.inspected,
                       row.selected, row.selection_rate());
  };
  for (const auto& row : r.rows) line(row);
  line(r.total);
  return out;
}

nlohmann::json row_json(const ReportRow& row) {
  return {{"category", row.category},
          {"sequences", row.sequences},
          {"reconstructed", row.reconstructed},
          {"success_rate", row.success_rate()},
          {"lost", row.lost},
          {"failed", row.failed},
          {"rejected", row.rejected},
          {"inspected", row.inspected},
          {"selected", row.selected},
          {"selection_rate", row.selection_rate()}};
}

std::string json_text(const RunReport& r) {
  nlohmann::json j = {{"run", r.run.name}, {"pipeline", r.run.pipeline}, {"started", r.run.started},
                      {"total", row_json(r.total)}};
  auto& cats = j["categories"] = nlohmann::json::array();
  for (const auto& row : r.rows) cats.push_back(row_json(row));
  auto& modes = j["modes"] = nlohmann::json::array();
  for (const auto& row : r.modes) {
    nlohmann::json m = row_json(row);
    m["mode"] = m["category"];
    m.erase("category");
    modes.push_back(m);
  }
  auto& fails = j["failures"] = nlohmann::json::array();
  for (const auto& f : r.failures) fails.push_back({{"status", f.status}, {"reason", f.reason}, {"count", f.count}});
  return j.dump(2) + "\n";
}

std::string html(const RunReport& r) {
  std::string out = "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>objscan run " +
                    html_escape(r.run.name) + "</title></head><body>\n";
  out += fmt::format("<h1>Run {} (pipeline {})</h1>\n<table border=\"1\">\n", html_escape(r.run.name), r.run.pipeline);
  out +=
      "<tr><th>category</th><th>sequences</th><th>reconstructed</th><th>success rate</th>"
      "<th>lost</th><th>failed</th><th>rejected</th><th>selected</th><th>selection rate</th></tr>\n";
  auto line = [&](const ReportRow& row, const char* tag) {
    out += fmt::format(
        "<tr><{0}>{1}</{0}><td>{2}</td><td>{3}</td><td>{4}</td><td>{5}</td><td>{6}</td><td>{7}</td>"
        "<td>{8}</td><td>{9}</td></tr>\n",
        tag, html_escape(row.category), row.sequences, row.reconstructed, percent(row), row.lost, row.failed,
        row.rejected, selected(row), selection_percent(row));
  };
  for (const auto& row : r.rows) line(row, "td");
  line(r.total, "th");
  out += "</table>\n";
  if (!r.modes.empty()) {
    out +=
        "<h2>By mode</h2>\n<table border=\"1\">\n<tr><th>mode</th><th>sequences</th><th>reconstructed</th>"
        "<th>success rate</th><th>lost</th><th>failed</th><th>rejected</th><th>selected</th><th>selection rate</th>"
        "</tr>\n";
    for (const auto& row : r.modes) line(row, "td");
    out += "</table>\n";
  }
  if (const std::string note = inspection_note(r); !note.empty()) out += "<p>" + html_escape(note) + "</p>\n";
  if (!r.failures.empty()) {
    out += "<h2>Failure reasons</h2>\n<table border=\"1\">\n<tr><th>status</th><th>reason</th><th>scans</th></tr>\n";
    for (const auto& f : r.failures)
      out += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td></tr>\n", f.status, html_escape(f.reason), f.count);
    out += "</table>\n";
  }
  return out + "</body></html>\n";
}

}  // namespace

RunReport make_report(Catalog& catalog, const std::string& run) {
  RunReport r;
  r.run = catalog.require_run(run);
  r.rows = rows(catalog, r.run.id, r.total);
  r.modes = modes(catalog, r.run.id);
  r.failures = failures(catalog, r.run.id);
  return r;
}

std::string format_report(const RunReport& r, ReportFormat f) {
  switch (f) {
    case ReportFormat::csv: return csv(r);
    case ReportFormat::json: return json_text(r);
    case ReportFormat::html: return html(r);
    case ReportFormat::md: break;
  }
  return markdown(r);
}

}  // namespace objscan::dataset
