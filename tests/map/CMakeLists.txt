airhunt_test(NAME map_voxel_key SOURCES voxel_key_test.cpp DEPS airhunt::map)
airhunt_test(NAME map_block_hash_map SOURCES block_hash_map_test.cpp DEPS airhunt::map)
airhunt_test(NAME map_voxel_traversal SOURCES voxel_traversal_test.cpp DEPS airhunt::map)
airhunt_test(NAME map_occupancy SOURCES occupancy_map_test.cpp DEPS airhunt::map)
