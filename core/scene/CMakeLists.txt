add_library(graft_scene scene.cpp vocabulary.cpp native_format.cpp vsibench_import.cpp import_support.cpp
            spark_dsg_import.cpp mp3d_house_import.cpp posed_frames.cpp scannet_frames.cpp
            arkitscenes_frames.cpp scannetpp_frames.cpp scene_manifest.cpp store.cpp tar_archive.cpp
            confined_path.cpp ply_reader.cpp detection_formats.cpp detection_geometry.cpp detected_scene.cpp)
target_link_libraries(graft_scene PUBLIC graft_geometry nlohmann_json::nlohmann_json)
