// The verdict of an inspection: accept or reject, a score and the reasons,
// from the measures and the thresholds (options.h: VerdictThresholds, with
// the calibration they come from).
//
// Each check compares one measure with its limit as a ratio r: 0 for a
// perfect value, 1 at the limit, above 1 past it. For a share that must stay
// above L: r = (1 - v) / (1 - L); for one that must stay below L: r = v / L.
// score = clamp(1 - max r / 2, 0, 1): 1 perfect, 0.5 at the nearest limit,
// 0 at twice as far from perfect. A scan is rejected when any check fails
// (score < 0.5), and always when tracking was lost or there is no mesh.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace objscan::inspect {

// One check: what was measured, its limit, and whether it passed.
struct Check {
  std::string name;  // "consistency", "worst_window", "ghosting", "rejected_frames", ...
  double value = 0.0;
  double limit = 0.0;
  double ratio = 0.0;  // see above
  bool passed = true;
  std::string text;  // a sentence for people, e.g. why it failed
};

struct Verdict {
  bool accept = false;
  double score = 0.0;
  std::vector<std::string> reasons;  // one sentence per failed check (empty when accepted)
  std::vector<Check> checks;         // every check made, passed or not
};

// A check of a share that must stay at or above `limit` (limit < 1).
Check at_least(std::string name, double value, double limit, std::string text);
// A check of a value that must stay at or below `limit` (limit >= 0; at a
// limit of 0 the ratio is 0 for 0 and 2 above).
Check at_most(std::string name, double value, double limit, std::string text);

// The verdict from the checks; `fatal` holds reasons that reject whatever
// the checks say (tracking lost, no mesh).
Verdict decide(std::vector<Check> checks, std::vector<std::string> fatal);

nlohmann::json to_json(const Verdict& v);

}  // namespace objscan::inspect
