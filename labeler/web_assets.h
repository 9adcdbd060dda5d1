// The labeling page's files (labeler/web, built by labeler/web/build.mjs and compiled into the
// binary, core/http/web_asset.h).
#pragma once

#include <string>

#include "core/http/web_asset.h"

namespace clrvis {

// The file served at `path` ("/" is "/index.html"), or nullptr.
const WebAsset* FindLabelingPageAsset(const std::string& path);

}  // namespace clrvis
