# Linux support shared by every Linux-side program (docs/architecture.md "Layout"):
# monotonic clock, absolute sleeps, argument lists, real-time set-up; built in every preset but bare-metal.
add_library(wr_linux STATIC monotonic_clock.cpp arg_list.cpp realtime.cpp)
target_link_libraries(wr_linux PUBLIC walkreach_includes PRIVATE walkreach_firmware_flags)

# Heap allocation counter (interposes malloc and operator new): only in the binaries that
# count. AddressSanitizer interposes the same functions: no counter there.
add_library(wr_heap_counter STATIC heap_counter.cpp)
target_link_libraries(wr_heap_counter PUBLIC walkreach_includes)
if(WALKREACH_SANITIZE)
  target_compile_definitions(wr_heap_counter PRIVATE WALKREACH_NO_HEAP_INTERPOSE)
endif()
