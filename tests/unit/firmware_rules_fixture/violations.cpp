// Known violations of the firmware rules: the rules check must flag every line below
// that ends in "expect". This file is not compiled.
#include <vector>                                      // expect
std::vector<double> samples;                           // expect
std::string name;                                      // expect
std::function<void()> callback;                        // expect
Eigen::MatrixXd big;                                   // expect
Eigen::Matrix<double, Eigen::Dynamic, 1> column;       // expect
int* p = new int[4];                                   // expect
void* q = malloc(16);                                  // expect
void f() { throw 1; }                                  // expect
// allowed: bounded Eigen type with compile-time maxima
Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 64, 1> active_set_column;
