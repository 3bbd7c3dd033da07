#include "server/page_assets.h"

namespace volcast::web {

const PageAsset* findPageAsset(std::string_view target) {
  const auto query = target.find_first_of("?#");
  if (query != std::string_view::npos) target = target.substr(0, query);
  if (target == "/") target = "/index.html";
  // Exact match against the fixed table: no decoding, no normalisation, so "..", "%2e" and
  // friends simply find nothing.
  for (const PageAsset& a : embeddedPageAssets()) {
    if (target == a.path) return &a;
  }
  return nullptr;
}

}  // namespace volcast::web
