#pragma once
// Writes an EvalReport's files: JSON, Markdown, one self-contained HTML page (report_html.hpp)
// and one SVG chart per (curve, series), e.g. plots/Car_sMOTA_vs_recall.svg. Every file is rendered in memory first and written atomically,
// so a failure never leaves a half-written file; the plot folder is created when missing.
#include <string>
#include <vector>

#include "nova/eval/report.hpp"
#include "nova/viz/svg_chart.hpp"

namespace nova {

struct ReportFiles {
  std::string json_path;      // empty = not written
  std::string markdown_path;  // empty = not written
  std::string plots_dir;      // empty = no plots
  std::string html_path;      // empty = not written
};

// One chart per series of a curve ("Car: sMOTA vs recall").
std::vector<std::pair<std::string, LineChart>> curve_charts(const MetricCurve& curve);

// Returns the paths written, in order. A file whose folder is missing is refused (nova::Error)
// before any file is written, so that no report file is written without the others.
std::vector<std::string> write_report_files(const EvalReport& report, const ReportFiles& files);

}  // namespace nova
