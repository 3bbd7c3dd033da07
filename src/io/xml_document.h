// VTK XML files through pugixml (libpugixml-dev): elements, attributes and text, up to the start
// of <AppendedData> (whose content is binary and is not XML). A small tree of our own over the
// parsed document, so the readers never see the library.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace volcast::io {

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string_view text;  // the element's character data (valid while its document lives)
  std::vector<std::unique_ptr<XmlElement>> children;
  XmlElement* parent = nullptr;

  const std::string* attribute(const std::string& key) const;
  const XmlElement* child(const std::string& childName) const;
};

struct XmlDocument {
  std::unique_ptr<XmlElement> root;
  // Offset of the first byte after the start tag of <AppendedData ...>, or npos.
  std::size_t appendedStart = std::string_view::npos;
  std::shared_ptr<void> storage;  // the parsed document the text views point into
};

// Parses the document (elements nested at most 64 deep); stops at <AppendedData>. Throws
// BadInput naming the file and pugixml's reason with its byte offset.
XmlDocument parseXml(std::string_view text, const std::string& file);

}  // namespace volcast::io
