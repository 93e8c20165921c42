// Deliberately breaks the engine rules: the check must refuse this library.
int ScaleWithFloat(int x, int y) {
  const float f = static_cast<float>(x) / static_cast<float>(y);
  return static_cast<int>(f * 1.5f);
}
