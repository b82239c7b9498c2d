// Record: start and stop writing the view as PNG frames with a log of what was shown.
#include <imgui.h>

#include "panels.h"
#include "window_recorder.h"

namespace shearlab {

void drawRecordPanel(PanelContext& c) {
  WindowRecorder& r = c.recorder;
  if (!r.recording()) {
    if (ImGui::Button("start recording")) {
      try {
        r.start(c.status.folder + "/window-frames");
      } catch (const std::exception& e) {
        ImGui::SetTooltip("%s", e.what());
      }
    }
  } else if (ImGui::Button("stop recording")) {
    r.stop();
  }
  if (!r.folder().empty())
    ImGui::TextWrapped("%s: %lld frames written, %lld dropped (encoder behind)", r.folder().c_str(),
                       static_cast<long long>(r.written()), static_cast<long long>(r.dropped()));
  if (const std::string e = r.lastError(); !e.empty())
    ImGui::TextColored(ImVec4(0.8f, 0.1f, 0.1f, 1), "%s", e.c_str());
  ImGui::TextDisabled("one frame per new snapshot; record.jsonl says what each shows");
}

}  // namespace shearlab
