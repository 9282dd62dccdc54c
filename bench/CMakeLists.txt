find_package(benchmark REQUIRED)

# The ray log (ray_recorder.h): Embree's query functions wrapped at link time, so the
# library's queries carry no recording code.
add_library(adaptrace_ray_recorder STATIC ray_recorder.cpp)
target_link_libraries(adaptrace_ray_recorder PUBLIC adaptrace_core PRIVATE embree)
target_link_options(adaptrace_ray_recorder INTERFACE
  -Wl,--wrap=rtcIntersect1,--wrap=rtcOccluded1,--wrap=rtcIntersect8,--wrap=rtcOccluded8)

# Throughput: renderer vs raw Embree (Google Benchmark).
add_executable(adaptrace_bench render_bench.cpp)
target_link_libraries(adaptrace_bench PRIVATE adaptrace_ray_recorder benchmark::benchmark)

# Speed and quality of every method against uniform sampling on the paper's figure scenes.
add_executable(adaptrace_quality_bench quality_bench.cpp)
target_link_libraries(adaptrace_quality_bench PRIVATE adaptrace_core CLI11::CLI11)

# Speed of each uniform distributed effect against raw Embree on the same rays (issue 3).
add_executable(adaptrace_effects_bench effects_bench.cpp)
target_link_libraries(adaptrace_effects_bench PRIVATE adaptrace_ray_recorder CLI11::CLI11)

# Error against rays for each sampler, light sampling and glossy MIS (issue 19).
add_executable(adaptrace_convergence_bench convergence_bench.cpp)
target_link_libraries(adaptrace_convergence_bench PRIVATE adaptrace_core CLI11::CLI11)

# Cost per sample of each sampler (independent, stratified, sobol).
add_executable(adaptrace_sampler_bench sampler_bench.cpp)
target_link_libraries(adaptrace_sampler_bench PRIVATE adaptrace_core benchmark::benchmark)

# Cost per shading point of triangle, quad and environment lights (issue 22).
add_executable(adaptrace_lights_bench lights_bench.cpp)
target_link_libraries(adaptrace_lights_bench PRIVATE adaptrace_core benchmark::benchmark)

# Texture lookups and what textures cost a render (issue 22).
add_executable(adaptrace_texture_bench texture_bench.cpp)
target_link_libraries(adaptrace_texture_bench PRIVATE adaptrace_core benchmark::benchmark)

set_target_properties(adaptrace_bench adaptrace_quality_bench adaptrace_effects_bench
                      adaptrace_convergence_bench adaptrace_sampler_bench adaptrace_lights_bench
                      adaptrace_texture_bench PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
