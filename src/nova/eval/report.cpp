#include "nova/eval/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <nlohmann/json.hpp>

#include "nova/core/error.hpp"

namespace nova {
namespace {

using ojson = nlohmann::ordered_json;

ojson number_or_null(double v) { return std::isfinite(v) ? ojson(v) : ojson(nullptr); }

MetricKind kind_from_name(const std::string& s, const std::string& source) {
  if (s == "ratio") return MetricKind::Ratio;
  if (s == "count") return MetricKind::Count;
  if (s == "value") return MetricKind::Value;
  throw Error(source + ": metric kind '" + s + "' is not ratio, count or value");
}

ojson row_to_json(const MetricRow& r) {
  ojson metrics = ojson::array();
  for (const auto& m : r.metrics)
    metrics.push_back({{"name", m.name}, {"value", number_or_null(m.value)}, {"kind", metric_kind_name(m.kind)}});
  return {{"name", r.name}, {"metrics", metrics}};
}

MetricRow row_from_json(const ojson& j, const std::string& source) {
  MetricRow r;
  r.name = j.at("name").get<std::string>();
  for (const auto& m : j.at("metrics")) {
    Metric x;
    x.name = m.at("name").get<std::string>();
    x.value = m.at("value").is_null() ? std::numeric_limits<double>::quiet_NaN() : m.at("value").get<double>();
    x.kind = kind_from_name(m.at("kind").get<std::string>(), source);
    r.metrics.push_back(std::move(x));
  }
  return r;
}

std::string format_value(const Metric& m) {
  if (std::isnan(m.value)) return "-";
  if (std::isinf(m.value)) return m.value > 0 ? "inf" : "-inf";
  char buf[64];
  switch (m.kind) {
    case MetricKind::Ratio: std::snprintf(buf, sizeof buf, "%.2f", 100.0 * m.value); break;
    case MetricKind::Count: std::snprintf(buf, sizeof buf, "%.0f", m.value); break;
    case MetricKind::Value: std::snprintf(buf, sizeof buf, "%.4f", m.value); break;
  }
  return buf;
}

std::string markdown_table(const std::string& first_header, const std::vector<std::pair<std::string, const MetricRow*>>& rows) {
  if (rows.empty()) return "";
  std::string out = "| " + first_header + " |";
  std::string rule = "|---|";
  for (const auto& m : rows.front().second->metrics) {
    out += " " + m.name + (m.kind == MetricKind::Ratio ? " (%)" : "") + " |";
    rule += "---:|";
  }
  out += "\n" + rule + "\n";
  for (const auto& [label, r] : rows) {
    out += "| " + label + " |";
    for (const auto& m : rows.front().second->metrics) {
      const Metric* v = r->find(m.name);
      out += " " + (v ? format_value(*v) : std::string("-")) + " |";
    }
    out += "\n";
  }
  return out;
}

}  // namespace

std::string format_metric_value(const Metric& metric) { return format_value(metric); }

const char* metric_kind_name(MetricKind kind) {
  switch (kind) {
    case MetricKind::Ratio: return "ratio";
    case MetricKind::Count: return "count";
    case MetricKind::Value: return "value";
  }
  return "value";
}

const Metric* MetricRow::find(const std::string& metric) const {
  for (const auto& m : metrics)
    if (m.name == metric) return &m;
  return nullptr;
}

double MetricRow::value(const std::string& metric) const {
  const Metric* m = find(metric);
  if (!m) throw Error("report row '" + name + "': no metric '" + metric + "'");
  return m->value;
}

MetricRow aggregate_rows(const std::string& name, const std::vector<const MetricRow*>& rows) {
  MetricRow out;
  out.name = name;
  if (rows.empty()) return out;
  for (const auto& m : rows.front()->metrics) {
    double sum = 0;
    long n = 0;
    for (const MetricRow* r : rows) {
      const Metric* v = r->find(m.name);
      if (!v || !std::isfinite(v->value)) continue;
      sum += v->value;
      ++n;
    }
    Metric a{m.name, 0.0, m.kind};
    if (m.kind == MetricKind::Count) a.value = sum;
    else a.value = n > 0 ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
    out.metrics.push_back(a);
  }
  return out;
}

std::vector<MetricRow> split_aggregates(const std::vector<MetricRow>& classes, const ClassSplit& split) {
  std::vector<const MetricRow*> base, novel, all;
  for (const auto& r : classes) {
    all.push_back(&r);
    const ClassGroup g = split.group(split.canonical(r.name));
    if (g == ClassGroup::Base) base.push_back(&r);
    if (g == ClassGroup::Novel) novel.push_back(&r);
  }
  std::vector<MetricRow> out;
  if (!base.empty()) out.push_back(aggregate_rows("Base", base));
  if (!novel.empty()) out.push_back(aggregate_rows("Novel", novel));
  if (!all.empty()) out.push_back(aggregate_rows("All", all));
  return out;
}

std::string report_to_json(const EvalReport& rep) {
  ojson j;
  j["protocol"] = rep.protocol;
  ojson settings = ojson::object();
  for (const auto& [k, v] : rep.settings) settings[k] = v;
  j["settings"] = settings;
  j["classes"] = ojson::array();
  for (const auto& r : rep.classes) j["classes"].push_back(row_to_json(r));
  j["aggregates"] = ojson::array();
  for (const auto& r : rep.aggregates) j["aggregates"].push_back(row_to_json(r));
  // The per-sequence breakdown (thousands of rows on a large set) is rendered an element at a
  // time into the dump below: a document tree of all of it took ~40 KB per sequence.
  j["sequences"] = ojson::array();
  j["curves"] = ojson::array();
  for (const auto& c : rep.curves) {
    ojson xs = ojson::array();
    for (double x : c.x) xs.push_back(number_or_null(x));
    ojson series = ojson::array();
    for (const auto& [name, ys] : c.series) {
      ojson v = ojson::array();
      for (double y : ys) v.push_back(number_or_null(y));
      series.push_back({{"name", name}, {"values", v}});
    }
    j["curves"].push_back({{"row", c.row}, {"x_name", c.x_name}, {"x", xs}, {"series", series}});
  }
  j["notes"] = rep.notes;
  std::string text = j.dump(2) + "\n";
  if (rep.sequences.empty()) return text;
  // dump(2) nests each element 4 spaces deep inside the top-level "sequences" array. The elements
  // go straight into the one output string, sized exactly by a first pass, so that the peak is
  // the file's own size.
  const std::string empty = "\n  \"sequences\": []";
  const std::size_t at = text.find(empty);
  NOVA_ASSERT(at != std::string::npos);
  auto element = [&](std::size_t i) {
    const SequenceRows& sr = rep.sequences[i];
    ojson rows = ojson::array();
    for (const auto& r : sr.rows) rows.push_back(row_to_json(r));
    return ojson{{"sequence", sr.sequence}, {"rows", rows}}.dump(2);
  };
  const std::string open = "\n  \"sequences\": [", close = "\n  ]";
  std::size_t size = text.size() - empty.size() + open.size() + close.size();
  for (std::size_t i = 0; i < rep.sequences.size(); ++i) {
    const std::string e = element(i);
    size += (i == 0 ? 5 : 6) + e.size() + 4 * static_cast<std::size_t>(std::count(e.begin(), e.end(), '\n'));
  }
  std::string out;
  out.reserve(size);
  out.append(text, 0, at);
  out += open;
  for (std::size_t i = 0; i < rep.sequences.size(); ++i) {
    out += i == 0 ? "\n    " : ",\n    ";
    for (char c : element(i)) {
      out += c;
      if (c == '\n') out += "    ";
    }
  }
  out += close;
  out.append(text, at + empty.size(), std::string::npos);
  NOVA_ASSERT(out.size() == size);
  return out;
}

EvalReport report_from_json(const std::string& text, const std::string& source) {
  EvalReport rep;
  try {
    const ojson j = ojson::parse(text);
    auto num = [](const ojson& v) { return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>(); };
    rep.protocol = j.at("protocol").get<std::string>();
    for (const auto& [k, v] : j.at("settings").items()) rep.settings.emplace_back(k, v.get<std::string>());
    for (const auto& r : j.at("classes")) rep.classes.push_back(row_from_json(r, source));
    for (const auto& r : j.at("aggregates")) rep.aggregates.push_back(row_from_json(r, source));
    for (const auto& s : j.at("sequences")) {
      SequenceRows sr;
      sr.sequence = s.at("sequence").get<std::string>();
      for (const auto& r : s.at("rows")) sr.rows.push_back(row_from_json(r, source));
      rep.sequences.push_back(std::move(sr));
    }
    for (const auto& c : j.at("curves")) {
      MetricCurve mc;
      mc.row = c.at("row").get<std::string>();
      mc.x_name = c.at("x_name").get<std::string>();
      for (const auto& x : c.at("x")) mc.x.push_back(num(x));
      for (const auto& s : c.at("series")) {
        std::vector<double> ys;
        for (const auto& y : s.at("values")) ys.push_back(num(y));
        if (ys.size() != mc.x.size())
          throw Error(source + ": curve '" + mc.row + "': series '" + s.at("name").get<std::string>() +
                      "' has " + std::to_string(ys.size()) + " values for " + std::to_string(mc.x.size()) + " x");
        mc.series.emplace_back(s.at("name").get<std::string>(), std::move(ys));
      }
      rep.curves.push_back(std::move(mc));
    }
    for (const auto& n : j.at("notes")) rep.notes.push_back(n.get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw Error(source + ": malformed report JSON: " + e.what());
  }
  return rep;
}

std::string report_to_markdown(const EvalReport& rep) {
  std::string out = "# Evaluation (" + rep.protocol + " protocol)\n\n";
  if (!rep.settings.empty()) {
    for (const auto& [k, v] : rep.settings) out += "- " + k + ": " + v + "\n";
    out += "\n";
  }
  std::vector<std::pair<std::string, const MetricRow*>> rows;
  for (const auto& r : rep.classes) rows.emplace_back(r.name, &r);
  for (const auto& r : rep.aggregates) rows.emplace_back("**" + r.name + "**", &r);
  out += "## Per class\n\n" + markdown_table("Class", rows);
  if (!rep.sequences.empty()) {
    std::vector<std::pair<std::string, const MetricRow*>> seq_rows;
    for (const auto& s : rep.sequences)
      for (const auto& r : s.rows) seq_rows.emplace_back(s.sequence + " / " + r.name, &r);
    out += "\n## Per sequence\n\n" + markdown_table("Sequence / class", seq_rows);
  }
  if (!rep.notes.empty()) {
    out += "\n## Notes\n\n";
    for (const auto& n : rep.notes) out += "- " + n + "\n";
  }
  return out;
}

std::string format_metric_table(const std::vector<MetricRow>& rows, const std::vector<MetricRow>& aggregates) {
  const MetricRow* header = !rows.empty() ? &rows.front() : (!aggregates.empty() ? &aggregates.front() : nullptr);
  if (!header) return "";
  std::vector<size_t> width;
  size_t name_w = 5;
  for (const auto& r : rows) name_w = std::max(name_w, r.name.size());
  for (const auto& r : aggregates) name_w = std::max(name_w, r.name.size());
  for (const auto& m : header->metrics) width.push_back(std::max<size_t>(m.name.size(), 7));
  auto line = [&](const MetricRow& r) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%-*s", static_cast<int>(name_w), r.name.c_str());
    std::string s = buf;
    for (size_t i = 0; i < header->metrics.size(); ++i) {
      const Metric* v = r.find(header->metrics[i].name);
      std::snprintf(buf, sizeof buf, " %*s", static_cast<int>(width[i]), v ? format_value(*v).c_str() : "-");
      s += buf;
    }
    return s + "\n";
  };
  char buf[64];
  std::snprintf(buf, sizeof buf, "%-*s", static_cast<int>(name_w), "class");
  std::string out = buf;
  for (size_t i = 0; i < header->metrics.size(); ++i) {
    std::snprintf(buf, sizeof buf, " %*s", static_cast<int>(width[i]), header->metrics[i].name.c_str());
    out += buf;
  }
  out += "\n";
  for (const auto& r : rows) out += line(r);
  if (!aggregates.empty()) {
    out += std::string(out.find('\n'), '-') + "\n";
    for (const auto& r : aggregates) out += line(r);
  }
  return out;
}

}  // namespace nova
