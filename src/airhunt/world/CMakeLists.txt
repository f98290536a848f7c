find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)

airhunt_module(NAME world
  SOURCES semantic.cpp catalog.cpp scene.cpp mesh_builder.cpp generator.cpp families.cpp scene_io.cpp
    ray_caster.cpp top_down.cpp obj_import.cpp
  DEPS airhunt::core
  PRIVATE_LIBS fmt::fmt nlohmann_json::nlohmann_json embree assimp::assimp)
