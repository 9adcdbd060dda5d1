# Writes OUT: a C++ source defining clrvis::IdlText(), the text of idl/clrvis.idl (the omgidl
# schema captures embed). Run at build time (cmake -P) so editing the IDL rebuilds it.
file(READ ${IDL} text)
file(WRITE ${OUT}.tmp
"// Generated from idl/clrvis.idl by idl/embed_idl.cmake. Do not edit.\n"
"namespace clrvis {\n"
"const char* IdlText() {\n"
"  return R\"clrvis_idl(${text})clrvis_idl\";\n"
"}\n"
"}  // namespace clrvis\n")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUT}.tmp)
