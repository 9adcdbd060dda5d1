// deploy/profiles/clrvis.xml, the project's Fast DDS XML profile, compiled into the binary
// (core/embed_files.cmake): what a participant loads unless given a profile file.
#pragma once

#include <string>

namespace clrvis {

// The text of "clrvis.xml", or nullptr for any other name.
const char* BuiltinDdsProfile(const std::string& name);

}  // namespace clrvis
