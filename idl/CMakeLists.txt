# The DDS types: fastddsgen turns clrvis.idl into C++ in the build tree at build time.
set(idl_out ${CMAKE_CURRENT_BINARY_DIR}/generated/idl)
set(idl_sources ${idl_out}/clrvis.cxx ${idl_out}/clrvisPubSubTypes.cxx)
set(idl_headers ${idl_out}/clrvis.h ${idl_out}/clrvisPubSubTypes.h)
add_custom_command(
  OUTPUT ${idl_sources} ${idl_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${idl_out}
  COMMAND ${FASTDDSGEN} -replace -d ${idl_out} ${CMAKE_CURRENT_SOURCE_DIR}/clrvis.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/clrvis.idl
  COMMENT "fastddsgen clrvis.idl"
  VERBATIM)
add_library(clrvis_idl STATIC ${idl_sources})
# consumers include "idl/clrvis.h" and "idl/clrvisPubSubTypes.h"
target_include_directories(clrvis_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_include_directories(clrvis_idl PRIVATE ${idl_out})
target_link_libraries(clrvis_idl PUBLIC fastrtps fastcdr)
set_target_properties(clrvis_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
# the IDL text itself, for captures that embed the schema (omgidl)
set(CLRVIS_IDL_FILE ${CMAKE_CURRENT_SOURCE_DIR}/clrvis.idl CACHE INTERNAL "")
set(idl_text ${CMAKE_CURRENT_BINARY_DIR}/idl_text.cc)
clrvis_embed_files(OUT ${idl_text} HEADER idl/idl_text.h FUNCTION IdlFile
                   FILES ${CMAKE_CURRENT_SOURCE_DIR}/clrvis.idl)
target_sources(clrvis_idl PRIVATE ${idl_text})
target_include_directories(clrvis_idl PRIVATE ${CLRVIS_SOURCE_ROOT})
