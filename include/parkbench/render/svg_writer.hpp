#pragma once
// A tiny SVG text builder shared by the scenario renderer and the line plot: fixed-precision
// numbers (so output is deterministic) and XML escaping.
#include <string>

namespace parkbench::render::detail {

//! Fixed 2-decimal formatting of a coordinate in pixels.
std::string num(double value);
//! Escapes &, <, >, " for text content and attribute values.
std::string escape_xml(const std::string& text);

class SvgWriter {
public:
  SvgWriter(double width_px, double height_px);
  //! Appends a raw element (already formatted).
  void add(const std::string& element) { body_ += element + "\n"; }
  void text(double x, double y, const std::string& content, const std::string& attributes);
  //! The whole document.
  std::string finish() const;

private:
  double width_, height_;
  std::string body_;
};

}  // namespace parkbench::render::detail
