# ODE simulation of HRP-2 (issue on the simulator).
