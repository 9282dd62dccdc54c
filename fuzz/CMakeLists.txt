# libFuzzer targets; configured by tools/fuzz.sh (clang, -DADAPTRACE_FUZZ=ON, build-fuzz/).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ADAPTRACE_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
endif()

# fuzz_scene: ParseSceneText (scene_file.h), plus a write/read round trip of what it accepts.
add_executable(fuzz_scene scene_fuzzer.cpp)
target_link_libraries(fuzz_scene PRIVATE adaptrace_core)
target_link_options(fuzz_scene PRIVATE -fsanitize=fuzzer)

# fuzz_mesh_<format>: LoadMeshFile (mesh_loader.h) on the input written as a .<format> file.
foreach(format obj ply gltf glb)
  add_executable(fuzz_mesh_${format} mesh_fuzzer.cpp)
  target_compile_definitions(fuzz_mesh_${format} PRIVATE ADAPTRACE_FUZZ_EXTENSION=".${format}")
  target_link_libraries(fuzz_mesh_${format} PRIVATE adaptrace_core)
  target_link_options(fuzz_mesh_${format} PRIVATE -fsanitize=fuzzer)
endforeach()
# assimp's OBJ and PLY importers allocate megabyte buffers per file, which under ASan are
# fresh mappings faulted in page by page: these two keep such blocks for reuse instead
# (large_block_cache.cpp; its operator new and delete replace the ASan runtime's).
foreach(format obj ply)
  target_sources(fuzz_mesh_${format} PRIVATE large_block_cache.cpp)
  target_link_options(fuzz_mesh_${format} PRIVATE -Wl,--allow-multiple-definition)
endforeach()

# Not a fuzzer: tools/fuzz.sh uses it to embed the buffers of assimp's .gltf test models.
add_executable(gltf_embed gltf_embed.cpp)
target_link_libraries(gltf_embed PRIVATE nlohmann_json::nlohmann_json)
