// The window's frame loop: GLFW events and keys, the script, the two modes,
// rendering, screenshots and the UI frame cap.
#include "record_window.h"

#include <chrono>
#include <thread>

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <fmt/format.h>
#include <imgui.h>
#include <nlohmann/json.hpp>

#include "objscan/capture/ui_script.h"
#include "objscan/core/atomic_file.h"
#include "objscan/core/error.h"
#include "objscan/io/image_codec.h"

namespace objscan::cli {

namespace window {

namespace {

using Clock = std::chrono::steady_clock;

std::vector<std::string>* g_keys = nullptr;  // the running window's key queue (one window per process)

const char* key_name(int key) {
  switch (key) {
    case GLFW_KEY_SPACE:
      return "space";
    case GLFW_KEY_TAB:
      return "tab";
    case GLFW_KEY_UP:
      return "up";
    case GLFW_KEY_DOWN:
      return "down";
    case GLFW_KEY_DELETE:
      return "delete";
    case GLFW_KEY_ESCAPE:
      return "escape";
    case GLFW_KEY_P:
      return "p";
    case GLFW_KEY_G:
      return "g";
    case GLFW_KEY_B:
      return "b";
    case GLFW_KEY_M:
      return "m";
    case GLFW_KEY_R:
      return "r";
    case GLFW_KEY_A:
      return "a";
    case GLFW_KEY_T:
      return "t";
    case GLFW_KEY_U:
      return "u";
    default:
      return nullptr;
  }
}

// Installed before ImGui's, which calls it after its own.
void on_key(GLFWwindow*, int key, int, int action, int mods) {
  if (action != GLFW_PRESS || mods != 0 || !g_keys) return;
  if (ImGui::GetCurrentContext() && ImGui::GetIO().WantTextInput) return;  // typing a name
  if (const char* name = key_name(key)) g_keys->push_back(name);
}

void on_glfw_error(int code, const char* text) {
  fmt::print(stderr, "objscan record: GLFW error {}: {}\n", code, text);
}

// Runs the script's steps due at this UI frame; a "wait" holds it while
// recordings or jobs are still finishing.
class ScriptRunner {
 public:
  explicit ScriptRunner(const std::string& file) {
    if (!file.empty()) steps_ = capture::read_ui_script(file);
  }
  void run(State& s, int fb_w, int fb_h) {
    if (waiting_) {
      // Fresh, in this order: a recording that stops between the two calls
      // is counted by the second (s.status may predate the stop).
      const bool busy =
          s.session.recording() || s.session.status().finishing > 0 || (s.rec.job && s.rec.job->poll().running);
      if (busy) return;
      waiting_ = false;
    }
    ++frames_;
    while (next_ < steps_.size() && steps_[next_].frame <= frames_) {
      const capture::ScriptStep& step = steps_[next_++];
      if (step.command == "wait") {
        waiting_ = true;
        return;
      }
      if (step.command == "quit")
        s.quit = true;
      else if (step.command == "screenshot")
        save_screenshot(s, step.argument, fb_w, fb_h);
      else
        handle_key(s, step.command, step.argument);
    }
  }

 private:
  std::vector<capture::ScriptStep> steps_;
  std::size_t next_ = 0;
  std::int64_t frames_ = 0;  // UI frames counted by the script (not while waiting)
  bool waiting_ = false;
};

void draw_frame(State& s) {
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImGui::GetIO().DisplaySize);
  ImGui::Begin("objscan record", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoBringToFrontOnFocus |
                   ImGuiWindowFlags_NoBackground | ImGuiWindowFlags_NoSavedSettings);
  if (s.mode == Mode::kCapture)
    draw_capture(s);
  else
    draw_recordings(s);
  ImGui::End();
}

}  // namespace

Texture::~Texture() {
  if (id_) glDeleteTextures(1, &id_);
}

void Texture::upload(const ImageRgb8& image) {
  if (image.empty()) return;
  if (!id_) glGenTextures(1, &id_);
  glBindTexture(GL_TEXTURE_2D, id_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (image.width() != width_ || image.height() != height_)
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, image.width(), image.height(), 0, GL_RGB, GL_UNSIGNED_BYTE, image.data());
  else
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, image.width(), image.height(), GL_RGB, GL_UNSIGNED_BYTE, image.data());
  width_ = image.width();
  height_ = image.height();
}

void save_screenshot(State& s, const std::string& file, int fb_width, int fb_height) {
  ImageRgb8 shot(fb_width, fb_height);
  std::vector<Rgb8> rows(static_cast<std::size_t>(fb_width) * fb_height);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, fb_width, fb_height, GL_RGB, GL_UNSIGNED_BYTE, rows.data());
  for (int y = 0; y < fb_height; ++y)  // OpenGL's rows go up
    std::copy_n(rows.data() + static_cast<std::size_t>(fb_height - 1 - y) * fb_width, fb_width, shot.row(y));
  io::write_png_rgb(file, shot);
  nlohmann::json listed = nlohmann::json::array();
  for (const capture::RecordingEntry& e : s.rec.entries) listed.push_back(e.name);
  const nlohmann::json j = {
      {"file", file},
      {"ui_frame", s.ui_frame},
      {"mode", s.mode == Mode::kCapture ? "capture" : "recordings"},
      {"window", {{"width", fb_width}, {"height", fb_height}}},
      {"view", {{"x", kViewX}, {"y", kViewY}, {"width", s.view.width()}, {"height", s.view.height()}}},
      {"frame", {{"number", s.frame.number}, {"timestamp_us", s.frame.timestamp_us}, {"playback", s.frame.playback}}},
      {"device", s.status.device.spec},
      {"far_m", s.args.far_m},
      {"recording", s.status.recording.has_value()},
      {"recordings_listed", listed},
      {"tracker", {{"state", s.status.tracker.state}, {"message", s.status.message}}},
  };
  write_file_atomic(file + ".json", j.dump(2) + "\n");
  s.note = "screenshot " + file;
}

}  // namespace window

int run_record_window(const RecordArgs& a, capture::Session& session, RunReport& report) {
  using namespace window;
  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit())
    throw IoError(
        "objscan record: cannot open a window (no display? set DISPLAY, or use xvfb-run); "
        "--no-window records without one");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GL_TRUE);
  glfwWindowHint(GLFW_RESIZABLE, GL_FALSE);
  const PinholeCamera& cam = session.device().camera;
  const int width = kViewX + cam.width + 10 + kPanelWidth, height = std::max(560, kViewY + cam.height + 70);
  GLFWwindow* win = glfwCreateWindow(width, height, "objscan record", nullptr, nullptr);
  if (!win) {
    glfwTerminate();
    throw IoError("objscan record: cannot create an OpenGL 3.3 window (no display, or no OpenGL 3.3)");
  }
  glfwMakeContextCurrent(win);
  glfwSwapInterval(0);                                       // paced below, so that the UI costs what --ui-fps asks
  auto state = std::make_unique<State>(a, session, report);  // its textures go before the GL context
  State& s = *state;
  g_keys = &s.keys;
  glfwSetKeyCallback(win, on_key);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(win, true);
  ImGui_ImplOpenGL3_Init("#version 330");
  if (!a.dataset.empty()) {
    try {
      s.rec.categories = capture::catalog_categories(a.dataset);
    } catch (const Error& e) {
      s.note = fmt::format("--dataset {}: {}", a.dataset, e.what());
    }
  }
  ScriptRunner script(a.script);
  const auto start = Clock::now();
  const auto frame_period = std::chrono::duration<double>(1.0 / std::max(1.0, a.ui_fps));
  auto next_frame = start;
  while (!glfwWindowShouldClose(win) && !s.quit) {
    glfwPollEvents();
    s.now_s = std::chrono::duration<double>(Clock::now() - start).count();
    s.status = session.status();
    for (const capture::RecorderStats& r : session.take_finished()) {
      report.add_finished(r);
      s.note = fmt::format("{}: {} frames, dropped {}, stopped: {}", r.result.empty() ? r.name : r.result.string(),
                           r.frames_written, r.dropped(), r.stop_reason);
      refresh_recordings(s);
    }
    if (session.latest_view(s.frame)) s.view.upload(s.frame.coded);
    if (session.tracker()) {
      ImageRgb8 model;
      if (session.tracker()->model_view(model, s.model_serial)) s.model.upload(model);
    }
    int fb_w = 0, fb_h = 0;
    glfwGetFramebufferSize(win, &fb_w, &fb_h);
    for (const std::string& k : std::exchange(s.keys, {})) handle_key(s, k);
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    draw_frame(s);
    ImGui::Render();
    glViewport(0, 0, fb_w, fb_h);
    glClearColor(0.09f, 0.09f, 0.11f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    ++s.ui_frame;
    script.run(s, fb_w, fb_h);
    if (!a.screenshot.empty() && s.ui_frame >= a.after_frames) {
      save_screenshot(s, a.screenshot, fb_w, fb_h);
      s.quit = true;
    }
    glfwSwapBuffers(win);
    if (report.enabled()) report.tick(s.now_s, s.status, s.ui_frame / std::max(1e-9, s.now_s));
    next_frame += std::chrono::duration_cast<Clock::duration>(frame_period);
    const auto now = Clock::now();
    if (next_frame > now)
      std::this_thread::sleep_until(next_frame);
    else
      next_frame = now;
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  session.stop_recording();
  session.wait_idle();
  for (const capture::RecorderStats& r : session.take_finished()) report.add_finished(r);
  report.write(elapsed, session.status(), s.ui_frame);
  state.reset();
  g_keys = nullptr;
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(win);
  glfwTerminate();
  return 0;
}

}  // namespace objscan::cli
