# hpe blob: inspect, check, pack a blob or emit it as C++.
hpe_subcommand(blob SOURCES blob.cpp LIBS hpe_tools_common hpe_tools_pose)
