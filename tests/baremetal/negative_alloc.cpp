// Negative test of the bare-metal link check: this file allocates, so linking it against
// the no-heap runtime must fail with an undefined reference to _sbrk. Built only by the
// ctest baremetal_link_rejects_heap_use, never by default.
#include <cstdlib>

int main() {
  int* values = new int[16];  // operator new -> malloc -> _sbrk: must not link
  void* raw = std::malloc(32);
  const int r = values[3] + (raw != nullptr);
  delete[] values;
  std::free(raw);
  return r;
}
