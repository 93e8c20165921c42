# The board engine: integers only, no heap, no exceptions, no OS (DESIGN.md 3).
# One static library per stage; every library is checked by engine_rules.
add_subdirectory(core)
add_subdirectory(stereo)
add_subdirectory(camera)
add_subdirectory(face)
add_subdirectory(filter)
add_subdirectory(pose)
add_subdirectory(pipeline)

hpe_add_engine_rules_check()
set(HPE_ENGINE_RULES_CMD "${HPE_ENGINE_RULES_CMD}" PARENT_SCOPE)
