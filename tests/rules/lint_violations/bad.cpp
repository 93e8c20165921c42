// Source-level violations the lint must report even where the compiler would
// fold them away.
#include <vector>
constexpr double kUnused = 0.5;
int Folded() { return static_cast<int>(2.0f * 3); }
int* Leak() { return new int(1); }
