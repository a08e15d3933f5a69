# Rigid-body model of the robot: kinematics, CoM, centroidal momentum, floating-base RNEA,
# multibody ZMP, and the model-table loader (docs/model.md).
walkreach_firmware_library(wr_model model.cpp model_table.cpp kinematics.cpp com.cpp rnea.cpp zmp.cpp)
target_link_libraries(wr_model PUBLIC wr_tables)
