# hpe eval (host only): the thesis' experiments (hpe synth, hpe train, hpe run as child steps), the
# report and its charts (cairo, PNG and SVG).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HPE_EVAL_CAIRO REQUIRED IMPORTED_TARGET cairo)
hpe_tool_library(hpe_eval SOURCES plot.cpp tasks.cpp LIBS hpe_tools_common PkgConfig::HPE_EVAL_CAIRO)
hpe_subcommand(eval SOURCES eval_command.cpp LIBS hpe_eval)
target_compile_definitions(hpe_cmd_eval PRIVATE HPE_DEFAULT_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
