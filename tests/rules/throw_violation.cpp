// Deliberately breaks the engine rules (built with exceptions on): the check must refuse it.
int ThrowIfNegative(int v) {
  if (v < 0) throw v;
  return v;
}
