#include "tools/lib/cascade/xml_reader.h"

#include <algorithm>
#include <cstddef>
#include <cstring>

#if HPE_HAVE_PUGIXML
#include <pugixml.hpp>
#endif

namespace hpe::tools::xml {
namespace {

constexpr int kMaxDepth = 64;
constexpr size_t kMaxInput = size_t{64} << 20;

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

#if HPE_HAVE_PUGIXML

// Byte offset -> line (1-based), from the offsets of every line's start.
class Lines {
 public:
  explicit Lines(const std::string& text) {
    starts_.push_back(0);
    for (size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\n') starts_.push_back(i + 1);
    }
  }
  int At(ptrdiff_t offset) const {
    if (offset < 0) return 0;
    const auto it = std::upper_bound(starts_.begin(), starts_.end(), static_cast<size_t>(offset));
    return static_cast<int>(it - starts_.begin());
  }

 private:
  std::vector<size_t> starts_;
};

class Builder {
 public:
  explicit Builder(const Lines& lines) : lines_(lines) {}

  // The element `node` (and everything below it) as an Element; nullptr and error_ on refusal.
  std::unique_ptr<Element> Convert(const pugi::xml_node& node, int depth) {
    const int line = lines_.At(node.offset_debug());
    if (depth >= kMaxDepth) {
      Fail(line, "elements nested deeper than 64");
      return nullptr;
    }
    auto el = std::make_unique<Element>();
    el->name = node.name();
    el->line = line;
    for (const pugi::xml_attribute& a : node.attributes()) {
      for (const auto& [seen, value] : el->attributes) {
        if (seen == a.name()) {
          Fail(line, "duplicate attribute '" + seen + "' in <" + el->name + ">");
          return nullptr;
        }
      }
      el->attributes.emplace_back(a.name(), a.value());
    }
    for (const pugi::xml_node& c : node.children()) {
      if (c.type() == pugi::node_element) {
        auto child = Convert(c, depth + 1);
        if (!child) return nullptr;
        el->children.push_back(std::move(child));
      } else if (c.type() == pugi::node_pcdata || c.type() == pugi::node_cdata) {
        el->text += c.value();
      }
    }
    return el;
  }

  void Fail(int line, const std::string& m) {
    if (error_.empty()) error_ = "line " + std::to_string(line) + ": " + m;
  }
  const std::string& error() const { return error_; }

 private:
  const Lines& lines_;
  std::string error_;
};

#endif  // HPE_HAVE_PUGIXML

}  // namespace

const Element* Element::Child(const std::string& child_name) const {
  for (const auto& c : children) {
    if (c->name == child_name) return c.get();
  }
  return nullptr;
}

std::string Element::TrimmedText() const {
  size_t b = 0, e = text.size();
  while (b < e && IsSpace(text[b])) ++b;
  while (e > b && IsSpace(text[e - 1])) --e;
  return text.substr(b, e - b);
}

bool Available() { return HPE_HAVE_PUGIXML != 0; }

std::unique_ptr<Element> Parse(const std::string& text, std::string* error) {
  std::string local;
  std::string* err = error != nullptr ? error : &local;
#if HPE_HAVE_PUGIXML
  if (text.size() > kMaxInput) {
    *err = "input larger than 64 MiB";
    return nullptr;
  }
  if (text.find('\0') != std::string::npos) {
    *err = "NUL byte in the input (not a text file)";
    return nullptr;
  }
  const Lines lines(text);
  pugi::xml_document doc;
  // Comments, processing instructions and the DOCTYPE are not kept; entities of a DTD are
  // never expanded (pugixml knows only the predefined and numeric ones).
  const pugi::xml_parse_result r =
      doc.load_buffer(text.data(), text.size(), pugi::parse_default, pugi::encoding_utf8);
  if (!r) {
    *err = "line " + std::to_string(lines.At(r.offset)) + ": " + r.description();
    return nullptr;
  }
  // pugixml drops character data before and after the root element: refuse it here.
  size_t first = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  while (first < text.size() && IsSpace(text[first])) ++first;
  size_t last = text.size();
  while (last > first && IsSpace(text[last - 1])) --last;
  if (first < last && text[first] != '<') {
    *err = "line " + std::to_string(lines.At(static_cast<ptrdiff_t>(first))) + ": text outside the root element";
    return nullptr;
  }
  if (first < last && text[last - 1] != '>') {
    *err = "line " + std::to_string(lines.At(static_cast<ptrdiff_t>(last - 1))) + ": text outside the root element";
    return nullptr;
  }
  pugi::xml_node root;
  for (const pugi::xml_node& c : doc.children()) {
    if (c.type() == pugi::node_element) {
      if (root) {
        *err = "line " + std::to_string(lines.At(c.offset_debug())) + ": more than one root element";
        return nullptr;
      }
      root = c;
    } else if (c.type() == pugi::node_pcdata || c.type() == pugi::node_cdata) {
      *err = "line " + std::to_string(lines.At(c.offset_debug())) + ": text outside the root element";
      return nullptr;
    }
  }
  if (!root) {
    *err = "no root element";
    return nullptr;
  }
  Builder b(lines);
  auto el = b.Convert(root, 0);
  if (!el) *err = b.error();
  return el;
#else
  (void)text;
  *err = "this build reads no XML (built without pugixml, Debian's libpugixml-dev): convert the cascade "
         "with `hpe cascade IN.xml -o OUT.blob` on the host and use the blob";
  return nullptr;
#endif
}

}  // namespace hpe::tools::xml
