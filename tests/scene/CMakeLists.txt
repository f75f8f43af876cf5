add_executable(scene_tests scene_loader_test.cpp vocabulary_test.cpp vsibench_import_test.cpp vsibench_classes_test.cpp
                           spark_dsg_import_test.cpp mp3d_house_import_test.cpp posed_frames_test.cpp
                           tar_archive_test.cpp frames_append_test.cpp detections_test.cpp
                           scene_builder_test.cpp)
target_link_libraries(scene_tests PRIVATE graft_scene graft_wire GTest::gtest_main)
target_compile_definitions(scene_tests PRIVATE GRAFT_SHARED_DIR="${GRAFT_SHARED_DIR}"
                                               GRAFT_SAMPLE_DIR="${GRAFT_SAMPLE_DIR}")
gtest_discover_tests(scene_tests)
