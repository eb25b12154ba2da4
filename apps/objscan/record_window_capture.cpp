// Capture mode: the live view 1:1 at (kViewX, kViewY), the recording
// indicator (a red frame around the view, REC in the panel), and the panel:
// centre distance, the colour code's legend, the recording's figures, the
// live tracker's state and model view; the operator's message below.
#include <fmt/format.h>
#include <imgui.h>

#include "record_window.h"

namespace objscan::cli::window {

namespace {

constexpr ImU32 kRed = IM_COL32(230, 30, 30, 255);

ImVec4 rgb(objscan::Rgb8 c) { return ImVec4(c.r / 255.0f, c.g / 255.0f, c.b / 255.0f, 1.0f); }

void legend(const char* text, objscan::Rgb8 c) {
  ImGui::ColorButton(text, rgb(c), ImGuiColorEditFlags_NoTooltip | ImGuiColorEditFlags_NoPicker, ImVec2(12, 12));
  ImGui::SameLine();
  ImGui::TextUnformatted(text);
}

void draw_view(State& s) {
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const capture::DeviceInfo& d = s.status.device;
  const float w = static_cast<float>(d.camera.width), h = static_cast<float>(d.camera.height);
  const ImVec2 a(kViewX, kViewY), b(kViewX + w, kViewY + h);
  if (s.view.empty())
    dl->AddText(ImVec2(kViewX + 20, kViewY + 20), IM_COL32(200, 200, 200, 255), "waiting for the device...");
  else
    dl->AddImage(s.view.imgui_id(), a, b);
  // Around the view, never on it: the view's pixels are the frame's, to the last one.
  if (s.status.recording) dl->AddRect(ImVec2(a.x - 6, a.y - 6), ImVec2(b.x + 6, b.y + 6), kRed, 0.0f, 0, 4.0f);
}

void recording_panel(State& s) {
  const capture::SessionStatus& st = s.status;
  if (st.recording) {
    const capture::RecorderStats& r = *st.recording;
    ImGui::TextColored(ImVec4(1, 0.15f, 0.15f, 1), "REC  %s", r.name.c_str());
    ImGui::Text("%.1f s, %lld frames written", r.elapsed_s, static_cast<long long>(r.frames_written));
    ImGui::Text("dropped %lld (device %lld, queue %lld)", static_cast<long long>(r.dropped()),
                static_cast<long long>(r.dropped_device), static_cast<long long>(r.dropped_queue));
    ImGui::ProgressBar(r.queue_capacity ? static_cast<float>(r.queue_fill) / r.queue_capacity : 0.0f, ImVec2(-1, 0),
                       fmt::format("queue {}/{}", r.queue_fill, r.queue_capacity).c_str());
    if (r.minutes_left)
      ImGui::Text("disk: %.0f min left (%llu MB free)", *r.minutes_left,
                  static_cast<unsigned long long>(r.free_bytes >> 20));
    else
      ImGui::Text("disk: %llu MB free", static_cast<unsigned long long>(r.free_bytes >> 20));
  } else {
    ImGui::TextUnformatted(st.playing_back ? "playing back (not recorded): p stops" : "Space: start recording");
    if (!st.start_error.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s", st.start_error.c_str());
    if (st.last)
      ImGui::TextWrapped("last: %s, %lld frames, dropped %lld, stopped: %s", st.last->name.c_str(),
                         static_cast<long long>(st.last->frames_written), static_cast<long long>(st.last->dropped()),
                         st.last->stop_reason.c_str());
  }
  if (st.finishing > 0) ImGui::Text("finishing %d recording(s)...", st.finishing);
}

void tracker_panel(State& s) {
  const capture::LiveTrackState& t = s.status.tracker;
  if (!s.session.tracker()) {
    ImGui::TextUnformatted("live tracking off");
    return;
  }
  ImGui::Text("tracking: %s (%.0f fps, %lld skipped)", t.state.c_str(), t.fps, static_cast<long long>(t.skipped));
  if (!t.reason.empty() && t.state != "tracking") ImGui::TextWrapped("%s", t.reason.c_str());
  if (!s.model.empty()) ImGui::Image(s.model.imgui_id(), ImVec2(2.0f * s.model.width(), 2.0f * s.model.height()));
}

}  // namespace

void draw_capture(State& s) {
  draw_view(s);
  const capture::SessionStatus& st = s.status;
  const capture::DeviceInfo& d = st.device;
  const float px = kViewX + d.camera.width + 16.0f;
  ImGui::SetCursorPos(ImVec2(px, kViewY));
  ImGui::BeginChild("panel", ImVec2(kPanelWidth - 16.0f, static_cast<float>(d.camera.height)), false);
  ImGui::TextWrapped("%s", d.name.c_str());
  ImGui::Text("%.1f fps, frame %lld%s", st.device_fps, static_cast<long long>(s.frame.number),
              d.color_registered ? "" : ", raw colour");
  if (st.device_ended) ImGui::TextColored(ImVec4(1, 0.6f, 0.2f, 1), "device ended %s", st.device_error.c_str());
  if (st.centre.median_m)
    ImGui::Text("centre: %.2f m", *st.centre.median_m);
  else
    ImGui::TextUnformatted("centre: no depth");
  legend(fmt::format("beyond {:.1f} m", s.args.far_m).c_str(), capture::kFarTint);
  ImGui::SameLine();
  legend("too near", capture::kNearTint);
  ImGui::SameLine();
  legend("no depth", capture::kNoDepthTint);
  ImGui::Separator();
  recording_panel(s);
  ImGui::Separator();
  tracker_panel(s);
  ImGui::EndChild();
  ImGui::SetCursorPos(ImVec2(kViewX, kViewY + d.camera.height + 12.0f));
  if (!st.message.empty()) ImGui::TextColored(ImVec4(1.0f, 0.85f, 0.2f, 1.0f), "%s", st.message.c_str());
  ImGui::SetCursorPosX(kViewX);
  ImGui::TextDisabled("Space record   Tab recordings   Esc quit   %s", s.note.c_str());
}

}  // namespace objscan::cli::window
