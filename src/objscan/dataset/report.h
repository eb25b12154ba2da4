// The paper's Table 1 for one run: per category, the sequences run, those
// reconstructed (status success) and the success rate, those selected (the
// reconstructions objscan inspect accepted: what the paper's authors chose
// by eye, "812 reconstructed models were qualitatively inspected ... 398
// models passed"), with totals, and the failure reasons counted; the same
// counts by the scans' mode (stationary / handheld / unknown: the paper
// splits its figures so; screening fills the mode in, segment/mode.h).
// The CSV holds the category table only.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "objscan/dataset/catalog.h"

namespace objscan::dataset {

struct ReportRow {
  std::string category;            // "(uncategorised)" for scans without one
  std::int64_t sequences = 0;      // scans with a result in the run
  std::int64_t reconstructed = 0;  // status success
  std::int64_t lost = 0, failed = 0, rejected = 0;
  std::int64_t inspected = 0;  // reconstructions with a verdict
  std::int64_t selected = 0;   // of those, accepted
  double success_rate() const {
    return sequences ? static_cast<double>(reconstructed) / static_cast<double>(sequences) : 0.0;
  }
  // selected / sequences (the share of the scans that gave a model worth keeping).
  double selection_rate() const {
    return sequences ? static_cast<double>(selected) / static_cast<double>(sequences) : 0.0;
  }
};

struct FailureReason {
  std::string status;   // lost, failed or rejected
  std::string reason;   // the recorded reason (first line)
  std::int64_t count = 0;
};

struct RunReport {
  RunRecord run;
  std::vector<ReportRow> rows;   // largest first, ties by name
  ReportRow total;
  std::vector<ReportRow> modes;  // category = "stationary", "handheld", "unknown" (those with sequences), in that order
  std::vector<FailureReason> failures;  // most frequent first
};

enum class ReportFormat { md, csv, json, html };
// "md", "csv", "json" or "html"; throws InvalidArgument.
ReportFormat parse_report_format(std::string_view s);

// The report of a run (empty name = the latest run). Throws InvalidArgument
// if there is no such run.
RunReport make_report(Catalog& catalog, const std::string& run);
std::string format_report(const RunReport& report, ReportFormat format);

}  // namespace objscan::dataset
