# granlab_include_root(TARGET [INTERFACE] FOLDER...): TARGET's include root, a folder in the
# build tree with links to exactly these source folders (relative to the calling directory),
# so `#include "other/..."` finds nothing and fails to build unless a library TARGET links
# exports it. A target sees its own root and those of what it links (docs/ARCHITECTURE.md,
# "Layers"; tests/layering/check_layers.py checks each).
function(granlab_include_root target)
  set(scope PUBLIC)
  set(folders ${ARGN})
  if(ARGV1 STREQUAL "INTERFACE")
    set(scope INTERFACE)
    list(REMOVE_AT folders 0)
  endif()
  set(root ${CMAKE_BINARY_DIR}/include_root/${target})
  file(MAKE_DIRECTORY ${root})
  foreach(folder ${folders})
    get_filename_component(name ${folder} NAME)
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${folder} ${root}/${name} SYMBOLIC)
  endforeach()
  target_include_directories(${target} ${scope} ${root})
  # What the layering test compiles against: every root the target sees.
  set_property(GLOBAL APPEND PROPERTY GRANLAB_LAYERED_TARGETS ${target})
endfunction()
