#include "parkbench/io/json_limits.hpp"

#include "parkbench/core/error.hpp"

namespace parkbench::io {

void check_json_limits(std::string_view text, const std::string& source) {
  if (text.size() > kMaxJsonBytes)
    throw Error(source + ": JSON text of " + std::to_string(text.size()) +
                " bytes is larger than the limit of " + std::to_string(kMaxJsonBytes) + " bytes");
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;  // the escaped character cannot end the string
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        throw Error(source + ": JSON nests arrays/objects deeper than " +
                    std::to_string(kMaxJsonDepth) + " levels (at byte " + std::to_string(i) + ")");
    } else if (c == ']' || c == '}') {
      --depth;  // unbalanced brackets are the parser's to report
    }
  }
}

nlohmann::json parse_json(std::string_view text, const std::string& source) {
  check_json_limits(text, source);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(source + ": malformed JSON at byte " + std::to_string(e.byte) + ": " + e.what());
  } catch (const nlohmann::json::exception& e) {  // e.g. a number literal that overflows a double
    throw Error(source + ": malformed JSON: " + e.what());
  }
}

}  // namespace parkbench::io
