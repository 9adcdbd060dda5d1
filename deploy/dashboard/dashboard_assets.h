// The dashboard's page (deploy/dashboard/page, built by its build.mjs and compiled into the
// binary, core/http/web_asset.h).
#pragma once

#include <string>

#include "core/http/web_asset.h"

namespace clrvis {

// The file served at `path` ("/" is "/index.html"), or nullptr.
const WebAsset* FindDashboardAsset(const std::string& path);

}  // namespace clrvis
