// Deliberately breaks the engine rules: the check must refuse this library.
extern "C" int puts(const char*);
int Say(const char* s) { return puts(s); }
