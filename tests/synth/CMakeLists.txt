# hpe synth is host-only (float renderer): these tests are not cross-built.
hpe_test(synth_test SOURCES synth_test.cpp LIBS hpe_cmd_synth)

add_test(NAME hpe.synth_help COMMAND hpe synth --help)
set_tests_properties(hpe.synth_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: hpe synth.*--seed.*--persons.*--frames")
hpe_expect_failure(hpe.synth_bad_size_is_usage_error 2 "--size must be 320x240 or 640x480"
                   hpe synth -o synth_bad --size 100x100)
set_tests_properties(hpe.synth_help hpe.synth_bad_size_is_usage_error PROPERTIES LABELS cli)
