#pragma once
// Writes a Scene (scene_events.hpp) as a self-contained HTML viewer — no network: CSS, JS and the
// scene as JSON inline — that steps through the frames in bird's-eye view, and as one standalone
// SVG per frame for papers. Both draw with the same colours (below), which the browser test
// (tests/cli/viz_browser.sh) looks for in screenshots.
#include <string>
#include <utility>
#include <vector>

#include "nova/viz/scene_events.hpp"

namespace nova {

struct ViewerOptions {
  int tail_frames = 10;  // a track's tail: its centres over this many previous frames
};

// Colours: GT boxes one fixed colour; track boxes one palette colour per tracker id; callouts one
// colour per event kind. All "#rrggbb"; no palette colour lies near the GT or an event colour.
const std::string& gt_box_colour();
const std::vector<std::string>& track_palette();
const std::string& track_colour(int track_id);
const std::string& event_colour(SceneEventKind kind);

// The scene as one JSON object (what the viewer embeds); '<', '>' and '&' are escaped so that
// the text can sit inside a <script> element.
std::string scene_json(const Scene& scene, const ViewerOptions& options = {});

std::string render_scene_html(const Scene& scene, const ViewerOptions& options = {});

// One frame (index into scene.frames) as a standalone SVG: one <path> per box (its outline and
// heading mark; class "gt" or "track"), track tails, the ego vehicle, and a callout per event.
std::string render_frame_svg(const Scene& scene, size_t frame_index, const ViewerOptions& options = {});

// "frames/<seq>_<frame>.svg", the frame zero-padded to 6 digits like KITTI's image names.
std::string frame_svg_name(const Scene& scene, size_t frame_index);

// index.html and every frame's SVG, as (relative path, content) for write_folder_atomic.
std::vector<std::pair<std::string, std::string>> scene_viewer_files(const Scene& scene, const ViewerOptions& options = {});

}  // namespace nova
