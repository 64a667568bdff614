// nova eval --html: the report page is self-contained, escapes what the data names, formats values
// as the Markdown report does, and inlines every curve with its own clip-path id.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "nova/viz/report_html.hpp"

namespace nova {
namespace {

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

EvalReport sample_report() {
  EvalReport r;
  r.protocol = "kitti";
  r.settings = {{"iou_threshold", "0.25"}};
  r.classes = {{"Car", {{"sAMOTA", 0.90071, MetricKind::Ratio}, {"IDS", 3, MetricKind::Count}}},
               {"<b>ad</b>", {{"sAMOTA", std::nan(""), MetricKind::Ratio}, {"IDS", 1, MetricKind::Count}}}};
  r.aggregates = {{"All", {{"sAMOTA", 0.90071, MetricKind::Ratio}, {"IDS", 4, MetricKind::Count}}}};
  r.sequences = {{"0000", {r.classes[0]}}};
  r.curves = {{"Car", "recall", {0.1, 0.5, 1.0}, {{"sMOTA", {0.9, 0.8, 0.7}}, {"MOTA", {0.5, 0.6, -0.1}}}}};
  r.notes = {"a & b"};
  return r;
}

TEST(ReportHtml, TablesCurvesAndNoExternalResources) {
  const std::string page = report_to_html(sample_report());
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(page.find("<td>Car</td><td>90.07</td><td>3</td>"), std::string::npos);  // as Markdown formats them
  EXPECT_NE(page.find("<tr class=\"agg\"><td>All</td><td>90.07</td><td>4</td>"), std::string::npos);
  EXPECT_NE(page.find("<td>&lt;b&gt;ad&lt;/b&gt;</td><td>-</td>"), std::string::npos);
  EXPECT_NE(page.find("<th>sAMOTA (%)</th>"), std::string::npos);
  EXPECT_NE(page.find("Per sequence"), std::string::npos);
  EXPECT_NE(page.find("<li>a &amp; b</li>"), std::string::npos);
  EXPECT_EQ(count(page, "<svg"), 2u);
  EXPECT_EQ(count(page, "<?xml"), 0u);
  EXPECT_EQ(count(page, "id=\"plot-0\""), 1u);
  EXPECT_EQ(count(page, "id=\"plot-1\""), 1u);
  EXPECT_EQ(count(page, "url(#plot)"), 0u);
  EXPECT_EQ(count(page, "<script"), 0u);
  EXPECT_EQ(count(page, "https:"), 0u);
}

TEST(ReportHtml, NoSequencesNoCurvesNoSections) {
  EvalReport r = sample_report();
  r.sequences.clear();
  r.curves.clear();
  r.notes.clear();
  const std::string page = report_to_html(r);
  EXPECT_EQ(page.find("Per sequence"), std::string::npos);
  EXPECT_EQ(page.find("<svg"), std::string::npos);
  EXPECT_EQ(page.find("Notes"), std::string::npos);
}

}  // namespace
}  // namespace nova
