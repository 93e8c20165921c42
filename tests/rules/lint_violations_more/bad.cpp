// More source-level violations the lint must report (each on its own line).
#include "hal/clock/clock.h"
#include "tools/common/cli.h"
int Throws(int v) { if (v < 0) throw v; return v; }
int Tries() { try { return 1; } catch (...) { return 0; } }
struct B { virtual ~B() = default; };
struct D : B {};
bool IsD(B* b) { return dynamic_cast<D*>(b) != nullptr; }
const void* Type(B* b) { return &typeid(*b); }
int Asm(int v) { asm volatile("" : "+r"(v)); return v; }
int Root(int v) { return static_cast<int>(__builtin_sqrt(v)); }
__float128 Wide();
