# In-process ODE simulation backend; wr_sim (sim/) is built with the host tools only.
if(WALKREACH_HOST_TOOLS)
  add_library(wr_hal_sim STATIC sim_hal.cpp)
  target_link_libraries(wr_hal_sim PUBLIC wr_hal wr_sim walkreach_host_flags)
endif()
