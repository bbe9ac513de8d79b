#include "parkbench/render/svg_writer.hpp"

#include <cmath>
#include <cstdio>

namespace parkbench::render::detail {

std::string num(double value) {
  if (!std::isfinite(value)) value = 0.0;
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", value);
  if (std::string(buffer) == "-0.00") return "0.00";
  return buffer;
}

std::string escape_xml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

SvgWriter::SvgWriter(double width_px, double height_px) : width_(width_px), height_(height_px) {}

void SvgWriter::text(double x, double y, const std::string& content,
                     const std::string& attributes) {
  add("<text x=\"" + num(x) + "\" y=\"" + num(y) + "\" " + attributes + ">" + escape_xml(content) +
      "</text>");
}

std::string SvgWriter::finish() const {
  const std::string w = num(width_), h = num(height_);
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
         w + "\" height=\"" + h + "\" viewBox=\"0 0 " + w + " " + h +
         "\" font-family=\"sans-serif\">\n" + "<rect x=\"0\" y=\"0\" width=\"" + w +
         "\" height=\"" + h + "\" fill=\"white\"/>\n" + body_ + "</svg>\n";
}

}  // namespace parkbench::render::detail
