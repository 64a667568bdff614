#pragma once
// An EvalReport as one self-contained HTML page (`nova eval --html`): the settings, the per-class
// table with the Base / Novel / All rows, the per-sequence table where the report has one, the
// notes, and every metric curve as inline SVG (the charts --plots writes). No script, no network:
// it opens from a file:// URL anywhere and can be mailed as one file. Values are formatted as the
// Markdown report formats them, so both show the same numbers.
#include <string>

#include "nova/eval/report.hpp"

namespace nova {

std::string report_to_html(const EvalReport& report);

}  // namespace nova
