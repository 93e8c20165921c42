// A small XML reader for OpenCV's FileStorage files (cascades): elements,
// attributes, text, comments, the XML declaration, CDATA and the five
// predefined entities. No DTDs, no namespaces. Malformed input is refused
// with a message naming the line.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace hpe::tools::xml {

struct Element {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  std::string text;  // concatenated character data directly inside this element
  std::vector<std::unique_ptr<Element>> children;
  int line = 0;      // line of the start tag

  // First child with this name, or null.
  const Element* Child(const std::string& child_name) const;
  // Text with leading and trailing white space removed.
  std::string TrimmedText() const;
};

// Parses a whole document; nullptr and *error ("line N: ...") on failure.
// Limits: nesting depth 64, 64 MiB of input.
std::unique_ptr<Element> Parse(const std::string& text, std::string* error);

}  // namespace hpe::tools::xml
