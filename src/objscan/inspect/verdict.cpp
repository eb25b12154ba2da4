#include "objscan/inspect/verdict.h"

#include <algorithm>
#include <cmath>

namespace objscan::inspect {

Check at_least(std::string name, double value, double limit, std::string text) {
  Check c{std::move(name), value, limit, 0.0, value >= limit, std::move(text)};
  c.ratio = limit < 1.0 ? std::max(0.0, 1.0 - value) / (1.0 - limit) : (value >= limit ? 0.0 : 2.0);
  return c;
}

Check at_most(std::string name, double value, double limit, std::string text) {
  Check c{std::move(name), value, limit, 0.0, value <= limit, std::move(text)};
  c.ratio = limit > 0.0 ? std::max(0.0, value) / limit : (value <= limit ? 0.0 : 2.0);
  return c;
}

Verdict decide(std::vector<Check> checks, std::vector<std::string> fatal) {
  Verdict v;
  double worst = 0.0;
  for (const Check& c : checks) {
    worst = std::max(worst, c.ratio);
    if (!c.passed) v.reasons.push_back(c.text);
  }
  v.reasons.insert(v.reasons.begin(), fatal.begin(), fatal.end());
  v.checks = std::move(checks);
  v.accept = v.reasons.empty();
  v.score = fatal.empty() ? std::clamp(1.0 - 0.5 * worst, 0.0, 1.0) : 0.0;
  // A failed check scores below one half, a pass at or above it.
  if (!v.accept) v.score = std::min(v.score, 0.499);
  return v;
}

nlohmann::json to_json(const Verdict& v) {
  nlohmann::json checks = nlohmann::json::array();
  for (const Check& c : v.checks)
    checks.push_back({{"name", c.name},
                      {"value", c.value},
                      {"limit", c.limit},
                      {"ratio", c.ratio},
                      {"passed", c.passed},
                      {"text", c.text}});
  return {{"verdict", v.accept ? "accept" : "reject"}, {"score", v.score}, {"reasons", v.reasons}, {"checks", checks}};
}

}  // namespace objscan::inspect
