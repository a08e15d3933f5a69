# Dynamic filter and Kajita preview control (docs/filter.md "Tests").
walkreach_test(preview_control_test unit SOURCES preview_control_test.cpp LIBS wr_preview)
# Fast under debug-asan: -O1 keeps asserts and sanitizers.
target_compile_options(preview_control_test PRIVATE $<$<CONFIG:Debug>:-O1>)
