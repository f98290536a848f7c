find_package(SQLite3 REQUIRED)

airhunt_module(NAME bench
  SOURCES suite.cpp store.cpp runner.cpp report.cpp episode_world.cpp mission_episode.cpp replays.cpp
  DEPS airhunt::core airhunt::world airhunt::sim airhunt::mission airhunt::harness airhunt::replay nlohmann_json::nlohmann_json
  PRIVATE_LIBS fmt::fmt SQLite::SQLite3 Threads::Threads)
