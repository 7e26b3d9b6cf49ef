add_library(rbpf_warnings INTERFACE)
target_compile_options(rbpf_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(RBPF_WERROR)
  target_compile_options(rbpf_warnings INTERFACE -Werror)
endif()

# Embeds a text file as a `const char* const NAME` in namespace NS (a generated .cpp).
function(rbpf_embed_text out_var file ns name)
  get_filename_component(abs "${file}" ABSOLUTE)
  set(out "${CMAKE_CURRENT_BINARY_DIR}/embedded_${name}.cpp")
  add_custom_command(
    OUTPUT "${out}"
    COMMAND ${CMAKE_COMMAND} -DIN=${abs} -DOUT=${out} -DNS=${ns} -DNAME=${name}
            -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
    DEPENDS "${abs}" ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
    VERBATIM)
  set(${out_var} "${out}" PARENT_SCOPE)
endfunction()

# One of the project's libraries: rbpf_NAME from the sources given, with the alias rbpf::NAME, the
# exported name rbpf_explore::NAME and the folder's include/ as its public headers.
function(rbpf_library name)
  add_library(rbpf_${name} ${ARGN})
  add_library(rbpf::${name} ALIAS rbpf_${name})
  set_target_properties(rbpf_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(rbpf_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endfunction()
