#pragma once
// A parse-ish well-formedness check of SVG text for the render tests: every tag closed in order.
#include <string>
#include <vector>

namespace parkbench::test {

//! Empty if balanced, else a description of the first problem.
inline std::string svg_problem(const std::string& svg) {
  std::vector<std::string> stack;
  std::size_t pos = 0;
  if (svg.rfind("<?xml", 0) != 0) return "no XML declaration";
  while ((pos = svg.find('<', pos)) != std::string::npos) {
    const std::size_t end = svg.find('>', pos);
    if (end == std::string::npos) return "unterminated tag at " + std::to_string(pos);
    const std::string tag = svg.substr(pos + 1, end - pos - 1);
    pos = end + 1;
    if (tag.empty()) return "empty tag";
    if (tag[0] == '?') continue;
    if (tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (stack.empty() || stack.back() != name) return "unexpected </" + name + ">";
      stack.pop_back();
      continue;
    }
    if (tag.back() == '/') continue;
    stack.push_back(tag.substr(0, tag.find_first_of(" \n\t")));
  }
  if (!stack.empty()) return "unclosed <" + stack.back() + ">";
  return "";
}

inline std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1))
    ++n;
  return n;
}

}  // namespace parkbench::test
