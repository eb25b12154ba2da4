// Recordings mode: the list (thumbnail, date, duration, frames, drops,
// size, mode, category, mark, reconstruction), the selected recording's
// actions, the job's progress bar; and the keys of both modes. Every action
// is a capture::RecordingStore, Session or Job call.
#include <fmt/format.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include "objscan/core/error.h"
#include "record_window.h"

namespace objscan::cli::window {

namespace {

// "2016-01-01T12:34:56Z" -> "2016-01-01 12:34".
std::string short_date(const std::string& iso) {
  std::string d = iso.substr(0, 16);
  if (d.size() > 10 && d[10] == 'T') d[10] = ' ';
  return d;
}

const capture::RecordingEntry* selected(const State& s) {
  const auto& e = s.rec.entries;
  return s.rec.selected >= 0 && s.rec.selected < static_cast<int>(e.size()) ? &e[s.rec.selected] : nullptr;
}

// Runs a store operation on the selected recording; errors become the note.
template <typename Op>
void on_selected(State& s, const char* what, Op op) {
  const capture::RecordingEntry* e = selected(s);
  if (!e) {
    s.note = "no recording selected";
    return;
  }
  try {
    op(*e);
    s.note = fmt::format("{} {}", what, e->name);
  } catch (const Error& err) {
    s.note = err.what();
  }
  refresh_recordings(s);
}

void start_job(State& s, bool reconstruct) {
  if (s.rec.job) {
    s.note = "a job is running: wait for it";
    return;
  }
  const capture::RecordingEntry* e = selected(s);
  if (!e) return;
  if (!reconstruct && s.args.dataset.empty()) {
    s.note = "give --dataset DIR to add recordings to a catalog";
    return;
  }
  try {
    s.rec.job = reconstruct ? capture::start_reconstruction(self_binary(), *e)
                            : capture::start_catalog_add(self_binary(), *e, s.args.dataset);
    s.rec.job_outcome.clear();
  } catch (const Error& err) {
    s.note = err.what();
  }
}

void poll_job(State& s) {
  if (!s.rec.job) return;
  const capture::JobProgress& p = s.rec.job->poll();
  if (p.running) return;
  s.rec.job_outcome = fmt::format("{}: {}", p.label, p.outcome);
  s.note = s.rec.job_outcome;
  s.rec.job.reset();
  refresh_recordings(s);
}

Texture* thumbnail(State& s, const capture::RecordingEntry& e) {
  const std::string key = fmt::format("{}:{}", e.scan.string(), e.size_bytes);
  auto it = s.rec.thumbnails.find(key);
  if (it == s.rec.thumbnails.end()) {
    auto t = std::make_unique<Texture>();
    t->upload(s.rec.store.thumbnail(e, 96));
    it = s.rec.thumbnails.emplace(key, std::move(t)).first;
  }
  return it->second->empty() ? nullptr : it->second.get();
}

void table(State& s) {
  const ImGuiTableFlags flags =
      ImGuiTableFlags_RowBg | ImGuiTableFlags_Borders | ImGuiTableFlags_ScrollY | ImGuiTableFlags_SizingFixedFit;
  const float height = ImGui::GetContentRegionAvail().y - 150.0f;
  if (!ImGui::BeginTable("recordings", 9, flags, ImVec2(0, height))) return;
  const std::pair<const char*, float> columns[] = {{"", 96},
                                                   {"name", 0},
                                                   {"date", 110},
                                                   {"s", 40},
                                                   {"frames", 48},
                                                   {"drops", 40},
                                                   {"MB", 40},
                                                   {"mode / category", 110},
                                                   {"mark / model", 90}};
  for (const auto& [name, width] : columns)
    ImGui::TableSetupColumn(name, width > 0 ? ImGuiTableColumnFlags_WidthFixed : ImGuiTableColumnFlags_WidthStretch,
                            width);
  ImGui::TableHeadersRow();
  for (int i = 0; i < static_cast<int>(s.rec.entries.size()); ++i) {
    const capture::RecordingEntry& e = s.rec.entries[i];
    const capture::RecordingSidecar& c = e.sidecar;
    ImGui::TableNextRow(0, 76.0f);
    ImGui::TableNextColumn();
    if (Texture* t = thumbnail(s, e)) ImGui::Image(t->imgui_id(), ImVec2(96, 72));
    ImGui::TableNextColumn();
    if (ImGui::Selectable(e.name.c_str(), s.rec.selected == i, ImGuiSelectableFlags_SpanAllColumns)) s.rec.selected = i;
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(short_date(e.date).c_str());
    ImGui::TableNextColumn();
    ImGui::Text("%.1f", c.duration_s());
    ImGui::TableNextColumn();
    ImGui::Text("%lld", static_cast<long long>(c.frames));
    ImGui::TableNextColumn();
    ImGui::Text("%lld", static_cast<long long>(c.dropped()));
    ImGui::TableNextColumn();
    ImGui::Text("%.1f", static_cast<double>(e.size_bytes) / (1 << 20));
    ImGui::TableNextColumn();
    ImGui::Text("%s\n%s", c.mode.c_str(), c.category.empty() ? "-" : c.category.c_str());
    ImGui::TableNextColumn();
    ImGui::Text("%s\n%s", c.mark.c_str(), e.reconstruction_status.empty() ? "" : e.reconstruction_status.c_str());
  }
  ImGui::EndTable();
}

void actions(State& s) {
  const capture::RecordingEntry* e = selected(s);
  if (!e) return;
  ImGui::Text("%s: %s", e->name.c_str(), e->scan.string().c_str());
  if (s.rec.show_trash) {
    if (ImGui::Button("u restore")) handle_key(s, "u");
    return;
  }
  const char* keys[][2] = {
      {"p play", "p"},        {"g good", "g"},           {"b bad", "b"},      {"m stationary/handheld", "m"},
      {"r reconstruct", "r"}, {"a add to catalog", "a"}, {"delete", "delete"}};
  for (const auto& k : keys) {
    if (ImGui::Button(k[0])) handle_key(s, k[1]);
    ImGui::SameLine();
  }
  ImGui::NewLine();
  ImGui::SetNextItemWidth(200);
  ImGui::InputText("##rename", &s.rec.rename_text);
  ImGui::SameLine();
  if (ImGui::Button("rename")) handle_key(s, "rename", s.rec.rename_text);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(160);
  if (ImGui::BeginCombo("##categories", "catalog categories")) {
    for (const std::string& c : s.rec.categories)
      if (ImGui::Selectable(c.c_str())) s.rec.category_text = c;
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(160);
  ImGui::InputText("##category", &s.rec.category_text);
  ImGui::SameLine();
  if (ImGui::Button("set category")) handle_key(s, "category", s.rec.category_text);
}

}  // namespace

void refresh_recordings(State& s) {
  try {
    s.rec.entries = s.rec.show_trash ? s.rec.store.list_trash() : s.rec.store.list();
  } catch (const Error& e) {
    s.rec.entries.clear();
    s.note = e.what();
  }
  s.rec.selected = std::clamp(s.rec.selected, 0, std::max(0, static_cast<int>(s.rec.entries.size()) - 1));
  s.rec.listed_at_s = s.now_s;
}

void draw_recordings(State& s) {
  poll_job(s);
  if (s.now_s - s.rec.listed_at_s > 2.0) refresh_recordings(s);
  ImGui::SetCursorPos(ImVec2(10, 10));
  ImGui::BeginChild("recordings mode", ImVec2(ImGui::GetIO().DisplaySize.x - 20, ImGui::GetIO().DisplaySize.y - 20));
  ImGui::Text("%s %s: %zu recordings%s", s.rec.show_trash ? "Trash of" : "Recordings in",
              s.rec.store.folder().string().c_str(), s.rec.entries.size(),
              s.status.recording ? "   (REC in progress)" : "");
  table(s);
  actions(s);
  if (s.rec.job) {
    const capture::JobProgress& p = s.rec.job->poll();
    const std::string label = p.total ? fmt::format("{}: {}/{} {}", p.label, p.done, *p.total, p.status)
                                      : fmt::format("{}: {}", p.label, p.status.empty() ? "starting" : p.status);
    ImGui::ProgressBar(static_cast<float>(p.fraction()), ImVec2(-1, 0), label.c_str());
  } else if (!s.rec.job_outcome.empty()) {
    ImGui::TextUnformatted(s.rec.job_outcome.c_str());
  }
  ImGui::TextDisabled("Tab capture  Up/Down select  t trash  Space record  Esc quit   %s", s.note.c_str());
  ImGui::EndChild();
}

void handle_key(State& s, const std::string& key, const std::string& argument) {
  capture::RecordingStore& store = s.rec.store;
  if (key == "escape") s.quit = true;
  if (key == "space") s.session.toggle_recording();
  if (key == "tab") {
    s.mode = s.mode == Mode::kCapture ? Mode::kRecordings : Mode::kCapture;
    if (s.mode == Mode::kRecordings) refresh_recordings(s);
  }
  if (s.mode == Mode::kCapture) {
    if (key == "p") s.session.stop_playback();
    return;
  }
  if (key == "up") s.rec.selected = std::max(0, s.rec.selected - 1);
  if (key == "down") s.rec.selected = std::min(static_cast<int>(s.rec.entries.size()) - 1, s.rec.selected + 1);
  if (key == "t") {
    s.rec.show_trash = !s.rec.show_trash;
    s.rec.selected = 0;
    refresh_recordings(s);
  }
  if (key == "u" && s.rec.show_trash) on_selected(s, "restored", [&](const auto& e) { store.restore(e.name); });
  if (s.rec.show_trash) return;
  if (key == "p")
    on_selected(s, "playing", [&](const auto& e) {
      s.session.play(e.scan);
      s.mode = Mode::kCapture;
    });
  if (key == "g") on_selected(s, "marked good:", [&](const auto& e) { store.set_mark(e.name, "good"); });
  if (key == "b") on_selected(s, "marked bad:", [&](const auto& e) { store.set_mark(e.name, "bad"); });
  if (key == "m")
    on_selected(s, "mode changed:", [&](const auto& e) {
      store.set_mode(e.name, e.sidecar.mode == "stationary" ? "handheld" : "stationary");
    });
  if (key == "delete") on_selected(s, "moved to the trash:", [&](const auto& e) { store.trash(e.name); });
  if (key == "rename") on_selected(s, "renamed", [&](const auto& e) { store.rename(e.name, argument); });
  if (key == "category") on_selected(s, "category set:", [&](const auto& e) { store.set_category(e.name, argument); });
  if (key == "r") start_job(s, true);
  if (key == "a") start_job(s, false);
}

}  // namespace objscan::cli::window
