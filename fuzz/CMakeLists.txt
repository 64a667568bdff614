# libFuzzer targets (opt-in: -DNOVA_BUILD_FUZZERS=ON). They need clang, so configure a separate
# build folder with it, e.g.
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DNOVA_BUILD_FUZZERS=ON -DNOVA_WITH_TORCH=OFF -DNOVA_BUILD_TESTS=OFF
#   cmake --build build-fuzz --target fuzz_safetensors && build-fuzz/fuzz/fuzz_safetensors -max_total_time=600 fuzz/corpus/safetensors
# The targets compile the torch-free sources they exercise directly, so libtorch is not needed.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "NOVA_BUILD_FUZZERS needs clang (configure with -DCMAKE_CXX_COMPILER=clang++)")
endif()
set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -g -O1)
set(core_srcs ${CMAKE_SOURCE_DIR}/src/nova/core/error.cpp ${CMAKE_SOURCE_DIR}/src/nova/core/parse.cpp)
set(model_dir ${CMAKE_SOURCE_DIR}/src/nova/model)

add_executable(fuzz_safetensors fuzz_safetensors.cpp ${model_dir}/safetensors.cpp ${model_dir}/json_util.cpp ${core_srcs})
find_package(ICU COMPONENTS uc)
add_executable(fuzz_tokenizer fuzz_tokenizer.cpp ${model_dir}/tokenizer.cpp ${model_dir}/tokenizer_regex.cpp
  ${model_dir}/tokenizer_unicode.cpp ${model_dir}/tokenizer_byte_level.cpp ${model_dir}/tokenizer_metaspace.cpp
  ${model_dir}/json_util.cpp ${core_srcs})
target_link_libraries(fuzz_tokenizer PRIVATE PkgConfig::PCRE2 ICU::uc)
foreach(t fuzz_safetensors fuzz_tokenizer)
  target_include_directories(${t} PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_link_libraries(${t} PRIVATE nlohmann_json::nlohmann_json)
  target_compile_options(${t} PRIVATE ${fuzz_flags})
  target_link_options(${t} PRIVATE ${fuzz_flags})
endforeach()

# The dataset readers (fuzz_readers.cpp, one executable per reader): the torch-free core, data and
# eval sources compiled once with the fuzzing flags.
file(GLOB fuzz_reader_srcs ${CMAKE_SOURCE_DIR}/src/nova/core/*.cpp ${CMAKE_SOURCE_DIR}/src/nova/data/*.cpp
     ${CMAKE_SOURCE_DIR}/src/nova/eval/kitti_tracking_file.cpp)
add_library(nova_fuzz_readers STATIC ${fuzz_reader_srcs})
target_include_directories(nova_fuzz_readers PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(nova_fuzz_readers PUBLIC yaml-cpp nlohmann_json::nlohmann_json)
target_compile_options(nova_fuzz_readers PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g -O1)
foreach(reader KITTI_DETECTIONS KITTI_LABELS KITTI_CALIB KITTI_SEQMAP KITTI_TRACKING_FILE NUSCENES_SUBMISSION
        NUSCENES_TABLES V2X PRESET)
  string(TOLOWER ${reader} name)
  add_executable(fuzz_${name} fuzz_readers.cpp)
  target_compile_definitions(fuzz_${name} PRIVATE NOVA_FUZZ_${reader}=1)
  target_link_libraries(fuzz_${name} PRIVATE nova_fuzz_readers)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)  # kitti_calib_fixture.hpp
  target_compile_options(fuzz_${name} PRIVATE ${fuzz_flags})
  target_link_options(fuzz_${name} PRIVATE ${fuzz_flags})
endforeach()
