#include "io/xml_lite.h"

#include <cctype>

#include "io/text_fields.h"
#include "volcast/error.h"

namespace volcast::io {

const std::string* XmlElement::attribute(const std::string& key) const {
  const auto it = attributes.find(key);
  return it == attributes.end() ? nullptr : &it->second;
}

const XmlElement* XmlElement::child(const std::string& childName) const {
  for (const auto& c : children)
    if (c->name == childName) return c.get();
  return nullptr;
}

namespace {

bool nameChar(char c) {
  return std::isalnum((unsigned char)c) || c == '_' || c == '-' || c == ':' || c == '.';
}

}  // namespace

XmlDocument parseXml(std::string_view s, const std::string& file) {
  XmlDocument doc;
  XmlElement* current = nullptr;
  std::size_t depth = 0;
  std::vector<std::size_t> textStart;
  std::size_t i = 0;
  auto fail = [&](const std::string& what) {
    throwBadInput(file, "XML", "well-formed VTK XML", what + " at byte " + std::to_string(i));
  };
  while (i < s.size()) {
    const std::size_t lt = s.find('<', i);
    if (lt == std::string_view::npos) break;
    i = lt + 1;
    if (s.substr(i, 3) == "!--") {
      const std::size_t end = s.find("-->", i + 3);
      if (end == std::string_view::npos) fail("an unterminated comment");
      i = end + 3;
      continue;
    }
    if (i < s.size() && (s[i] == '?' || s[i] == '!')) {
      const std::size_t end = s.find('>', i);
      if (end == std::string_view::npos) fail("an unterminated declaration");
      i = end + 1;
      continue;
    }
    if (i < s.size() && s[i] == '/') {  // end tag
      ++i;
      const std::size_t start = i;
      while (i < s.size() && nameChar(s[i]))
        ++i;
      const std::string name(s.substr(start, i - start));
      const std::size_t gt = s.find('>', i);
      if (gt == std::string_view::npos) fail("an unterminated end tag");
      if (!current || current->name != name) fail("a mismatched </" + name + ">");
      current->text = s.substr(textStart.back(), lt - textStart.back());
      textStart.pop_back();
      current = current->parent;
      --depth;
      i = gt + 1;
      continue;
    }
    const std::size_t start = i;
    while (i < s.size() && nameChar(s[i]))
      ++i;
    if (i == start) fail("a tag without a name");
    auto el = std::make_unique<XmlElement>();
    el->name = std::string(s.substr(start, i - start));
    bool selfClosing = false;
    for (;;) {
      while (i < s.size() && std::isspace((unsigned char)s[i]))
        ++i;
      if (i >= s.size()) fail("an unterminated tag <" + el->name);
      if (s[i] == '>') {
        ++i;
        break;
      }
      if (s[i] == '/' && i + 1 < s.size() && s[i + 1] == '>') {
        selfClosing = true;
        i += 2;
        break;
      }
      const std::size_t an = i;
      while (i < s.size() && nameChar(s[i]))
        ++i;
      if (i == an) fail("a malformed attribute in <" + el->name + ">");
      const std::string key(s.substr(an, i - an));
      while (i < s.size() && std::isspace((unsigned char)s[i]))
        ++i;
      if (i >= s.size() || s[i] != '=') fail("an attribute without a value in <" + el->name + ">");
      ++i;
      while (i < s.size() && std::isspace((unsigned char)s[i]))
        ++i;
      if (i >= s.size() || (s[i] != '"' && s[i] != '\'')) fail("an unquoted attribute value");
      const char q = s[i++];
      const std::size_t end = s.find(q, i);
      if (end == std::string_view::npos) fail("an unterminated attribute value");
      el->attributes[key] = std::string(s.substr(i, end - i));
      i = end + 1;
    }
    if (depth > 64) fail("elements nested deeper than 64");
    XmlElement* raw = el.get();
    el->parent = current;
    if (current) {
      current->children.push_back(std::move(el));
    } else if (!doc.root) {
      doc.root = std::move(el);
    } else {
      fail("a second root element");
    }
    if (raw->name == "AppendedData") {  // binary from here on
      doc.appendedStart = i;
      return doc;
    }
    if (!selfClosing) {
      current = raw;
      ++depth;
      textStart.push_back(i);
    }
  }
  if (!doc.root) fail("no root element");
  return doc;
}

}  // namespace volcast::io
