#pragma once
// The line-based text sections of our files (a checkpoint's meta, the auto curriculum's state):
// their readers see each non-empty line with its number, for errors that point at it.
#include <sstream>
#include <string>

namespace parkbench {

//! Calls f(number, line) for each non-empty line of `text`; `number` is 1-based and counts the
//! empty lines too, so that it is the line's number in the text.
template <class F>
void for_each_line(const std::string& text, F&& f) {
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty()) f(number, line);
  }
}

}  // namespace parkbench
