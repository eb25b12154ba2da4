// The command a batch runs for each scan: a template split into words like a
// shell would (single and double quotes, backslash), with placeholders
// substituted per word, and run without a shell:
//   {objscan}  the objscan binary        {scan}      the scan's data (zip or folder)
//   {out}      the folder to write into  {id}        the scan id
//   {category} the scan's category       {pipeline}  fast or hifi
//   {run}      the run's name            {{ and }}   literal braces
// The job's outcome is its exit code, refined by <out>/report.json when the
// job writes one: {"status": "success"|"lost"|"failed", "lost_at": frame,
// "reason": "...", "metrics": {...}}.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace objscan::dataset {

class JobTemplate {
 public:
  // Splits and checks the template. Throws InvalidArgument for unbalanced
  // quotes, an unknown placeholder, or an empty command.
  explicit JobTemplate(std::string_view text);

  const std::string& text() const { return text_; }
  const std::vector<std::string>& words() const { return words_; }
  // The argv for one scan; every placeholder must have a value in vars.
  std::vector<std::string> expand(const std::map<std::string, std::string>& vars) const;

 private:
  std::string text_;
  std::vector<std::string> words_;
};

// The default job of a pipeline: "{objscan} reconstruct {scan} -o {out}",
// plus "--pipeline hifi" for hifi. Throws InvalidArgument for another name.
std::string default_job_command(std::string_view pipeline);

// The inspection run after each successful job: "{objscan} inspect {out}".
inline std::string default_inspect_command() { return "{objscan} inspect {out}"; }

// The names a template may use.
const std::vector<std::string>& job_placeholders();

}  // namespace objscan::dataset
