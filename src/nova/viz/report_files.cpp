#include "nova/viz/report_files.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/viz/report_html.hpp"

namespace nova {
namespace fs = std::filesystem;
namespace {

std::string file_safe(const std::string& s) {
  std::string out;
  for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  return out;
}

}  // namespace

std::vector<std::pair<std::string, LineChart>> curve_charts(const MetricCurve& curve) {
  std::vector<std::pair<std::string, LineChart>> out;
  for (const auto& [name, ys] : curve.series) {
    LineChart ch;
    ch.title = curve.row + ": " + name + " vs " + curve.x_name;
    ch.x_label = curve.x_name;
    ch.y_label = name;
    ch.x_min = 0, ch.x_max = 1;
    // Ratio curves live in [0, 1]; MOTA may go below 0, so the range widens to show it.
    double lo = 0, hi = 1;
    for (double y : ys)
      if (std::isfinite(y)) lo = std::min(lo, y), hi = std::max(hi, y);
    ch.y_min = lo < 0 ? std::floor(lo * 10) / 10 : 0.0;
    ch.y_max = hi > 1 ? std::ceil(hi * 10) / 10 : 1.0;
    ch.series.push_back({name, curve.x, ys, "", true});
    out.emplace_back(file_safe(curve.row) + "_" + file_safe(name) + "_vs_" + file_safe(curve.x_name) + ".svg",
                     std::move(ch));
  }
  return out;
}

std::vector<std::string> write_report_files(const EvalReport& report, const ReportFiles& files) {
  // Render everything before touching the disk.
  std::vector<std::pair<std::string, std::string>> outputs;
  if (!files.json_path.empty()) outputs.emplace_back(files.json_path, report_to_json(report));
  if (!files.markdown_path.empty()) outputs.emplace_back(files.markdown_path, report_to_markdown(report));
  if (!files.html_path.empty()) outputs.emplace_back(files.html_path, report_to_html(report));
  for (const auto& [path, content] : outputs) {
    const fs::path parent = fs::path(path).parent_path();
    std::error_code ec;
    if (!parent.empty() && !fs::is_directory(parent, ec))
      throw Error(path + ": folder " + parent.string() + " does not exist (no report file written)");
  }
  if (!files.plots_dir.empty()) {
    for (const auto& curve : report.curves)
      for (const auto& [name, chart] : curve_charts(curve))
        outputs.emplace_back((fs::path(files.plots_dir) / name).string(), render_svg_line_chart(chart));
    std::error_code ec;
    fs::create_directories(files.plots_dir, ec);
    if (ec) throw Error(files.plots_dir + ": cannot create folder: " + ec.message());
  }
  std::vector<std::string> written;
  for (const auto& [path, content] : outputs) {
    write_file_atomic(path, content);
    written.push_back(path);
  }
  return written;
}

}  // namespace nova
