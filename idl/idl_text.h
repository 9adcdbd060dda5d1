// idl/clrvis.idl as text, compiled in (core/embed_files.cmake): the omgidl schema every topic
// capture embeds.
#pragma once

#include <string>

namespace clrvis {

// The text of "clrvis.idl", or nullptr for any other name.
const char* IdlFile(const std::string& name);
inline const char* IdlText() { return IdlFile("clrvis.idl"); }

}  // namespace clrvis
