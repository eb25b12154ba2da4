// The window of objscan record (GLFW + OpenGL 3.3 + Dear ImGui, all from
// Debian), kept thin: it draws what capture::Session and
// capture::RecordingStore say and calls them on a key or a button. Internal
// to record_window*.cpp.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <GLFW/glfw3.h>

#include "objscan/capture/jobs.h"
#include "objscan/capture/recordings.h"
#include "objscan/capture/session.h"
#include "record_app.h"

namespace objscan::cli::window {

// Where the live view sits: 1:1 with the camera's pixels, so that a
// screenshot can be checked pixel by pixel against the frame it shows.
inline constexpr int kViewX = 10, kViewY = 10;
inline constexpr int kPanelWidth = 350;

// An RGB texture (nearest filtering: no pixel is blended with another).
class Texture {
 public:
  Texture() = default;
  ~Texture();
  Texture(const Texture&) = delete;
  Texture& operator=(const Texture&) = delete;
  void upload(const ImageRgb8& image);
  bool empty() const { return id_ == 0 || width_ == 0; }
  void* imgui_id() const { return reinterpret_cast<void*>(static_cast<std::intptr_t>(id_)); }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  unsigned id_ = 0;
  int width_ = 0, height_ = 0;
};

enum class Mode { kCapture, kRecordings };

struct RecordingsUi {
  explicit RecordingsUi(const std::string& folder) : store(folder) {}
  capture::RecordingStore store;
  std::vector<capture::RecordingEntry> entries;  // as last listed
  bool show_trash = false;
  int selected = 0;
  std::map<std::string, std::unique_ptr<Texture>> thumbnails;  // by scan path and size
  std::unique_ptr<capture::Job> job;                           // reconstruction or catalog add in progress
  std::string job_outcome;                                     // the last job's outcome
  std::vector<std::string> categories;                         // of the --dataset catalog
  std::string rename_text, category_text;
  double listed_at_s = -1e9;
};

struct State {
  State(const RecordArgs& a, capture::Session& s, RunReport& r) : args(a), session(s), report(r), rec(a.output) {}
  const RecordArgs& args;
  capture::Session& session;
  RunReport& report;
  Mode mode = Mode::kCapture;
  Texture view, model;
  capture::ViewFrame frame;  // the frame the view texture shows
  std::uint64_t model_serial = 0;
  capture::SessionStatus status;  // this UI frame's
  RecordingsUi rec;
  std::string note;               // the last thing that happened (bottom bar)
  std::vector<std::string> keys;  // pressed since the last UI frame
  std::int64_t ui_frame = 0;
  double now_s = 0.0;
  bool quit = false;
};

void draw_capture(State& s);
void draw_recordings(State& s);
// A key (or script command) in the current mode.
void handle_key(State& s, const std::string& key, const std::string& argument = {});
// Lists the recordings again (after a recording finished or an operation).
void refresh_recordings(State& s);
// Saves the whole window as a PNG, with FILE.json saying what it shows.
void save_screenshot(State& s, const std::string& file, int fb_width, int fb_height);

}  // namespace objscan::cli::window
