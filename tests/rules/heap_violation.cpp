// Deliberately breaks the engine rules: the check must refuse this library.
#include <cstddef>
extern "C" void* malloc(std::size_t);
int* MakeOnHeap(int v) { return new int(v); }
void* RawAlloc(std::size_t n) { return malloc(n); }
