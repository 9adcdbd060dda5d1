# Writes OUT: a C++ source defining BuiltinModelXml() over the MJCF files in MODELS.
# Run at build time (cmake -P) so editing a model rebuilds the binary.
set(body "")
foreach(model ${MODELS})
  get_filename_component(name ${model} NAME)
  file(READ ${model} text)
  string(APPEND body "  if (model_file == \"${name}\") return R\"clrvis_mjcf(${text})clrvis_mjcf\";\n")
endforeach()
file(WRITE ${OUT}.tmp
"// Generated from actors/models/*.xml by actors/embed_models.cmake. Do not edit.\n"
"#include \"actors/env_spec.h\"\n\n"
"namespace clrvis {\n\n"
"const char* BuiltinModelXml(const std::string& model_file) {\n"
"${body}"
"  return nullptr;\n"
"}\n\n"
"}  // namespace clrvis\n")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUT}.tmp)
