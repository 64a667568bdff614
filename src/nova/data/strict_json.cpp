#include "nova/data/strict_json.hpp"

#include <set>
#include <vector>

#include "nova/core/error.hpp"

namespace nova {

nlohmann::json parse_json_strict(std::string_view text, const std::string& path) {
  using json = nlohmann::json;
  std::vector<std::set<std::string>> open;  // keys seen in each object being parsed
  std::string duplicate;
  json::parser_callback_t cb = [&](int, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) {
      open.emplace_back();
    } else if (event == json::parse_event_t::object_end) {
      if (!open.empty()) open.pop_back();
    } else if (event == json::parse_event_t::key && !open.empty() && parsed.is_string() && duplicate.empty()) {
      const auto& key = parsed.get_ref<const std::string&>();
      if (!open.back().insert(key).second) duplicate = key;
    }
    return true;
  };
  json out;
  try {
    out = json::parse(text.begin(), text.end(), cb);
  } catch (const json::parse_error& e) {
    throw Error(path + ": malformed JSON at byte " + std::to_string(e.byte));
  } catch (const json::exception& e) {
    // e.g. out_of_range for a number literal beyond double (found by fuzz_nuscenes_submission).
    throw Error(path + ": malformed JSON: " + std::string(e.what()).substr(0, 120));
  }
  if (!duplicate.empty()) {
    const std::string shown = duplicate.size() > 60 ? duplicate.substr(0, 60) + "..." : duplicate;
    throw Error(path + ": duplicate key \"" + shown + "\" in one JSON object");
  }
  return out;
}

}  // namespace nova
