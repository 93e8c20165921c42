#include "tools/lib/cascade/xml_reader.h"

#include <cctype>
#include <cstring>

namespace hpe::tools::xml {
namespace {

constexpr int kMaxDepth = 64;
constexpr size_t kMaxInput = size_t{64} << 20;

bool IsNameStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_' || c == ':'; }
bool IsNameChar(char c) {
  return IsNameStart(c) || std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '.';
}
bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

class Parser {
 public:
  explicit Parser(const std::string& s) : s_(s) {}

  std::unique_ptr<Element> Document(std::string* error) {
    std::unique_ptr<Element> root;
    while (true) {
      SkipSpace();
      if (pos_ >= s_.size()) break;
      if (Starts("<?")) {
        if (!SkipPast("?>", "XML declaration")) break;
      } else if (Starts("<!--")) {
        if (!SkipPast("-->", "comment")) break;
      } else if (Starts("<!")) {
        Fail("DTD declarations are not supported");
        break;
      } else if (Peek() == '<') {
        if (root) {
          Fail("more than one root element");
          break;
        }
        root = ParseElement(0);
        if (!root) break;
      } else {
        Fail("text outside the root element");
        break;
      }
    }
    if (err_.empty() && !root) Fail("no root element");
    if (!err_.empty()) {
      if (error) *error = err_;
      return nullptr;
    }
    return root;
  }

 private:
  char Peek() const { return pos_ < s_.size() ? s_[pos_] : '\0'; }
  bool Starts(const char* p) const { return s_.compare(pos_, std::strlen(p), p) == 0; }
  void Advance(size_t n) {
    for (size_t i = 0; i < n && pos_ < s_.size(); ++i) {
      if (s_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  void SkipSpace() {
    while (pos_ < s_.size() && IsSpace(s_[pos_])) Advance(1);
  }
  void Fail(const std::string& m) {
    if (err_.empty()) err_ = "line " + std::to_string(line_) + ": " + m;
  }
  bool SkipPast(const char* end, const char* what) {
    const size_t at = s_.find(end, pos_);
    if (at == std::string::npos) {
      Fail(std::string("unterminated ") + what);
      return false;
    }
    Advance(at + std::strlen(end) - pos_);
    return true;
  }
  bool Name(std::string* out) {
    if (!IsNameStart(Peek())) {
      Fail("expected a name");
      return false;
    }
    const size_t b = pos_;
    while (pos_ < s_.size() && IsNameChar(s_[pos_])) ++pos_;
    *out = s_.substr(b, pos_ - b);
    return true;
  }
  // Decodes entities in s_[b, e) and appends to *out.
  bool Decode(size_t b, size_t e, std::string* out) {
    for (size_t i = b; i < e; ++i) {
      const char c = s_[i];
      if (c != '&') {
        out->push_back(c);
        continue;
      }
      const size_t semi = s_.find(';', i);
      if (semi == std::string::npos || semi >= e || semi - i > 10) {
        Fail("bad character reference");
        return false;
      }
      const std::string ent = s_.substr(i + 1, semi - i - 1);
      if (ent == "lt") out->push_back('<');
      else if (ent == "gt") out->push_back('>');
      else if (ent == "amp") out->push_back('&');
      else if (ent == "quot") out->push_back('"');
      else if (ent == "apos") out->push_back('\'');
      else if (ent.size() > 1 && ent[0] == '#') {
        long v = 0;
        bool ok = true;
        const bool hex = ent[1] == 'x';
        for (size_t k = hex ? 2 : 1; k < ent.size(); ++k) {
          const int d = std::isdigit(static_cast<unsigned char>(ent[k]))
                            ? ent[k] - '0'
                            : (hex && std::isxdigit(static_cast<unsigned char>(ent[k])))
                                  ? std::tolower(static_cast<unsigned char>(ent[k])) - 'a' + 10
                                  : -1;
          if (d < 0 || v > 0x10ffff) ok = false;
          v = v * (hex ? 16 : 10) + (d < 0 ? 0 : d);
        }
        if (!ok || v <= 0 || v > 127) {
          Fail("unsupported character reference &" + ent + ";");
          return false;
        }
        out->push_back(static_cast<char>(v));
      } else {
        Fail("unknown entity &" + ent + ";");
        return false;
      }
      i = semi;
    }
    return true;
  }

  std::unique_ptr<Element> ParseElement(int depth) {
    if (depth >= kMaxDepth) {
      Fail("elements nested deeper than 64");
      return nullptr;
    }
    auto el = std::make_unique<Element>();
    el->line = line_;
    Advance(1);  // '<'
    if (!Name(&el->name)) return nullptr;
    // Attributes.
    while (true) {
      const bool had_space = IsSpace(Peek());
      SkipSpace();
      if (pos_ >= s_.size()) {
        Fail("unexpected end of file in the start tag <" + el->name + ">");
        return nullptr;
      }
      if (Starts("/>")) {
        Advance(2);
        return el;
      }
      if (Peek() == '>') {
        Advance(1);
        break;
      }
      if (!had_space) {
        Fail("expected white space, '>' or '/>' in <" + el->name + ">");
        return nullptr;
      }
      std::string an;
      if (!Name(&an)) return nullptr;
      SkipSpace();
      if (Peek() != '=') {
        Fail("attribute '" + an + "' without '='");
        return nullptr;
      }
      Advance(1);
      SkipSpace();
      const char q = Peek();
      if (q != '"' && q != '\'') {
        Fail("attribute '" + an + "' value not quoted");
        return nullptr;
      }
      Advance(1);
      const size_t end = s_.find(q, pos_);
      if (end == std::string::npos) {
        Fail("unterminated attribute value");
        return nullptr;
      }
      std::string av;
      if (s_.find('<', pos_) < end) {
        Fail("'<' inside an attribute value");
        return nullptr;
      }
      if (!Decode(pos_, end, &av)) return nullptr;
      Advance(end + 1 - pos_);
      for (const auto& a : el->attributes) {
        if (a.first == an) {
          Fail("duplicate attribute '" + an + "'");
          return nullptr;
        }
      }
      el->attributes.emplace_back(an, av);
    }
    // Content.
    while (true) {
      if (pos_ >= s_.size()) {
        Fail("unexpected end of file inside <" + el->name + "> (opened on line " + std::to_string(el->line) + ")");
        return nullptr;
      }
      if (Starts("</")) {
        Advance(2);
        std::string cn;
        if (!Name(&cn)) return nullptr;
        SkipSpace();
        if (Peek() != '>') {
          Fail("expected '>' after </" + cn);
          return nullptr;
        }
        Advance(1);
        if (cn != el->name) {
          Fail("closing tag </" + cn + "> does not match <" + el->name + "> (opened on line " +
               std::to_string(el->line) + ")");
          return nullptr;
        }
        return el;
      }
      if (Starts("<!--")) {
        if (!SkipPast("-->", "comment")) return nullptr;
        continue;
      }
      if (Starts("<![CDATA[")) {
        Advance(9);
        const size_t end = s_.find("]]>", pos_);
        if (end == std::string::npos) {
          Fail("unterminated CDATA section");
          return nullptr;
        }
        el->text.append(s_, pos_, end - pos_);
        Advance(end + 3 - pos_);
        continue;
      }
      if (Starts("<?")) {
        if (!SkipPast("?>", "processing instruction")) return nullptr;
        continue;
      }
      if (Peek() == '<') {
        auto child = ParseElement(depth + 1);
        if (!child) return nullptr;
        el->children.push_back(std::move(child));
        continue;
      }
      const size_t lt = s_.find('<', pos_);
      const size_t end = lt == std::string::npos ? s_.size() : lt;
      if (!Decode(pos_, end, &el->text)) return nullptr;
      Advance(end - pos_);
    }
  }

  const std::string& s_;
  size_t pos_ = 0;
  int line_ = 1;
  std::string err_;
};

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

std::unique_ptr<Element> Parse(const std::string& text, std::string* error) {
  if (text.size() > kMaxInput) {
    if (error) *error = "input larger than 64 MiB";
    return nullptr;
  }
  if (text.find('\0') != std::string::npos) {
    if (error) *error = "NUL byte in the input (not a text file)";
    return nullptr;
  }
  Parser p(text);
  return p.Document(error);
}

}  // namespace hpe::tools::xml
