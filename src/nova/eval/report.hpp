#pragma once
// Protocol-independent evaluation reports: per-class metric rows, Base / Novel / All aggregates
// from a dataset preset's class split, a per-sequence breakdown and metric curves, with JSON,
// Markdown and console-table writers. Every protocol (KITTI, V2X-Seq-SPD, nuScenes) fills an
// EvalReport; the writers and the aggregation rules are shared.
#include <string>
#include <utility>
#include <vector>

#include "nova/data/class_split.hpp"

namespace nova {

// How a metric is shown and aggregated over classes.
enum class MetricKind {
  Ratio,  // a fraction (sAMOTA, MOTA, recall…): tables show ×100; aggregates take the mean
  Count,  // an integer count (IDS, FP…): aggregates take the sum
  Value,  // any other number (e.g. MOTP in metres, FAR): aggregates take the mean
};

struct Metric {
  std::string name;
  double value = 0;  // NaN / ±inf allowed (written as null in JSON)
  MetricKind kind = MetricKind::Ratio;
};

// One row of a table: a class ("Car"), an aggregate ("Base") or a sequence's class.
struct MetricRow {
  std::string name;
  std::vector<Metric> metrics;  // in display order
  const Metric* find(const std::string& metric) const;
  // The value of `metric`; throws nova::Error when the row has no such metric.
  double value(const std::string& metric) const;
};

// y-series over a shared x axis, e.g. sMOTA and MOTA against recall for one class.
struct MetricCurve {
  std::string row;                 // the class the curve belongs to
  std::string x_name;              // e.g. "recall"
  std::vector<double> x;
  std::vector<std::pair<std::string, std::vector<double>>> series;  // name → y values (size of x)
};

struct SequenceRows {
  std::string sequence;
  std::vector<MetricRow> rows;  // one per class
};

struct EvalReport {
  std::string protocol;                                     // "kitti", "v2x", "nuscenes"
  std::vector<std::pair<std::string, std::string>> settings;  // e.g. {"iou_threshold", "0.25"}
  std::vector<MetricRow> classes;
  std::vector<MetricRow> aggregates;                        // Base, Novel, All
  std::vector<SequenceRows> sequences;
  std::vector<MetricCurve> curves;
  std::vector<std::string> notes;                           // warnings worth keeping with the numbers
};

// One aggregate row over `rows`: Count metrics summed, Ratio/Value metrics averaged over the rows
// where they are finite (NaN if none). Metrics in the order of the first row.
MetricRow aggregate_rows(const std::string& name, const std::vector<const MetricRow*>& rows);

// "Base", "Novel" and "All" rows: class rows are assigned by split.canonical(row.name) and
// split.group(); a group without any class row is left out.
std::vector<MetricRow> split_aggregates(const std::vector<MetricRow>& classes, const ClassSplit& split);

std::string report_to_json(const EvalReport& report);
// Parses report_to_json's output; throws nova::Error "source: ..." on malformed input.
EvalReport report_from_json(const std::string& text, const std::string& source);
std::string report_to_markdown(const EvalReport& report);
// Fixed-width console table of the given rows (classes, then a rule, then aggregates).
std::string format_metric_table(const std::vector<MetricRow>& rows, const std::vector<MetricRow>& aggregates = {});

const char* metric_kind_name(MetricKind kind);

// A value as every table shows it: ratios ×100 with 2 decimals, counts whole, other values with
// 4 decimals; "-" for NaN.
std::string format_metric_value(const Metric& metric);

}  // namespace nova
