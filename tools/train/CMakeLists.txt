# hpe train (host only): patterns from the engine's pipeline, Eigen training,
# the training curve (cairo), int8 export.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HPE_CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(Threads REQUIRED)
# The engine version the pattern cache is keyed by: the last commit that
# touched engine/ (and "+dirty" when engine/ had changes at configure time).
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} log -1 --format=%h -- engine
                OUTPUT_VARIABLE _hpe_engine_rev OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} status --porcelain -- engine
                OUTPUT_VARIABLE _hpe_engine_dirty OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT _hpe_engine_rev)
  set(_hpe_engine_rev "unknown")
endif()
if(_hpe_engine_dirty)
  string(APPEND _hpe_engine_rev "+dirty")
endif()
# The trainer's pieces as a library (tests link it), the subcommand on top.
hpe_tool_library(hpe_train
  SOURCES pattern_set.cpp split.cpp mlp_trainer.cpp curve.cpp extract.cpp model_export.cpp
  LIBS hpe_tools_common hpe_tools_engine hpe_pipeline hpe_pose hpe_tools_pose Eigen3::Eigen
       PkgConfig::HPE_CAIRO Threads::Threads)
target_compile_definitions(hpe_train PRIVATE HPE_TRAIN_ENGINE_VERSION="${_hpe_engine_rev}")
hpe_subcommand(train SOURCES train_command.cpp LIBS hpe_train)
