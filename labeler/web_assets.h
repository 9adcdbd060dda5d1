// The run's web pages (labeler/web: the labeling page, and the dashboard under /dashboard/),
// built by labeler/web/build.mjs and compiled into the binary:
// served from memory, so a run needs neither the source tree nor the internet.
#pragma once

#include <cstddef>
#include <string>

namespace clrvis {

struct WebAsset {
  const char* path;  // "/index.html", "/app.js", "/app.css"
  const char* content_type;
  const unsigned char* data;
  size_t size;
};

// The asset served at `path` ("/" is "/index.html"), or nullptr.
const WebAsset* FindWebAsset(const std::string& path);

}  // namespace clrvis
