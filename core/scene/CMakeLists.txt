add_library(graft_scene scene.cpp vocabulary.cpp native_format.cpp vsibench_import.cpp import_support.cpp
            spark_dsg_import.cpp mp3d_house_import.cpp store.cpp)
target_link_libraries(graft_scene PUBLIC graft_geometry nlohmann_json::nlohmann_json)
