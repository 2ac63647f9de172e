# libFuzzer targets, one per reader of outside input (see README.md here and scripts/fuzz.sh).
# Built only with -DTRIVIEW_FUZZ=ON and clang.

# triview_fuzz_target(NAME SOURCE LIBRARIES lib... [DEFINITIONS def...])
function(triview_fuzz_target name source)
  cmake_parse_arguments(PARSE_ARGV 2 F "" "" "LIBRARIES;DEFINITIONS")
  add_executable(fuzz_${name} ${source})
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBRARIES})
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(fuzz_${name} PRIVATE ${F_DEFINITIONS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endfunction()

triview_fuzz_target(obj fuzz_mesh.cpp LIBRARIES triview_mesh DEFINITIONS TRIVIEW_FUZZ_EXTENSION=".obj")
triview_fuzz_target(ply fuzz_mesh.cpp LIBRARIES triview_mesh DEFINITIONS TRIVIEW_FUZZ_EXTENSION=".ply")
triview_fuzz_target(gltf fuzz_mesh.cpp LIBRARIES triview_mesh DEFINITIONS TRIVIEW_FUZZ_EXTENSION=".gltf")
triview_fuzz_target(glb fuzz_mesh.cpp LIBRARIES triview_mesh DEFINITIONS TRIVIEW_FUZZ_EXTENSION=".glb")
triview_fuzz_target(skinned fuzz_skinned.cpp LIBRARIES triview_mesh DEFINITIONS TRIVIEW_FUZZ_EXTENSION=".gltf")
triview_fuzz_target(skinned_glb fuzz_skinned.cpp LIBRARIES triview_mesh DEFINITIONS TRIVIEW_FUZZ_EXTENSION=".glb")
triview_fuzz_target(impostor fuzz_impostor.cpp LIBRARIES triview_bake
                    DEFINITIONS TRIVIEW_FUZZ_EXTENSION=".exr" TRIVIEW_FUZZ_READER=0)
triview_fuzz_target(true_impostor fuzz_impostor.cpp LIBRARIES triview_bake
                    DEFINITIONS TRIVIEW_FUZZ_EXTENSION=".exr" TRIVIEW_FUZZ_READER=1)
triview_fuzz_target(atlas fuzz_impostor.cpp LIBRARIES triview_bake
                    DEFINITIONS TRIVIEW_FUZZ_EXTENSION=".exr" TRIVIEW_FUZZ_READER=2)
triview_fuzz_target(atlas_png fuzz_impostor.cpp LIBRARIES triview_bake
                    DEFINITIONS TRIVIEW_FUZZ_EXTENSION=".png" TRIVIEW_FUZZ_READER=2)
triview_fuzz_target(scene fuzz_scene.cpp LIBRARIES triview_scene)
triview_fuzz_target(batch fuzz_batch.cpp LIBRARIES triview_render)

# The seed corpora: small valid inputs of every kind, written by the project's own writers.
add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE triview_bake OpenImageIO::OpenImageIO)
target_include_directories(fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR})
