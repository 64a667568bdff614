#include "nova/viz/report_html.hpp"

#include <utility>
#include <vector>

#include "nova/viz/report_files.hpp"
#include "nova/viz/svg_chart.hpp"

namespace nova {
namespace {

// One table: a header from the first row's metrics (ratios marked "(%)", as in Markdown), then
// one row per (label, row); aggregate rows bold.
std::string html_table(const std::string& first_header, const std::vector<std::pair<std::string, const MetricRow*>>& rows,
                       size_t bold_from) {
  if (rows.empty()) return "";
  std::string out = "<table><thead><tr><th>" + xml_escape(first_header) + "</th>";
  const auto& header = rows.front().second->metrics;
  for (const auto& m : header) out += "<th>" + xml_escape(m.name) + (m.kind == MetricKind::Ratio ? " (%)" : "") + "</th>";
  out += "</tr></thead><tbody>\n";
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto& [label, r] = rows[i];
    out += std::string(i >= bold_from ? "<tr class=\"agg\">" : "<tr>") + "<td>" + xml_escape(label) + "</td>";
    for (const auto& m : header) {
      const Metric* v = r->find(m.name);
      out += "<td>" + xml_escape(v ? format_metric_value(*v) : "-") + "</td>";
    }
    out += "</tr>\n";
  }
  return out + "</tbody></table>\n";
}

void replace_all(std::string& s, const std::string& from, const std::string& to) {
  for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
}

// The chart as an inline <svg> element: the standalone document without its XML declaration,
// its clip path renamed `plot-<n>` (ids are per document, and every chart names its own "plot").
std::string inline_svg(const LineChart& chart, int n) {
  std::string svg = render_svg_line_chart(chart);
  if (svg.rfind("<?xml", 0) == 0) svg.erase(0, svg.find("?>") + 2);
  while (!svg.empty() && (svg.front() == '\n' || svg.front() == ' ')) svg.erase(0, 1);
  replace_all(svg, "id=\"plot\"", "id=\"plot-" + std::to_string(n) + "\"");
  replace_all(svg, "url(#plot)", "url(#plot-" + std::to_string(n) + ")");
  return svg;
}

const char* kStyle =
    "body{font:14px/1.4 Helvetica,Arial,sans-serif;color:#222;margin:20px;background:#fff}"
    "h1{font-size:20px}h2{font-size:16px;margin-top:28px}"
    "table{border-collapse:collapse;font-size:12px;white-space:nowrap}"
    "th,td{padding:2px 6px;text-align:right;border-bottom:1px solid #e4e4e4}"
    "th:first-child,td:first-child{text-align:left}thead th{background:#f0f0ec;position:sticky;top:0}"
    "tr.agg td{font-weight:bold;background:#fafaf4}.wrap{overflow-x:auto}"
    ".charts{display:flex;flex-wrap:wrap;gap:12px}.charts svg{width:480px;height:auto;border:1px solid #ddd}"
    "ul.settings{columns:2;font-size:13px}";

}  // namespace

std::string report_to_html(const EvalReport& rep) {
  const std::string title = "Evaluation (" + rep.protocol + " protocol)";
  std::string out = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + xml_escape(title) +
                    "</title>\n<style>" + kStyle + "</style></head><body>\n<h1>" + xml_escape(title) + "</h1>\n";
  if (!rep.settings.empty()) {
    out += "<ul class=\"settings\">";
    for (const auto& [k, v] : rep.settings) out += "<li>" + xml_escape(k) + ": " + xml_escape(v) + "</li>";
    out += "</ul>\n";
  }
  std::vector<std::pair<std::string, const MetricRow*>> rows;
  for (const auto& r : rep.classes) rows.emplace_back(r.name, &r);
  for (const auto& r : rep.aggregates) rows.emplace_back(r.name, &r);
  out += "<h2 id=\"per-class\">Per class</h2>\n<div class=\"wrap\">" + html_table("Class", rows, rep.classes.size()) +
         "</div>\n";
  if (!rep.sequences.empty()) {
    std::vector<std::pair<std::string, const MetricRow*>> seq_rows;
    for (const auto& s : rep.sequences)
      for (const auto& r : s.rows) seq_rows.emplace_back(s.sequence + " / " + r.name, &r);
    out += "<h2 id=\"per-sequence\">Per sequence</h2>\n<div class=\"wrap\">" +
           html_table("Sequence / class", seq_rows, seq_rows.size()) + "</div>\n";
  }
  if (!rep.curves.empty()) {
    out += "<h2 id=\"curves\">Curves</h2>\n";
    int n = 0;
    for (const auto& curve : rep.curves) {
      out += "<h3>" + xml_escape(curve.row) + "</h3>\n<div class=\"charts\">\n";
      for (const auto& [name, chart] : curve_charts(curve)) out += inline_svg(chart, n++) + "\n";
      out += "</div>\n";
    }
  }
  if (!rep.notes.empty()) {
    out += "<h2 id=\"notes\">Notes</h2>\n<ul>";
    for (const auto& n : rep.notes) out += "<li>" + xml_escape(n) + "</li>";
    out += "</ul>\n";
  }
  return out + "</body></html>\n";
}

}  // namespace nova
