#include "nova/data/strict_json.hpp"

#include <set>
#include <vector>

#include "nova/core/error.hpp"

namespace nova {
namespace {

using json = nlohmann::json;

// nlohmann's DOM builder driven by its SAX parser, noting the first key repeated inside one
// object. (Not the callback parser: after every object it scans the enclosing array for discarded
// values, which made a nuScenes table of n objects cost O(n²) — 11 min for 500 scenes.)
class DuplicateKeyDom {
 public:
  explicit DuplicateKeyDom(json& out) : dom_(out, true) {}
  bool null() { return dom_.null(); }
  bool boolean(bool v) { return dom_.boolean(v); }
  bool number_integer(json::number_integer_t v) { return dom_.number_integer(v); }
  bool number_unsigned(json::number_unsigned_t v) { return dom_.number_unsigned(v); }
  bool number_float(json::number_float_t v, const std::string& s) { return dom_.number_float(v, s); }
  bool string(json::string_t& v) { return dom_.string(v); }
  bool binary(json::binary_t& v) { return dom_.binary(v); }
  bool start_object(std::size_t n) {
    open_.emplace_back();
    return dom_.start_object(n);
  }
  bool key(json::string_t& k) {
    if (duplicate_.empty() && !open_.empty() && !open_.back().insert(k).second) duplicate_ = k;
    return dom_.key(k);
  }
  bool end_object() {
    if (!open_.empty()) open_.pop_back();
    return dom_.end_object();
  }
  bool start_array(std::size_t n) { return dom_.start_array(n); }
  bool end_array() { return dom_.end_array(); }
  template <class Exception>
  bool parse_error(std::size_t pos, const std::string& token, const Exception& ex) {
    return dom_.parse_error(pos, token, ex);  // rethrows ex (allow_exceptions)
  }
  const std::string& duplicate() const { return duplicate_; }

 private:
  nlohmann::detail::json_sax_dom_parser<json> dom_;
  std::vector<std::set<std::string>> open_;  // keys seen in each object being parsed
  std::string duplicate_;
};

}  // namespace

nlohmann::json parse_json_strict(std::string_view text, const std::string& path, std::uint64_t base_offset) {
  json out;
  DuplicateKeyDom sax(out);
  try {
    json::sax_parse(text.begin(), text.end(), &sax);
  } catch (const json::parse_error& e) {
    throw Error(path + ": malformed JSON at byte " + std::to_string(base_offset + e.byte));
  } catch (const json::exception& e) {
    // e.g. out_of_range for a number literal beyond double (found by fuzz_nuscenes_submission).
    throw Error(path + ": malformed JSON: " + std::string(e.what()).substr(0, 120));
  }
  if (!sax.duplicate().empty()) {
    const std::string shown = sax.duplicate().size() > 60 ? sax.duplicate().substr(0, 60) + "..." : sax.duplicate();
    throw Error(path + ": duplicate key \"" + shown + "\" in one JSON object");
  }
  return out;
}

}  // namespace nova
