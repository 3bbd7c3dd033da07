// The viewer's page: its files are embedded in the binary at build time
// (web/cmake/embed_page.cmake), so the server answers from this fixed table and never reads paths
// from the request.
#pragma once

#include <cstddef>
#include <string_view>
#include <vector>

namespace volcast::web {

struct PageAsset {
  const char* path;         // "/index.html", "/js/main.js", ...
  const char* contentType;  // "text/html; charset=utf-8", ...
  const unsigned char* data;
  std::size_t size;
  std::string_view body() const { return {reinterpret_cast<const char*>(data), size}; }
};

// Every embedded file (generated).
const std::vector<PageAsset>& embeddedPageAssets();

// The asset for a request target ("/" is "/index.html"; a query string is ignored); nullptr for
// anything else.
const PageAsset* findPageAsset(std::string_view target);

}  // namespace volcast::web
