// WebAsset: one file of a run's web page compiled into the binary (core/http/embed_assets.mjs
// writes the tables: labeler/web_assets.h, deploy/dashboard/dashboard_assets.h), served from
// memory, so a run needs neither the source tree nor the internet.
#pragma once

#include <cstddef>

namespace clrvis {

struct WebAsset {
  const char* path;  // "/index.html", "/app.js", "/app.css"
  const char* content_type;
  const unsigned char* data;
  size_t size;
};

}  // namespace clrvis
