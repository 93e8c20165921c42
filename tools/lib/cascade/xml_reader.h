// The XML of OpenCV's FileStorage files (cascades), read with pugixml
// (Debian's libpugixml-dev) into a small element tree: elements, attributes,
// the character data directly inside each element (text and CDATA, the
// predefined and numeric entities decoded), the line of each start tag.
// Comments, processing instructions and the DOCTYPE are skipped (no DTD
// entities are expanded). Malformed input is refused with a message naming
// the line: pugixml's errors, and also more than one root element, text
// outside the root, a duplicate attribute, nesting deeper than 64 and input
// over 64 MiB.
//
// Built only where pugixml is found (HPE_HAVE_PUGIXML: the host; the board
// builds read cascade blobs made on the host): elsewhere Parse() refuses
// every document, saying so.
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

// Whether this build reads XML at all (pugixml found).
bool Available();

// Parses a whole document; nullptr and *error ("line N: ...") on failure.
// Limits: nesting depth 64, 64 MiB of input.
std::unique_ptr<Element> Parse(const std::string& text, std::string* error);

}  // namespace hpe::tools::xml
